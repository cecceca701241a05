#pragma once
/// @file
/// Everything `cuv cells` reports, for a whole team at once.

#include <optional>
#include <span>
#include <vector>

#include "core/geometry/cuv_cell.h"
#include "core/geometry/environment.h"
#include "core/geometry/types.h"
#include "core/geometry/voronoi.h"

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
  /// 2R of the local discovery rule (LocalCuvCell::discovery_radius): every robot within it
  /// of q̂_i was consulted, and no robot beyond it can shape the cells.
  double discovery_radius = 0.0;
};

/// V_i, C_i and M_i of robots[index] from the robots it knows (`robots`, any order, itself
/// included): what ComputeDiagram computes for one robot, and what a robot computes from the
/// beacons it heard. Equal to the whole-team result whenever `robots` holds every robot within
/// discovery_radius of q̂_i. Candidates come from a point index of `robots` (built here,
/// O(n log n)), not a scan, as in ComputeDiagram. Precondition: as ValidateRobots; b_buffer ≥ 0.
[[nodiscard]] RobotCells ComputeRobotCells(const Environment& environment, std::span<const RobotEstimate> robots,
                                           std::size_t index, double b_buffer, const CuvOptions& options = {});

/// ComputeRobotCells with the local discovery's first query made from the vertex circles of
/// `start` instead of V_i's. The local rule's result does not depend on where it starts, so the
/// cells are the same bit for bit; a `start` close to C_i (the robot's CUV cell one epoch
/// earlier: robots move little per epoch) finds C_i's robots at once, so the cell is built once
/// instead of two or three times (V_i's circles hold only the Voronoi neighbours, and C_i ⊋ V_i
/// when ρ > 0). An empty `start` means V_i.
[[nodiscard]] RobotCells ComputeRobotCellsFrom(const Environment& environment, std::span<const RobotEstimate> robots,
                                               std::size_t index, const Polygon& start, double b_buffer,
                                               const CuvOptions& options = {});

/// Validates the team (ValidateRobots), then computes V_i, C_i and M_i for every robot, from
/// one point index of the team (a kd-tree): V_i by the Voronoi ring search (the whole-team
/// clips in their canonical order, stopped once no robot beyond lies in a vertex's circle), C_i
/// by the local discovery rule with the shaping-disc query (ComputeLocalCuvCellInRegion,
/// starting from V_i's vertex circles, i.e. the Voronoi neighbours). Both are the whole-team cells bit for bit, at
/// O(local · log n) per robot, also next to a large empty region. Throws std::invalid_argument
/// on bad input or b_buffer < 0.
[[nodiscard]] std::vector<RobotCells> ComputeDiagram(const Environment& environment,
                                                     std::span<const RobotEstimate> robots, double b_buffer,
                                                     const CuvOptions& options = {});

/// The record of one robot from its V_i and its local C_i, with M_i (the CAR, when its ball
/// overlaps no other): the last step of every way the cells are computed, ComputeDiagram's and
/// the scan oracle's (oracle::ComputeDiagramByScan), so that the same cells give the same record.
[[nodiscard]] RobotCells AssembleRobotCells(const RobotEstimate& self, VoronoiCell voronoi, LocalCuvCell local, double b_buffer);

/// Throws std::invalid_argument("b_buffer: must be finite and non-negative") unless it is.
void ValidateBBuffer(double b_buffer);

}  // namespace cuvtrack::geometry
