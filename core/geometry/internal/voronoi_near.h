#pragma once
/// @file
/// V_i from a point index of the team instead of a scan of it.

#include <cstddef>
#include <span>

#include "core/geometry/environment.h"
#include "core/geometry/point_index.h"
#include "core/geometry/types.h"
#include "core/geometry/voronoi.h"

namespace cuvtrack::geometry::internal {

/// ComputeVoronoiCell(environment, robots, index), bit for bit, at O(local · log n): the
/// whole-team clips in their canonical order (squared distance, then id), taken in rings of
/// growing radius from `positions` (the index of robots[k].position at k), until no robot
/// beyond the rings lies in a circle B(v, ‖v − q̂_i‖) of a vertex v of the cell (plus a margin
/// above rounding): no such robot's half-plane cuts the cell, so every later clip is a no-op.
[[nodiscard]] VoronoiCell ComputeVoronoiCellNear(const Environment& environment, std::span<const RobotEstimate> robots,
                                                 std::size_t index, const PointIndex& positions);

}  // namespace cuvtrack::geometry::internal
