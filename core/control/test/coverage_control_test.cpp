#include "core/control/coverage_control.h"

#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/geometry/car.h"
#include "core/geometry/convex_polygon.h"
#include "core/geometry/environment.h"
#include "core/geometry/voronoi.h"

namespace cuvtrack::control {
namespace {

using geometry::Polygon;
using geometry::Vec2;

constexpr double kEps = 1e-12;

/// M = [0, 2]², CCW from the origin.
const Polygon kSquare = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};

/// True when x lies on ∂M up to `tolerance`: in M grown by it, not in M shrunk by it.
bool OnBoundary(const Polygon& polygon, const Vec2& x, double tolerance = 1e-9) {
  return geometry::Contains(polygon, x, tolerance) && !geometry::Contains(polygon, x, -tolerance);
}

MotionParams Params(double gain, double max_speed, double time_step) {
  MotionParams params;
  params.gain = gain;
  params.max_speed = max_speed;
  params.time_step = time_step;
  return params;
}

TEST(MotionModeName, NamesEveryMode) {
  EXPECT_EQ(MotionModeName(MotionMode::kToGoal), "to_goal");
  EXPECT_EQ(MotionModeName(MotionMode::kAtGoal), "at_goal");
  EXPECT_EQ(MotionModeName(MotionMode::kDeadlockAvoidance), "deadlock_avoidance");
  EXPECT_EQ(MotionModeName(MotionMode::kNoSafeRegion), "no_safe_region");
}

TEST(LimitedVelocity, IsProportionalWhenSlow) {
  const Vec2 u = LimitedVelocity({0, 0}, {0.3, 0.4}, Params(0.5, 2.0, 1.0));
  EXPECT_NEAR((u - Vec2(0.15, 0.2)).norm(), 0.0, kEps);
}

TEST(LimitedVelocity, CapsTheSpeedAndKeepsTheDirection) {
  const Vec2 u = LimitedVelocity({1, 1}, {31, 41}, Params(1.0, 2.0, 0.1));
  EXPECT_NEAR(u.norm(), 2.0, kEps);
  EXPECT_NEAR(geometry::Cross(u, Vec2(30, 40)), 0.0, 1e-9);
  EXPECT_GT(u.dot(Vec2(30, 40)), 0.0);
}

TEST(LimitedVelocity, NeverOvershootsTheGoal) {
  // k Δt = 10 > 1: the bare law u = −k(q̂ − q*) would jump 9 times past the goal.
  const MotionParams params = Params(10.0, 5.0, 1.0);
  const Vec2 estimate(1, 2);
  const Vec2 goal(1.3, 2.4);
  const Vec2 u = LimitedVelocity(estimate, goal, params);
  EXPECT_LE(u.norm() * params.time_step, (goal - estimate).norm() + kEps);
  EXPECT_NEAR((estimate + u * params.time_step - goal).norm(), 0.0, kEps);
}

TEST(LimitedVelocity, IsZeroAtTheGoal) {
  EXPECT_EQ(LimitedVelocity({3, 4}, {3, 4}, MotionParams{}), Vec2::Zero());
}

TEST(PlanCoverageMotion, HoldsWithoutASafeRegion) {
  for (const std::optional<Polygon>& car : {std::optional<Polygon>{}, std::optional<Polygon>{Polygon{}}}) {
    const MotionCommand command = PlanCoverageMotion({1, 1}, car, {5, 5}, MotionParams{});
    EXPECT_EQ(command.mode, MotionMode::kNoSafeRegion);
    EXPECT_EQ(command.velocity, Vec2::Zero());
    EXPECT_EQ(command.goal, Vec2(1, 1));
  }
}

TEST(PlanCoverageMotion, HeadsForTheClosestPointOfTheCarWhenTheCentroidIsOutside) {
  const MotionParams params = Params(1.0, 0.5, 1.0);
  const MotionCommand command = PlanCoverageMotion({1, 1}, kSquare, {5, 3}, params);
  EXPECT_EQ(command.mode, MotionMode::kToGoal);
  EXPECT_NEAR((command.goal - Vec2(2, 2)).norm(), 0.0, kEps);  // q*, a vertex here
  EXPECT_NEAR((command.velocity - Vec2(0.5, 0.5).normalized() * 0.5).norm(), 0.0, kEps);
}

TEST(PlanCoverageMotion, ReentersTheCarAfterALocalizationJump) {
  // q̂ = (3, 1.5) outside M = [0, 2]², c = (1.5, 0.2) inside: first back to the nearest point
  // (2, 1.5) of M, so that the step ends in M (heading for c directly would end at (2.1, 1.3),
  // still outside M, with v_max Δt = 1.0 < the 1.7 to c).
  const MotionParams params = Params(1.0, 1.0, 1.0);
  const MotionCommand first = PlanCoverageMotion({3, 1.5}, kSquare, {1.5, 0.2}, params);
  EXPECT_EQ(first.mode, MotionMode::kToGoal);
  EXPECT_EQ(first.goal, Vec2(2, 1.5));
  EXPECT_NEAR((first.velocity - Vec2(-1, 0)).norm(), 0.0, kEps);
  // Inside again, it heads for c.
  const MotionCommand second = PlanCoverageMotion({2, 1.5}, kSquare, {1.5, 0.2}, params);
  EXPECT_EQ(second.goal, Vec2(1.5, 0.2));
}

TEST(PlanCoverageMotion, HoldsAtACentroidInsideTheCar) {
  MotionParams params;
  params.arrival_tolerance = 1e-3;
  const MotionCommand command = PlanCoverageMotion({1.0005, 1}, kSquare, {1, 1}, params);
  EXPECT_EQ(command.mode, MotionMode::kAtGoal);
  EXPECT_EQ(command.velocity, Vec2::Zero());
  EXPECT_EQ(command.goal, Vec2(1.0005, 1));
  // Just outside the tolerance it still moves.
  EXPECT_EQ(PlanCoverageMotion({1.002, 1}, kSquare, {1, 1}, params).mode, MotionMode::kToGoal);
}

TEST(PlanCoverageMotion, RunsAlgorithm8AtTheBoundaryWithTheCentroidOutside) {
  MotionParams params = Params(1.0, 1.0, 1.0);
  params.b_buffer = 0.3;
  // At q* = (2, 1) on the right edge, facing c = (5, 1) (east): right is south.
  const MotionCommand command = PlanCoverageMotion({2, 1}, kSquare, {5, 1}, params);
  EXPECT_EQ(command.mode, MotionMode::kDeadlockAvoidance);
  EXPECT_NEAR((command.goal - Vec2(2, 0.7)).norm(), 0.0, kEps);
  EXPECT_NEAR((command.velocity - Vec2(0, -0.3)).norm(), 0.0, kEps);
}

TEST(PlanCoverageMotion, Algorithm8IsNoNoOpAtZeroBuffer) {
  const MotionParams params = Params(1.0, 0.4, 0.5);  // b_buffer = 0: step v_max·Δt = 0.2
  const MotionCommand command = PlanCoverageMotion({2, 1}, kSquare, {5, 1}, params);
  EXPECT_EQ(command.mode, MotionMode::kDeadlockAvoidance);
  EXPECT_NEAR((command.goal - Vec2(2, 0.8)).norm(), 0.0, kEps);
  EXPECT_GT(command.velocity.norm(), 0.0);
}

TEST(PlanCoverageMotion, ToleratesAnEstimateJustOffTheBoundary) {
  MotionParams params = Params(1.0, 1.0, 1.0);
  params.arrival_tolerance = 1e-6;
  const MotionCommand command = PlanCoverageMotion({2 + 5e-7, 1}, kSquare, {5, 1}, params);
  EXPECT_EQ(command.mode, MotionMode::kDeadlockAvoidance);
  EXPECT_TRUE(OnBoundary(kSquare, command.goal));
  EXPECT_LT(command.goal.y(), 1.0);
}

TEST(EffectiveDeadlockStep, FollowsTheDefaultRule) {
  MotionParams params = Params(1.0, 0.4, 0.5);
  EXPECT_DOUBLE_EQ(EffectiveDeadlockStep(params), 0.2);  // v_max·Δt at b_buffer = 0
  params.b_buffer = 0.05;
  EXPECT_DOUBLE_EQ(EffectiveDeadlockStep(params), 0.05);  // Alg. 8 as printed
  params.deadlock_step = 0.7;
  EXPECT_DOUBLE_EQ(EffectiveDeadlockStep(params), 0.7);  // explicit
}

/// Expects DeadlockAvoidanceWaypoint(M, p, c, step, 1e-9) within `error` of `expected`.
void ExpectWaypoint(const Polygon& car, const Vec2& p, const Vec2& c, double step, const Vec2& expected,
                    double error = kEps) {
  const std::optional<Vec2> waypoint = DeadlockAvoidanceWaypoint(car, p, c, step, 1e-9);
  ASSERT_TRUE(waypoint.has_value()) << "p = " << p.transpose() << ", c = " << c.transpose();
  EXPECT_LE((*waypoint - expected).norm(), error)
      << "p = " << p.transpose() << ", c = " << c.transpose() << ": got " << waypoint->transpose();
}

TEST(DeadlockAvoidanceWaypoint, OnAnEdgeMovesRightByTheStep) {
  // Bottom edge, facing north (into M): right is east, the CCW direction.
  ExpectWaypoint(kSquare, {1, 0}, {1, 5}, 0.25, {1.25, 0});
  // Top edge, facing north (out of M): right is east, the clockwise direction.
  ExpectWaypoint(kSquare, {1, 2}, {1, 5}, 0.25, {1.25, 2});
}

TEST(DeadlockAvoidanceWaypoint, OnAnEdgeStopsAtTheRightHandVertex) {
  // b_v = 0.2 < step = 0.5: min(b_v, step) lands exactly on the vertex (2, 0).
  ExpectWaypoint(kSquare, {2, 0.2}, {5, 0.2}, 0.5, {2, 0}, 0.0);
}

TEST(DeadlockAvoidanceWaypoint, AtAVertexTakesTheRightHandEdge) {
  // Vertex (2, 2) facing north-east: the edges go west and south; south is to the right.
  ExpectWaypoint(kSquare, {2, 2}, {5, 5}, 0.5, {2, 1.5});
  // Facing south-west from the same vertex, west is to the right.
  ExpectWaypoint(kSquare, {2, 2}, {1, 0}, 0.5, {1.5, 2});
}

TEST(DeadlockAvoidanceWaypoint, AtAVertexMovesAtMostTheEdgeLength) {
  ExpectWaypoint(kSquare, {2, 2 - 1e-10}, {5, 5}, 3.0, {2, 0}, 0.0);
}

TEST(DeadlockAvoidanceWaypoint, BreaksTiesClockwise) {
  // c = p: no facing direction, so the clockwise way (west on the bottom edge).
  ExpectWaypoint(kSquare, {1, 0}, {1, 0}, 0.25, {0.75, 0});
}

TEST(DeadlockAvoidanceWaypoint, StaysOnTheBoundaryOfASlantedPolygon) {
  const Polygon pentagon = {{0, 0}, {3, -1}, {4.5, 1.5}, {2, 3.5}, {-0.5, 2}};
  ASSERT_TRUE(geometry::IsConvexCcw(pentagon));
  const double step = 0.4;
  for (std::size_t k = 0; k < pentagon.size(); ++k) {
    const Vec2& a = pentagon[k];
    const Vec2& b = pentagon[(k + 1) % pentagon.size()];
    const Vec2 outward = Vec2((b - a).y(), -(b - a).x()).normalized();
    for (const double t : {0.0, 0.03, 0.5, 0.97}) {
      const Vec2 p = a + t * (b - a);
      const Vec2 c = p + 3.0 * outward + Vec2(0.2, -0.1);  // a centroid outside M, near the normal
      const auto waypoint = DeadlockAvoidanceWaypoint(pentagon, p, c, step, 1e-9);
      ASSERT_TRUE(waypoint.has_value()) << "edge " << k << " t " << t;
      EXPECT_TRUE(OnBoundary(pentagon, *waypoint)) << "edge " << k << " t " << t;
      if (t > 0.0) {
        // On the edge interior the move follows the edge toward a, by min(b_v, step).
        const double b_v = t * (b - a).norm();
        EXPECT_NEAR((*waypoint - p).norm(), std::min(b_v, step), 1e-9) << "edge " << k << " t " << t;
        EXPECT_NEAR(geometry::Cross(*waypoint - p, b - a), 0.0, 1e-9);
        EXPECT_LT((*waypoint - a).norm(), (p - a).norm());
      } else {
        EXPECT_NEAR((*waypoint - p).norm(), step, 1e-9);  // every edge is longer than the step
      }
    }
  }
}

TEST(DeadlockAvoidanceWaypoint, NeedsTheBoundaryAndAPositiveStep) {
  EXPECT_FALSE(DeadlockAvoidanceWaypoint(kSquare, {1, 1}, {5, 1}, 0.5, 1e-6).has_value());     // interior
  EXPECT_FALSE(DeadlockAvoidanceWaypoint(kSquare, {2.01, 1}, {5, 1}, 0.5, 1e-3).has_value());  // outside
  EXPECT_TRUE(DeadlockAvoidanceWaypoint(kSquare, {2.0005, 1}, {5, 1}, 0.5, 1e-3).has_value());
  EXPECT_FALSE(DeadlockAvoidanceWaypoint(kSquare, {2, 1}, {5, 1}, 0.0, 1e-6).has_value());
  EXPECT_FALSE(DeadlockAvoidanceWaypoint(kSquare, {2, 1}, {5, 1}, -1.0, 1e-6).has_value());
  EXPECT_FALSE(DeadlockAvoidanceWaypoint(Polygon{}, {2, 1}, {5, 1}, 0.5, 1e-6).has_value());
}

TEST(PlanBaselineMotion, GoesStraightToTheTarget) {
  const MotionCommand moving = PlanBaselineMotion({0, 0}, {10, 0}, Params(1.0, 2.0, 1.0));
  EXPECT_EQ(moving.mode, MotionMode::kToGoal);
  EXPECT_EQ(moving.goal, Vec2(10, 0));
  EXPECT_NEAR((moving.velocity - Vec2(2, 0)).norm(), 0.0, kEps);
  const MotionCommand arrived = PlanBaselineMotion({10, 0}, {10, 0}, MotionParams{});
  EXPECT_EQ(arrived.mode, MotionMode::kAtGoal);
  EXPECT_EQ(arrived.velocity, Vec2::Zero());
}

/// Expects std::invalid_argument whose message names `field`.
template <class F>
void ExpectRejected(F&& call, const std::string& field) {
  try {
    call();
    ADD_FAILURE() << "no exception for " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(MotionParams, RejectsBadValuesByName) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    double MotionParams::*field;
    double value;
    std::string name;
  };
  const std::vector<Case> cases = {
      {&MotionParams::gain, 0.0, "gain"},
      {&MotionParams::gain, nan, "gain"},
      {&MotionParams::max_speed, -1.0, "max_speed"},
      {&MotionParams::max_speed, inf, "max_speed"},
      {&MotionParams::time_step, 0.0, "time_step"},
      {&MotionParams::b_buffer, -0.1, "b_buffer"},
      {&MotionParams::deadlock_step, -0.1, "deadlock_step"},
      {&MotionParams::arrival_tolerance, -1e-9, "arrival_tolerance"},
  };
  for (const Case& c : cases) {
    MotionParams params;
    params.*(c.field) = c.value;
    ExpectRejected([&] { (void)LimitedVelocity({0, 0}, {1, 0}, params); }, c.name);
    ExpectRejected([&] { (void)PlanCoverageMotion({1, 1}, kSquare, {5, 1}, params); }, c.name);
    ExpectRejected([&] { (void)PlanCoverageMotion({1, 1}, std::nullopt, {5, 1}, params); }, c.name);
    ExpectRejected([&] { (void)PlanBaselineMotion({0, 0}, {1, 0}, params); }, c.name);
    ExpectRejected([&] { (void)EffectiveDeadlockStep(params); }, c.name);
  }
  EXPECT_NO_THROW((void)EffectiveDeadlockStep(Params(1.0, 0.0, 1.0)));  // v_max = 0 is allowed
}

TEST(MotionParams, RejectsNonFinitePointsAndBadPolygons) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const MotionParams params;
  ExpectRejected([&] { (void)LimitedVelocity({nan, 0}, {1, 0}, params); }, "estimate");
  ExpectRejected([&] { (void)PlanCoverageMotion({1, 1}, kSquare, {nan, 1}, params); }, "target");
  ExpectRejected([&] { (void)PlanBaselineMotion({0, nan}, {1, 0}, params); }, "estimate");
  ExpectRejected([&] { (void)DeadlockAvoidanceWaypoint(kSquare, {nan, 0}, {1, 0}, 0.1, 0.0); }, "position");
  ExpectRejected([&] { (void)DeadlockAvoidanceWaypoint(kSquare, {2, 1}, {5, 1}, nan, 0.0); }, "step");
  ExpectRejected([&] { (void)DeadlockAvoidanceWaypoint(kSquare, {2, 1}, {5, 1}, 0.1, -1.0); }, "tolerance");
  const Polygon clockwise(kSquare.rbegin(), kSquare.rend());
  ExpectRejected([&] { (void)DeadlockAvoidanceWaypoint(clockwise, {2, 1}, {5, 1}, 0.1, 0.0); }, "car");
  ExpectRejected([&] { (void)PlanCoverageMotion({1, 1}, clockwise, {5, 1}, params); }, "car");
  ExpectRejected([&] { (void)PlanCoverageMotion({1, 1}, Polygon{{0, 0}, {1, 0}}, {5, 1}, params); }, "car");
}

