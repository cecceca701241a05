#pragma once
/// @file
/// Voronoi cells of the estimated positions, clipped to the environment.

#include <cstddef>
#include <span>
#include <vector>

#include "core/geometry/environment.h"
#include "core/geometry/types.h"

namespace cuvtrack::geometry {

/// V_i = E ∩ ⋂_{j≠i} {x : ‖x − q̂_i‖ ≤ ‖x − q̂_j‖}, and the robots sharing an edge with it.
struct VoronoiCell {
  Polygon polygon;             ///< CCW, inside E.
  std::vector<int> neighbors;  ///< Ids of robots whose bisector bounds V_i along an edge of
                               ///< positive length, ascending.
};

/// V_i for robots[index], considering every other robot (half-plane clipping, O(n · |V_i|)).
/// Precondition: estimates pairwise distinct (see ValidateRobots).
[[nodiscard]] VoronoiCell ComputeVoronoiCell(const Environment& environment, std::span<const RobotEstimate> robots,
                                             std::size_t index);

/// Throws std::invalid_argument naming the robot (by index and id) when an id repeats, a
/// position is not finite or lies outside E, ρ is negative or not finite, or two estimated
/// positions coincide.
void ValidateRobots(const Environment& environment, std::span<const RobotEstimate> robots);

}  // namespace cuvtrack::geometry
