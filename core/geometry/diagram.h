#pragma once
/// @file
/// Everything `cuv cells` reports, for a whole team at once.

#include <optional>
#include <span>
#include <vector>

#include "core/geometry/cuv_cell.h"
#include "core/geometry/environment.h"
#include "core/geometry/types.h"

namespace cuvtrack::geometry {

/// One robot's cells, in the order of the input.
struct RobotCells {
  int id = 0;
  double rho = 0.0;
  Polygon voronoi;
  Polygon cuv;
  std::optional<Polygon> car;       ///< nullopt: empty, zero area, or the ball overlaps another.
  std::vector<int> voronoi_neighbors;
  std::vector<int> cuv_neighbors;
  std::vector<int> ball_overlaps;
};

/// Validates the team (ValidateRobots), then computes V_i, C_i and M_i for every robot. C_i
/// comes from the local discovery rule (ComputeLocalCuvCell, first query at the farthest
/// Voronoi neighbour), which equals the whole-team cell at O(local) cost per robot. Throws std::invalid_argument on bad input or b_buffer < 0.
[[nodiscard]] std::vector<RobotCells> ComputeDiagram(const Environment& environment,
                                                     std::span<const RobotEstimate> robots, double b_buffer,
                                                     const CuvOptions& options = {});

}  // namespace cuvtrack::geometry