// ---- Closed loop: Alg. 2 with fixed goals (the antipodal experiment) ----

struct LoopResult {
  int arrival_step = -1;  ///< First step after which every robot holds at its goal; −1 if never.
  double min_clearance = std::numeric_limits<double>::infinity();  ///< min ‖q̂_i − q̂_j‖ − ρ_i − ρ_j.
  int deadlock_moves = 0;  ///< Robot-steps in kDeadlockAvoidance.
  std::vector<Vec2> final_positions;
};

double MinClearance(const std::vector<geometry::RobotEstimate>& robots) {
  double clearance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < robots.size(); ++i)
    for (std::size_t j = i + 1; j < robots.size(); ++j)
      clearance = std::min(clearance, (robots[i].position - robots[j].position).norm() - robots[i].rho -
                                          robots[j].rho);
  return clearance;
}

/// Runs Alg. 2 synchronously in E = [−10, 10]² with perfect localization (q = q̂): every
/// robot computes V_i, M_i = ComputeCar(V_i, ρ, b_buffer) and a command from the same
/// snapshot, then all move by u·Δt.
LoopResult RunFixedGoals(const std::vector<Vec2>& starts, const std::vector<Vec2>& goals, double rho,
                         const MotionParams& params, int max_steps) {
  const geometry::Environment environment({{-10, -10}, {10, -10}, {10, 10}, {-10, 10}});
  std::vector<geometry::RobotEstimate> robots;
  for (std::size_t i = 0; i < starts.size(); ++i) robots.push_back({static_cast<int>(i), starts[i], rho});
  LoopResult result;
  result.min_clearance = MinClearance(robots);
  for (int step = 0; step < max_steps && result.arrival_step < 0; ++step) {
    std::vector<MotionCommand> commands;
    for (std::size_t i = 0; i < robots.size(); ++i) {
      const geometry::VoronoiCell cell = geometry::ComputeVoronoiCell(environment, robots, i);
      const auto car = geometry::ComputeCar(cell.polygon, robots[i].rho, params.b_buffer);
      commands.push_back(PlanCoverageMotion(robots[i].position, car, goals[i], params));
    }
    bool all_at_goal = true;
    for (std::size_t i = 0; i < robots.size(); ++i) {
      robots[i].position += commands[i].velocity * params.time_step;
      all_at_goal = all_at_goal && commands[i].mode == MotionMode::kAtGoal;
      if (commands[i].mode == MotionMode::kDeadlockAvoidance) ++result.deadlock_moves;
    }
    result.min_clearance = std::min(result.min_clearance, MinClearance(robots));
    if (all_at_goal) result.arrival_step = step;
  }
  for (const geometry::RobotEstimate& robot : robots) result.final_positions.push_back(robot.position);
  return result;
}

