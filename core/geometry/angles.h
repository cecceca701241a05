#pragma once
/// @file
/// Angle arithmetic shared by the sensor model and the cell expansion.

#include <cmath>
#include <numbers>

namespace cuvtrack::geometry {

/// std::remainder(angle, 2π) with 2π = 2.0 · std::numbers::pi (angles.cpp: the library call
/// RemainderTwoPi leaves to it, out of line).
[[nodiscard]] double LibraryRemainderTwoPi(double angle);

/// std::remainder(angle, 2π) with 2π = 2.0 · std::numbers::pi, bit for bit, NaN and signed
/// zeros included: angle − n · 2π with n the integer nearest angle / 2π (ties to even), in
/// [−π, π]. For |angle| ≤ 9 < 3π (a difference of two angles in [−π, π], as every caller
/// has) n ∈ {−1, 0, 1} follows from one comparison with π and angle ∓ 2π is exact (Sterbenz:
/// 2π / 2 ≤ |angle| ≤ 2 · 2π), so no library call; beyond that it is std::remainder's.
/// Inline: the PHD update wraps a bearing per likelihood term.
[[nodiscard]] inline double RemainderTwoPi(double angle) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  constexpr double kHalf = std::numbers::pi;  // 2π / 2, exact
  // n = ±1 for |angle| in (π, 9], 0 in [−π, π] (a tie at ±π goes to the even n = 0).
  constexpr double kFastLimit = 9.0;
  if (!(std::abs(angle) <= kFastLimit)) return LibraryRemainderTwoPi(angle);  // large or NaN
  if (angle > kHalf) return angle - kTwoPi;
  if (angle < -kHalf) {
    const double r = angle + kTwoPi;
    return r == 0.0 ? -0.0 : r;  // a zero remainder takes the sign of the dividend
  }
  return angle;
}

}  // namespace cuvtrack::geometry
