#pragma once
/// @file
/// One step of the distributed coverage controller (Alg. 2, lines 5–11) with the CAR of
/// Def. 4 and the deadlock avoidance of Alg. 8 (Appendix A), and the baseline of ref. [9].
///
/// Decision (docs/design.md §4): Alg. 2 (lines 7–10) runs Alg. 8 whenever the centroid c lies
/// outside int(M_i); Sec. 3.3 says the robot first goes to q* = argmin_{x ∈ M_i} ‖x − c‖ and
/// runs Alg. 8 only once it has reached ∂M_i. We follow Sec. 3.3: read literally, Alg. 2 would
/// never move a robot whose centroid lies outside its CAR toward q*.
///
/// Safety (Prop. 2): every motion planned here runs along a segment from q̂ to a goal in M_i;
/// M_i is convex, so when q̂ ∈ M_i the whole step stays in M_i. This holds when all robots
/// replan from the same snapshot every Δt; with asynchronous updates it needs
/// b_buffer ≥ v_max·Δt (docs/design.md §4).
///
/// Known limitation of Alg. 8 (a heuristic of Zhou et al.): if the neighbours do not move,
/// the next step goes back to the same q*, so a robot can oscillate along ∂M_i. The deadlocks
/// it breaks are the mutual ones, where the neighbours move too.

#include <cstdint>
#include <optional>
#include <string_view>

#include "core/geometry/types.h"