void ExpectSafeArrival(const LoopResult& result, const std::vector<Vec2>& goals) {
  EXPECT_GE(result.arrival_step, 0) << "not all robots reached their goals";
  EXPECT_GE(result.min_clearance, -1e-9) << "uncertainty balls overlapped";
  EXPECT_GT(result.deadlock_moves, 0) << "the head-on approach should have needed Alg. 8";
  for (std::size_t i = 0; i < goals.size(); ++i)
    EXPECT_LE((result.final_positions[i] - goals[i]).norm(), 1e-6) << "robot " << i;
}

TEST(ClosedLoop, TwoRobotsHeadOnSwapSafely) {
  MotionParams params = Params(2.0, 1.0, 0.5);  // b_buffer = 0: Alg. 8 steps v_max·Δt = 0.5
  const std::vector<Vec2> starts = {{-4, 0}, {4, 0}};
  const std::vector<Vec2> goals = {starts[1], starts[0]};
  const LoopResult result = RunFixedGoals(starts, goals, 0.5, params, 400);
  ExpectSafeArrival(result, goals);
}

TEST(ClosedLoop, TwoRobotsHeadOnSwapSafelyWithABuffer) {
  MotionParams params = Params(2.0, 1.0, 0.5);
  params.b_buffer = 0.5;  // = v_max·Δt, the asynchronous-safe choice
  const std::vector<Vec2> starts = {{-4, 0.0}, {4, 0.0}};
  const std::vector<Vec2> goals = {starts[1], starts[0]};
  const LoopResult result = RunFixedGoals(starts, goals, 0.3, params, 400);
  ExpectSafeArrival(result, goals);
  EXPECT_GE(result.min_clearance, 2 * params.b_buffer - 1e-9);  // CARs keep b_buffer to the bisector
}

