#pragma once
/// @file
/// Deterministic random draws from std::mt19937_64 bits.
///
/// std::mt19937_64's output sequence is fixed by the standard, but the std:: distributions
/// are implementation-defined; these draws are written out so that the same seed gives the
/// same numbers with every standard library.

#include <random>

#include "core/geometry/types.h"

namespace cuvtrack::phd {

/// u = ⌊b / 2¹¹⌋ · 2⁻⁵³ ∈ [0, 1) from one 64-bit output b (53 random bits).
[[nodiscard]] double UniformUnit(std::mt19937_64& rng);

/// a + (b − a) u with u = UniformUnit(rng): uniform on [a, b).
[[nodiscard]] double UniformReal(std::mt19937_64& rng, double a, double b);

/// A point uniform in the box [lo.x, hi.x) × [lo.y, hi.y): x = UniformReal(lo.x, hi.x) is drawn
/// first, then y. One call per point, because the order of two draws inside one expression (say
/// `Vec2(draw(), draw())`) is unspecified and GCC and Clang pick different ones.
[[nodiscard]] geometry::Vec2 UniformInBox(std::mt19937_64& rng, const geometry::Vec2& lo, const geometry::Vec2& hi);

/// Standard normal by Box–Muller, n = √(−2 ln(1 − u₁)) cos(2π u₂), from two draws u₁, u₂ of
/// UniformUnit (1 − u₁ ∈ (0, 1], so the logarithm is finite). No state is cached between calls.
[[nodiscard]] double StandardNormal(std::mt19937_64& rng);

/// Poisson(λ) by sequential inversion, P(k) = e^{−λ} λ^k / k!, one uniform per block: λ is
/// split into ⌈λ/10⌉ equal blocks (a sum of independent Poisson variables is Poisson), so
/// e^{−λ_block} never underflows.
/// @throws std::invalid_argument ("mean") unless 0 ≤ λ ≤ 10⁶ and finite.
[[nodiscard]] int Poisson(std::mt19937_64& rng, double mean);

}  // namespace cuvtrack::phd