namespace cuvtrack::control {

/// Parameters of the single-integrator controller q̇ = u and of Alg. 8.
struct MotionParams {
  /// k of u = −k(q̂ − q*), 1/s; must be finite and > 0.
  double gain = 1.0;
  /// v_max, m/s; must be finite and ≥ 0.
  double max_speed = 2.0;
  /// Δt between two replanning steps, s; must be finite and > 0.
  double time_step = 1.0;
  /// b_buffer of Def. 4, m (used for the Alg. 8 step); must be finite and ≥ 0.
  double b_buffer = 0.0;
  /// Length of one Alg. 8 move, m; must be finite and ≥ 0. 0 means the default rule of
  /// EffectiveDeadlockStep (Alg. 8 as printed moves by b_buffer, a no-op at b_buffer = 0).
  double deadlock_step = 0.0;
  /// ‖q̂ − q*‖ at or below which the robot has reached q*, and the distance within which a
  /// point counts as on ∂M_i, m; must be finite and ≥ 0.
  double arrival_tolerance = 1e-6;
};

/// What a robot does in one step.
enum class MotionMode : std::uint8_t {
  kToGoal,             ///< Moving toward q* (or the baseline's target).
  kAtGoal,             ///< At q* = c: holding.
  kDeadlockAvoidance,  ///< At q* on ∂M_i with c outside M_i: moving to the Alg. 8 waypoint.
  kNoSafeRegion,       ///< M_i is empty: holding, or recovering (PlanRecoveryMotion).
};

/// "to_goal", "at_goal", "deadlock_avoidance" or "no_safe_region".
[[nodiscard]] std::string_view MotionModeName(MotionMode mode);

/// The motion of one robot for one step of length Δt.
struct MotionCommand {
  /// Where the robot heads this step (q*, the target, or the Alg. 8 waypoint); the estimate
  /// itself when holding.
  geometry::Vec2 goal = geometry::Vec2::Zero();
  /// u, with ‖u‖ ≤ v_max and ‖u‖Δt ≤ ‖q̂ − goal‖ (never overshoots the goal).
  geometry::Vec2 velocity = geometry::Vec2::Zero();
  /// Which branch of the controller produced the command.
  MotionMode mode = MotionMode::kAtGoal;
};

/// Throws std::invalid_argument naming the field (e.g. "MotionParams.gain") unless
/// gain > 0, max_speed ≥ 0, time_step > 0, b_buffer ≥ 0, deadlock_step ≥ 0 and
/// arrival_tolerance ≥ 0, all finite. Every function taking MotionParams calls it.
void ValidateMotionParams(const MotionParams& params);

/// The step length of Alg. 8: deadlock_step if > 0, else b_buffer if > 0, else v_max·Δt
/// (so that the Alg. 8 move is as long as one step of the robot and not a no-op).
[[nodiscard]] double EffectiveDeadlockStep(const MotionParams& params);

/// Velocity toward `goal`: with e = goal − q̂, u = k e scaled to
///   ‖u‖ = min(k‖e‖, v_max, ‖e‖/Δt),
/// so ‖u‖ ≤ v_max and q̂ + uΔt lies on the segment [q̂, goal] (no overshoot). Zero when
/// q̂ = goal. Throws std::invalid_argument for bad params or a non-finite point.
[[nodiscard]] geometry::Vec2 LimitedVelocity(const geometry::Vec2& estimate, const geometry::Vec2& goal,
                                             const MotionParams& params);

/// Alg. 2, lines 5–11 for one robot with the CUV method (Sec. 3.3). `target` is the weighted
/// centroid c of the robot's CUV cell (or a fixed goal, as in the antipodal experiment);
/// `car` is M_i (nullopt, or an empty polygon, when M_i is empty). With tolerance
/// τ = arrival_tolerance:
///  - M_i empty: hold, kNoSafeRegion.
///  - q̂ farther than τ outside M_i (after a localization jump, or because the neighbours
///    moved): move toward the closest point of M_i to q̂ (kToGoal), so the step ends inside
///    M_i whenever M_i is within v_max Δt. Prop. 2 needs every planned step to end in M_i;
///    the straight path to q* from outside may stay outside M_i for several steps.
///  - q* = argmin_{x ∈ M_i} ‖x − c‖. If ‖q̂ − q*‖ > τ: move toward q* (kToGoal); the path
///    stays in M_i since M_i is convex.
///  - else if ‖c − q*‖ ≤ τ (c ∈ M_i): hold, kAtGoal.
///  - else the robot sits at q* ∈ ∂M_i with c outside M_i, the deadlock condition of
///    Zhou et al.: move toward DeadlockAvoidanceWaypoint(M_i, q̂, c, EffectiveDeadlockStep,
///    τ + a relative rounding slack of 1e-12, since q* is on ∂M_i only up to rounding)
///    (kDeadlockAvoidance); with no waypoint (a zero step), hold at q̂ (kDeadlockAvoidance).
/// Throws std::invalid_argument for bad params, a non-finite point, or a non-empty `car` that
/// has fewer than three vertices, a non-finite vertex or is not counter-clockwise.
[[nodiscard]] MotionCommand PlanCoverageMotion(const geometry::Vec2& estimate,
                                               const std::optional<geometry::Polygon>& car,
                                               const geometry::Vec2& target, const MotionParams& params);

/// What a robot with an empty CAR does (Def. 4: M_i is empty when the ball of radius
/// b_i + b_buffer fits nowhere in V_i, e.g. after neighbours crowded in or the estimate jumped).
/// Holding still is not safe, since the estimate keeps moving with the localization error
/// while the neighbours' do too. Instead the robot heads for the deepest point of V_i (the
/// centre of its largest inscribed disc, geometry::DeepestPoint): the distance to ∂V_i is
/// concave on V_i, so it never decreases along the way, every step increases the clearance
/// from each bisector and wall, and M_i reappears as soon as the depth exceeds b_i + b_buffer.
/// kNoSafeRegion, with velocity toward that point (zero when already there). Throws as
/// LimitedVelocity, and std::invalid_argument ("voronoi_cell") for an empty cell.
[[nodiscard]] MotionCommand PlanRecoveryMotion(const geometry::Vec2& estimate, const geometry::Polygon& voronoi_cell,
                                               const MotionParams& params);

/// The baseline of ref. [9]: Voronoi cells of the estimates, no uncertainty and no CAR. The
/// robot goes straight to `target` (the centroid of its Voronoi cell): kToGoal while
/// ‖q̂ − target‖ > arrival_tolerance, else hold (kAtGoal). Throws as LimitedVelocity.
[[nodiscard]] MotionCommand PlanBaselineMotion(const geometry::Vec2& estimate, const geometry::Vec2& target,
                                               const MotionParams& params);

/// Alg. 8 with the right-hand rule. "Right" is as seen facing the target c from the position
/// p: a direction d along ∂M goes to the right when (c − p) × d < 0. Of the two directions
/// along ∂M the one with the smaller (c − p) × d/‖d‖ is taken; on a tie (c = p, or c − p
/// parallel to an edge) the clockwise one, i.e. decreasing boundary parameter of the CCW M.
///  - p within `tolerance` of a vertex v of M: move from v along the adjacent edge that goes
///    to the right by min(step, that edge's length). Alg. 8 line 2 allows either edge; we
///    take the right one because all robots turning the same way breaks symmetric deadlocks
///    such as the antipodal swap (two robots turning opposite ways could block each other
///    again). In PlanCoverageMotion's deadlock branch c − q* lies in the normal cone of M at
///    q*, so "right" there is always clockwise along ∂M (the tie rule agrees).
///  - else p within `tolerance` of an edge: from the foot of p on that edge, move along it to
///    the right by min(b_v, step), b_v the distance to that edge's endpoint on the right.
/// The waypoint lies on ∂M. nullopt when M is empty, step ≤ 0, or p is farther than
/// `tolerance` from ∂M. Precondition: M convex, counter-clockwise, no repeated vertices (as
/// geometry::ComputeCar returns). Throws std::invalid_argument ("position", "target", "step",
/// "tolerance", "car") for a non-finite point or step, a negative or non-finite tolerance, or
/// a non-empty M with fewer than three vertices, a non-finite vertex or clockwise.
[[nodiscard]] std::optional<geometry::Vec2> DeadlockAvoidanceWaypoint(const geometry::Polygon& car,
                                                                      const geometry::Vec2& position,
                                                                      const geometry::Vec2& target, double step,
                                                                      double tolerance);

}  // namespace cuvtrack::control
