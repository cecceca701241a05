#pragma once
/// @file
/// Real roots of A t² + B t + C = 0, robust to a vanishing leading coefficient.

#include <cmath>
#include <cstddef>

namespace cuvtrack::geometry::internal {

/// Up to two finite real roots.
struct QuadraticRoots {
  double t[2] = {0.0, 0.0};
  std::size_t count = 0;
};

/// Roots by the cancellation-free form q = −(B + sign(B)·√D)/2, t = q/A and C/q. A root that
/// escapes to infinity as A → 0 comes out non-finite and is dropped, so no threshold on A is
/// needed. A discriminant that rounds slightly negative (|D| ≤ 1e-10·(B² + |4AC|)) is taken as
/// zero: losing a double root would lose a cell corner and make the hull too small.
[[nodiscard]] inline QuadraticRoots SolveQuadratic(double a, double b, double c) {
  QuadraticRoots out;
  const auto push = [&out](double t) {
    if (std::isfinite(t)) out.t[out.count++] = t;
  };
  double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) {
    if (disc < -1e-10 * (b * b + std::abs(4.0 * a * c))) return out;
    disc = 0.0;
  }
  if (a == 0.0 && b == 0.0) return out;
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  if (q == 0.0) {  // b = 0 and disc = 0: the double root t = 0 (or c = 0)
    push(0.0);
    return out;
  }
  push(q / a);
  push(c / q);
  return out;
}

}  // namespace cuvtrack::geometry::internal