TEST(ClosedLoop, FourRobotAntipodalSwapSafely) {
  const MotionParams params = Params(2.0, 1.0, 0.5);
  const std::vector<Vec2> starts = {{4, 4}, {-4, 4}, {-4, -4}, {4, -4}};
  const std::vector<Vec2> goals = {starts[2], starts[3], starts[0], starts[1]};
  const LoopResult result = RunFixedGoals(starts, goals, 0.5, params, 1000);
  ExpectSafeArrival(result, goals);
}

TEST(PlanRecoveryMotion, HeadsForTheDeepestPointOfTheVoronoiCellWithoutLosingDepth) {
  // V_i = [0, 10] × [0, 2]; the robot sits 0.1 from the bottom edge near the left end.
  const Polygon cell = {{0, 0}, {10, 0}, {10, 2}, {0, 2}};
  const MotionParams params = Params(1.0, 0.5, 1.0);
  Vec2 q(0.5, 0.1);
  double depth = 0.1;
  for (int step = 0; step < 40; ++step) {
    const MotionCommand c = PlanRecoveryMotion(q, cell, params);
    EXPECT_EQ(c.mode, MotionMode::kNoSafeRegion);
    ASSERT_LE(c.velocity.norm(), 0.5 + 1e-12);
    q += c.velocity * params.time_step;
    const double now = std::min({q.x(), q.y(), 10 - q.x(), 2 - q.y()});
    ASSERT_GE(now, depth - 1e-12);  // the clearance never shrinks
    depth = now;
  }
  EXPECT_NEAR((q - Vec2(5, 1)).norm(), 0.0, 1e-6);
  EXPECT_EQ(PlanRecoveryMotion(q, cell, params).velocity, Vec2::Zero());
  EXPECT_THROW(static_cast<void>(PlanRecoveryMotion(q, Polygon{}, params)), std::invalid_argument);
}

}  // namespace
}  // namespace cuvtrack::control
