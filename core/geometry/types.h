#pragma once
/// @file
/// Plain value types shared by the geometry module.

#include <vector>

#include <Eigen/Core>

namespace cuvtrack::geometry {

/// A point or vector of the plane, in metres.
using Vec2 = Eigen::Vector2d;

/// A convex polygon: vertices counter-clockwise, the closing vertex not repeated.
/// An empty vector is the empty set.
using Polygon = std::vector<Vec2>;

/// What a robot tells its neighbours about itself: estimated position q̂ and the radius ρ of
/// its uncertainty ball B(q̂, ρ).
struct RobotEstimate {
  int id = 0;
  Vec2 position = Vec2::Zero();
  double rho = 0.0;
};

/// The disc {x : ‖x − centre‖ ≤ radius}.
struct Disc {
  Vec2 centre = Vec2::Zero();
  double radius = 0.0;
};

}  // namespace cuvtrack::geometry
