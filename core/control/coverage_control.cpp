#include "core/control/coverage_control.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/geometry/convex_polygon.h"

namespace cuvtrack::control {
namespace {

using geometry::Polygon;
using geometry::Vec2;

/// A point argument and the name it is reported under.
struct NamedPoint {
  std::string_view name;
  const Vec2& point;
};

[[noreturn]] void Reject(std::string_view name, std::string_view requirement) {
  throw std::invalid_argument(std::string(name) + ": " + std::string(requirement));
}

void RequireFinite(std::initializer_list<NamedPoint> points) {
  for (const NamedPoint& p : points)
    if (!p.point.allFinite()) Reject(p.name, "must be finite");
}

/// M empty, or ≥ 3 finite vertices in counter-clockwise order.
void RequireCar(const Polygon& car) {
  if (car.empty()) return;
  if (car.size() < 3) Reject("car", "must be empty or have at least three vertices");
  for (const Vec2& v : car)
    if (!v.allFinite()) Reject("car", "vertices must be finite");
  if (geometry::SignedArea(car) <= 0.0) Reject("car", "must be counter-clockwise with positive area");
}

/// The one validation of every entry point taking MotionParams.
void Validate(const MotionParams& params, std::initializer_list<NamedPoint> points) {
  ValidateMotionParams(params);
  RequireFinite(points);
}

/// Hold at q̂: velocity 0, goal = q̂.
MotionCommand Hold(const Vec2& estimate, MotionMode mode) { return {estimate, Vec2::Zero(), mode}; }

MotionCommand MoveToward(const Vec2& estimate, const Vec2& goal, const MotionParams& params, MotionMode mode) {
  return {goal, LimitedVelocity(estimate, goal, params), mode};
}

/// How far q* = a + t(b − a) may lie off ∂M by rounding: a few ulps of the coordinates.
double BoundaryRoundoff(const Polygon& car, const Vec2& on_boundary) {
  constexpr double kRelative = 1e-12;
  return kRelative * (1.0 + on_boundary.cwiseAbs().maxCoeff() + geometry::Diameter(car));
}

/// True when, facing `facing`, `forward` goes more to the right than `backward`:
/// facing × forward/‖forward‖ < facing × backward/‖backward‖. A tie goes to `backward`.
bool ForwardIsRight(const Vec2& facing, const Vec2& forward, const Vec2& backward) {
  return geometry::Cross(facing, forward) / forward.norm() < geometry::Cross(facing, backward) / backward.norm();
}

/// The point `step` from `start` toward `end` along the segment, or `end` itself when the
/// segment is not longer than `step`.
Vec2 AdvanceAlong(const Vec2& start, const Vec2& end, double step) {
  const double length = (end - start).norm();
  if (length <= step) return end;
  return start + (step / length) * (end - start);
}

/// Index of the vertex nearest to p.
std::size_t NearestVertex(const Polygon& car, const Vec2& p) {
  std::size_t best = 0;
  for (std::size_t k = 1; k < car.size(); ++k)
    if ((car[k] - p).squaredNorm() < (car[best] - p).squaredNorm()) best = k;
  return best;
}

/// The edge (car[k], car[k+1]) nearest to p and the foot of p on it.
struct EdgeFoot {
  std::size_t edge = 0;
  Vec2 foot = Vec2::Zero();
};

EdgeFoot NearestEdge(const Polygon& car, const Vec2& p) {
  EdgeFoot best;
  double best_distance = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < car.size(); ++k) {
    const Vec2 foot = geometry::ClosestPoint(Polygon{car[k], car[(k + 1) % car.size()]}, p);
    const double distance = (foot - p).norm();
    if (distance < best_distance) {
      best_distance = distance;
      best = {k, foot};
    }
  }
  return best;
}

/// Alg. 8 line 2: from vertex k along the adjacent edge to the right.
Vec2 VertexWaypoint(const Polygon& car, std::size_t k, const Vec2& facing, double step) {
  const std::size_t n = car.size();
  const Vec2& next = car[(k + 1) % n];
  const Vec2& previous = car[(k + n - 1) % n];
  const Vec2& vertex = car[k];
  const bool forward = ForwardIsRight(facing, next - vertex, previous - vertex);
  return AdvanceAlong(vertex, forward ? next : previous, step);
}

/// Alg. 8 lines 4–5: from the foot on edge (a, b) toward its right-hand endpoint, by
/// min(b_v, step).
Vec2 EdgeWaypoint(const Polygon& car, const EdgeFoot& on, const Vec2& facing, double step) {
  const Vec2& a = car[on.edge];
  const Vec2& b = car[(on.edge + 1) % car.size()];
  const bool forward = ForwardIsRight(facing, b - a, a - b);
  return AdvanceAlong(on.foot, forward ? b : a, step);
}

}  // namespace

std::string_view MotionModeName(MotionMode mode) {
  switch (mode) {
    case MotionMode::kToGoal:
      return "to_goal";
    case MotionMode::kAtGoal:
      return "at_goal";
    case MotionMode::kDeadlockAvoidance:
      return "deadlock_avoidance";
    case MotionMode::kNoSafeRegion:
      return "no_safe_region";
  }
  return "unknown";
}

