#pragma once
/// @file
/// The convex uncertain Voronoi (CUV) cell of Def. 2, C_i = conv(U_i), computed exactly by
/// corner enumeration (docs/design.md §3): U_i is E minus convex "bites" bounded by hyperbola
/// branches, so conv(U_i) is the hull of U_i's corners (corners of E in U_i, wall–branch and
/// branch–branch intersections in U_i), each found in closed form.

#include <cstddef>
#include <functional>
#include <numbers>
#include <span>
#include <vector>

#include "core/geometry/environment.h"
#include "core/geometry/types.h"

namespace cuvtrack::geometry {

/// Tuning of the CUV construction.
struct CuvOptions {
  /// Candidate corners within this fraction of diam(E) of every constraint are kept (measured
  /// along the walls and branches through them, finding 25), and the hull is dilated by it, so
  /// rounding errs outward (C_i ⊇ U_i).
  double tolerance_fraction = 1e-8;
  /// The bound on d_H(C_i, conv(U_i)) / diam(E) that follows: a kept corner is within the
  /// tolerance of U_i and the square dilation moves a vertex by at most √2 times it, so
  /// (1 + √2) · tolerance_fraction.
  [[nodiscard]] double hausdorff_fraction() const { return (1.0 + std::numbers::sqrt2) * tolerance_fraction; }
};

/// The cell and what shaped it.
struct CuvCell {
  Polygon polygon;                ///< C_i ⊆ E, CCW.
  std::vector<int> cuv_neighbors; ///< Def. 3: ids j whose UV edge E_i(j) lies on ∂U_i, ascending.
  std::vector<int> ball_overlaps; ///< Ids j with ‖q̂_i − q̂_j‖ ≤ ρ_i + ρ_j (constraint vacuous).
};

/// C_i of `self` against the given other robots only (the UV constraints of exactly those).
/// The result is exact for that set; with a subset of the team it is a superset of the true cell.
[[nodiscard]] CuvCell ComputeCuvCellAgainst(const Environment& environment, const RobotEstimate& self,
                                            std::span<const RobotEstimate> others, const CuvOptions& options = {});

/// C_i of robots[index] against the whole team: the reference cell.
[[nodiscard]] CuvCell ComputeCuvCell(const Environment& environment, std::span<const RobotEstimate> robots,
                                     std::size_t index, const CuvOptions& options = {});

/// The paper's construction (Alg. 1 with Prop. 1): C_i against the Voronoi neighbours of i only.
[[nodiscard]] CuvCell ComputePaperCuvCell(const Environment& environment, std::span<const RobotEstimate> robots,
                                          std::size_t index, const CuvOptions& options = {});

/// Answers "which robots have their estimate within `radius` of mine?" (a local range query,
/// e.g. by radio); must include at least every such robot, never `self`.
using NeighborhoodQuery = std::function<std::vector<RobotEstimate>(double radius)>;

/// A cell built from local information, and how far the robot had to look.
struct LocalCuvCell {
  CuvCell cell;
  double discovery_radius = 0.0;  ///< Final query radius 2 R, R = max_{x ∈ C_i} ‖x − q̂_i‖.
  int rounds = 0;                 ///< Number of range queries made.
};

/// Local discovery rule (docs/design.md §3). If robot k's constraint is active at x ∈ U_i then
/// ‖q̂_k − q̂_i‖ ≤ ‖x − q̂_i‖ + ‖x − q̂_k‖ ≤ 2‖x − q̂_i‖ ≤ 2R for any R bounding a superset of
/// U_i. Start from the robots within `initial_radius`, build the cell, query 2R, and repeat
/// until no new robot appears; R never grows, so this terminates, and the result equals
/// ComputeCuvCell against the whole team.
[[nodiscard]] LocalCuvCell ComputeLocalCuvCell(const Environment& environment, const RobotEstimate& self,
                                               const NeighborhoodQuery& query, double initial_radius,
                                               const CuvOptions& options = {});

/// Answers "which robots have their estimate in at least one of these discs, and in `within`?";
/// must include at least every such robot (more is allowed) and every robot whose ball overlaps
/// self's, never `self`.
using RegionQuery = std::function<std::vector<RobotEstimate>(std::span<const Disc> discs, const Disc& within)>;

/// The discs that hold every robot able to shape a cell inside `polygon`, plus a margin: robot
/// k is active at x only where ‖x − q̂_k‖ ≤ ‖x − q̂_i‖ − a_k ≤ ‖x − q̂_i‖, a half-plane (the
/// bisector's side of q̂_k), and a convex polygon meets a half-plane at one of its vertices v,
/// so k lies in B(v, ‖v − q̂_i‖). The disc of v is B(v, ‖v − q̂_i‖ + slack): a robot outside
/// all of them has every point of the polygon at least slack/2 on q̂_i's side of its bisector,
/// the margin the 2R rule gives (its disc B(q̂_i, 2R + slack) holds all of these discs).
[[nodiscard]] std::vector<Disc> ShapingDiscs(const Polygon& polygon, const Vec2& self, double slack);

/// The local discovery rule with the sharper query: start from the robots in the ShapingDiscs
/// of `start`, a polygon around q̂_i (V_i: its Voronoi neighbours, the paper's Alg. 1 set),
/// build the cell, and ask for the robots in its ShapingDiscs within a ring B(q̂_i, r): r
/// starts at the farthest robot known and doubles when a round brings nobody new; the cell
/// is rebuilt whenever someone new appears; done when a round brings nobody and r ≥ 2R + slack
/// (the ring holds every disc). A robot next to open space (its first cells reach far into an
/// empty region, R large) so asks for its neighbourhood first, whose robots shrink the cell,
/// not for everyone within 2R. The
/// result equals ComputeLocalCuvCell's and ComputeCuvCell's against the whole team, bit for bit
/// (robots beyond the discs satisfy their constraints with margin everywhere in the cell, so
/// they accept and reject no corner); discovery_radius is still 2R + slack, which bounds the
/// discs.
[[nodiscard]] LocalCuvCell ComputeLocalCuvCellInRegion(const Environment& environment, const RobotEstimate& self,
                                                       const RegionQuery& query, const Polygon& start,
                                                       const CuvOptions& options = {});

}  // namespace cuvtrack::geometry
