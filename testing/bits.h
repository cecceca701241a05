#pragma once
/// @file
/// The bit pattern of a double, for tests that compare results bit for bit (−0.0 ≠ 0.0, and a
/// NaN equals itself).

#include <bit>
#include <cstdint>

namespace cuvtrack::test_support {

/// The IEEE 754 bits of x.
[[nodiscard]] inline std::uint64_t Bits(double x) { return std::bit_cast<std::uint64_t>(x); }

}  // namespace cuvtrack::test_support