void ValidateMotionParams(const MotionParams& params) {
  const auto require = [](double value, bool ok, std::string_view field, std::string_view requirement) {
    if (!std::isfinite(value) || !ok) Reject(std::string("MotionParams.") + std::string(field), requirement);
  };
  require(params.gain, params.gain > 0.0, "gain", "must be finite and > 0");
  require(params.max_speed, params.max_speed >= 0.0, "max_speed", "must be finite and >= 0");
  require(params.time_step, params.time_step > 0.0, "time_step", "must be finite and > 0");
  require(params.b_buffer, params.b_buffer >= 0.0, "b_buffer", "must be finite and >= 0");
  require(params.deadlock_step, params.deadlock_step >= 0.0, "deadlock_step", "must be finite and >= 0");
  require(params.arrival_tolerance, params.arrival_tolerance >= 0.0, "arrival_tolerance",
          "must be finite and >= 0");
}

double EffectiveDeadlockStep(const MotionParams& params) {
  Validate(params, {});
  if (params.deadlock_step > 0.0) return params.deadlock_step;
  if (params.b_buffer > 0.0) return params.b_buffer;
  return params.max_speed * params.time_step;
}

Vec2 LimitedVelocity(const Vec2& estimate, const Vec2& goal, const MotionParams& params) {
  Validate(params, {{"estimate", estimate}, {"goal", goal}});
  const Vec2 error = goal - estimate;
  const double distance = error.norm();
  if (distance == 0.0) return Vec2::Zero();
  const double speed = std::min({params.gain * distance, params.max_speed, distance / params.time_step});
  return (speed / distance) * error;
}

MotionCommand PlanCoverageMotion(const Vec2& estimate, const std::optional<Polygon>& car, const Vec2& target,
                                 const MotionParams& params) {
  Validate(params, {{"estimate", estimate}, {"target", target}});
  if (!car.has_value() || car->empty()) return Hold(estimate, MotionMode::kNoSafeRegion);
  RequireCar(*car);
  const double tolerance = params.arrival_tolerance;
  // Outside M_i (the estimate moved with the localization error, or the neighbours did):
  // re-enter at the nearest point first, so that the step ends in M_i whenever M_i is within
  // reach; from outside, the straight path to q* may stay outside M_i for several steps.
  const Vec2 entry = geometry::ClosestPoint(*car, estimate);
  if ((entry - estimate).norm() > tolerance) return MoveToward(estimate, entry, params, MotionMode::kToGoal);
  const Vec2 closest = geometry::ClosestPoint(*car, target);  // q*, Alg. 2 line 6
  if ((estimate - closest).norm() > tolerance) return MoveToward(estimate, closest, params, MotionMode::kToGoal);
  if ((target - closest).norm() <= tolerance) return Hold(estimate, MotionMode::kAtGoal);
  // At q* ∈ ∂M with c outside M: Alg. 8. q̂ is within τ of q*, and q* within rounding of ∂M.
  const std::optional<Vec2> waypoint = DeadlockAvoidanceWaypoint(
      *car, estimate, target, EffectiveDeadlockStep(params), tolerance + BoundaryRoundoff(*car, closest));
  if (!waypoint.has_value()) return Hold(estimate, MotionMode::kDeadlockAvoidance);
  return MoveToward(estimate, *waypoint, params, MotionMode::kDeadlockAvoidance);
}

MotionCommand PlanRecoveryMotion(const Vec2& estimate, const Polygon& voronoi_cell, const MotionParams& params) {
  Validate(params, {{"estimate", estimate}});
  if (voronoi_cell.empty()) Reject("voronoi_cell", "must not be empty");
  const Vec2 deepest = geometry::DeepestPoint(voronoi_cell).point;
  if ((estimate - deepest).norm() <= params.arrival_tolerance) return Hold(estimate, MotionMode::kNoSafeRegion);
  return MoveToward(estimate, deepest, params, MotionMode::kNoSafeRegion);
}

MotionCommand PlanBaselineMotion(const Vec2& estimate, const Vec2& target, const MotionParams& params) {
  Validate(params, {{"estimate", estimate}, {"target", target}});
  if ((estimate - target).norm() <= params.arrival_tolerance) return Hold(estimate, MotionMode::kAtGoal);
  return MoveToward(estimate, target, params, MotionMode::kToGoal);
}

std::optional<Vec2> DeadlockAvoidanceWaypoint(const Polygon& car, const Vec2& position, const Vec2& target,
                                              double step, double tolerance) {
  RequireFinite({{"position", position}, {"target", target}});
  if (!std::isfinite(step)) Reject("step", "must be finite");
  if (!std::isfinite(tolerance) || tolerance < 0.0) Reject("tolerance", "must be finite and >= 0");
  RequireCar(car);
  if (car.empty() || step <= 0.0) return std::nullopt;
  const Vec2 facing = target - position;
  const std::size_t vertex = NearestVertex(car, position);
  if ((car[vertex] - position).norm() <= tolerance) return VertexWaypoint(car, vertex, facing, step);
  const EdgeFoot on = NearestEdge(car, position);
  if ((on.foot - position).norm() <= tolerance) return EdgeWaypoint(car, on, facing, step);
  return std::nullopt;
}

}  // namespace cuvtrack::control
