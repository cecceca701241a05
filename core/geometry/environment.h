#pragma once
/// @file
/// The convex task environment E.

#include <vector>

#include "core/geometry/types.h"

namespace cuvtrack::geometry {

/// Largest and smallest diameter of an environment: the range in which the cells are computed
/// to their stated bound (environment.cpp says how it was found).
inline constexpr double kMaxEnvironmentDiameter = 1e30;
inline constexpr double kMinEnvironmentDiameter = 1e-30;

/// A validated convex environment polygon E. Construction throws std::invalid_argument when
/// the vertices are not finite, fewer than three, repeated, of zero area, not convex, or of a
/// diameter outside [kMinEnvironmentDiameter, kMaxEnvironmentDiameter] ("is too large", "is
/// too small").
/// Either orientation is accepted; collinear vertices are dropped; the stored polygon is CCW.
class Environment {
 public:
  explicit Environment(std::vector<Vec2> vertices);

  /// E as a counter-clockwise convex polygon.
  [[nodiscard]] const Polygon& polygon() const { return polygon_; }
  /// Largest vertex-to-vertex distance; the scale for every tolerance.
  [[nodiscard]] double diameter() const { return diameter_; }
  /// x ∈ E (closed), with a tolerance of 1e-12 · diameter for points on walls.
  [[nodiscard]] bool Contains(const Vec2& x) const;

 private:
  /// A wall from `start` along `along`, and its length: formed once, not at every Contains.
  struct Wall {
    Vec2 start;
    Vec2 along;
    double length;
  };

  Polygon polygon_;
  double diameter_ = 0.0;
  std::vector<Wall> walls_;
};

}  // namespace cuvtrack::geometry
