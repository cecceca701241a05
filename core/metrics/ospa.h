#pragma once
/// @file
/// The Optimal SubPattern Assignment (OSPA) metric, eq. (11).

#include <span>

#include "core/geometry/types.h"

namespace cuvtrack::metrics {

using geometry::Vec2;

/// OSPA and its two parts. With |X| = m ≤ |Y| = n (the sets swapped if needed),
/// d_c(x, y) = min(c, ‖x − y‖) and the optimal assignment π*,
///   distance     = ((1/n)(Σ_i d_c(x_i, y_{π*(i)})^p + c^p (n − m)))^{1/p},
///   localization = ((1/n) Σ_i d_c(x_i, y_{π*(i)})^p)^{1/p},
///   cardinality  = ((1/n) c^p (n − m))^{1/p},
/// so distance^p = localization^p + cardinality^p (distance clamped to c against rounding).
/// Both sets empty: all 0.
struct OspaResult {
  /// d(X, Y) of eq. (11).
  double distance = 0.0;
  /// The matched part.
  double localization = 0.0;
  /// The unmatched (cardinality) part.
  double cardinality = 0.0;
};

/// Eq. (11) with cutoff c and order p (the paper: c = 10 m, p = 1), the minimum over
/// permutations found by SolveAssignment on the cost d_c(x_i, y_j)^p.
/// @throws std::invalid_argument ("cutoff") unless c > 0 and finite, ("order") unless
/// 1 ≤ p < ∞, ("points") for a non-finite coordinate.
[[nodiscard]] OspaResult OspaComponents(std::span<const Vec2> x, std::span<const Vec2> y, double cutoff,
                                        double order);

/// OspaComponents(x, y, c, p).distance.
[[nodiscard]] double Ospa(std::span<const Vec2> x, std::span<const Vec2> y, double cutoff, double order);

}  // namespace cuvtrack::metrics
