#pragma once
/// @file
/// The harness's portable random draws: seed derivation (Mix64) and bounded integers
/// (BoundedDraw). std::uniform_int_distribution is implementation-defined, so output that must
/// be byte-identical everywhere never goes through it; the unit draw, u ∈ [0, 1), is
/// phd::UniformUnit (core/phd/random.h), which the core's own draws share.

#include <cstdint>
#include <random>

namespace cuvtrack::network {

/// SplitMix64 finaliser: derives independent seeds (seed of schedule k = Mix(seed + k)).
[[nodiscard]] std::uint64_t Mix64(std::uint64_t x);

/// Uniform integer in [0, bound) by rejecting the top partial block of 2^64, then taking
/// the remainder; the same numbers on every platform. Precondition: bound > 0.
[[nodiscard]] std::uint64_t BoundedDraw(std::mt19937_64& rng, std::uint64_t bound);

}  // namespace cuvtrack::network
