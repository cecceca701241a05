#include "core/geometry/cuv_cell.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/geometry/convex_polygon.h"
#include "core/geometry/uv_cell.h"
#include "core/geometry/test/cuv_regression_teams.h"
#include "core/geometry/voronoi.h"

namespace cuvtrack::geometry {
namespace {

const Environment kBox({{-5, -5}, {5, -5}, {5, 5}, {-5, 5}});
/// The documented guarantee: C_i lies within 2 · tolerance_fraction · diam(E) of conv(U_i).
const double kTight = 2.0 * CuvOptions{}.tolerance_fraction * kBox.diameter();

TEST(CuvCell, TwoRobotsMatchTheHyperbolaInClosedForm) {
  // Foci (∓1, 0), a = (ρ_1 + ρ_2)/2 = 0.25, c = 1: the branch meets y = ±5 at
  // x = a·sqrt(1 + 25/b²), b² = c² − a² (eq. 8–9). C_1 is the box left of that line.
  const std::vector<RobotEstimate> robots = {{1, {-1, 0}, 0.25}, {2, {1, 0}, 0.25}};
  const CuvCell cell = ComputeCuvCell(kBox, robots, 0);
  const double corner = 0.25 * std::sqrt(1.0 + 25.0 / (1.0 - 0.0625));
  EXPECT_NEAR(Area(cell.polygon), 10.0 * (corner + 5.0), 10.0 * kTight);
  double max_x = -10.0;
  for (const Vec2& v : cell.polygon) max_x = std::max(max_x, v.x());
  EXPECT_NEAR(max_x, corner, kTight);
  EXPECT_GE(max_x, corner);  // conservative: never smaller
  EXPECT_EQ(cell.cuv_neighbors, std::vector<int>{2});
  EXPECT_TRUE(cell.ball_overlaps.empty());
}

TEST(CuvCell, ZeroRadiiGiveTheVoronoiCell) {
  const std::vector<RobotEstimate> robots = {{0, {-2, -1}, 0}, {1, {2, 1}, 0}, {2, {0, 3}, 0}, {3, {1, -3}, 0}};
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const CuvCell cuv = ComputeCuvCell(kBox, robots, i);
    const VoronoiCell voronoi = ComputeVoronoiCell(kBox, robots, i);
    EXPECT_LE(DirectedHausdorff(cuv.polygon, voronoi.polygon), kTight);
    EXPECT_LE(DirectedHausdorff(voronoi.polygon, cuv.polygon), 1e-12);
    EXPECT_EQ(cuv.cuv_neighbors, voronoi.neighbors);
  }
}

TEST(CuvCell, ContainsVoronoiCellAndUvSamples) {
  const std::vector<RobotEstimate> robots = {
      {0, {-3, -3}, 0.3}, {1, {0, 0}, 0.2}, {2, {3, 1}, 0.4}, {3, {-1, 3}, 0.1}, {4, {2, -3}, 0.25}};
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const CuvCell cuv = ComputeCuvCell(kBox, robots, i);
    for (const Vec2& v : ComputeVoronoiCell(kBox, robots, i).polygon) EXPECT_TRUE(Contains(cuv.polygon, v));
    for (double x = -5; x <= 5; x += 0.1)
      for (double y = -5; y <= 5; y += 0.1)
        if (IsInUvCell(kBox, {x, y}, i, robots)) {
          ASSERT_TRUE(Contains(cuv.polygon, {x, y})) << x << "," << y;
        }
  }
}

TEST(CuvCell, OverlappingBallsAreReportedAndVacuous) {
  const std::vector<RobotEstimate> robots = {{0, {0, 0}, 0.5}, {1, {0.8, 0}, 0.5}, {2, {-3, 0}, 0.1}};
  const CuvCell cell = ComputeCuvCell(kBox, robots, 0);
  EXPECT_EQ(cell.ball_overlaps, std::vector<int>{1});
  EXPECT_EQ(cell.cuv_neighbors, std::vector<int>{2});
  const CuvCell without = ComputeCuvCellAgainst(kBox, robots[0], std::vector<RobotEstimate>{robots[2]});
  EXPECT_NEAR(Area(cell.polygon), Area(without.polygon), 1e-12);
}

TEST(CuvCell, CollinearFociAndNearTouchingBalls) {
  const std::vector<RobotEstimate> robots = {{0, {-4, 0}, 0.2}, {1, {0, 0}, 0.3}, {2, {4, 0}, 0.2}, {3, {0.5 + 1e-9, 0}, 0.2}};
  // Robot 3 nearly touches robot 1 (distance ρ_1 + ρ_3 + 1e-9): its branch hugs the ray behind it.
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const CuvCell cuv = ComputeCuvCell(kBox, robots, i);
    ASSERT_GE(cuv.polygon.size(), 3u);
    EXPECT_TRUE(IsConvexCcw(cuv.polygon));
    EXPECT_TRUE(Contains(cuv.polygon, robots[i].position));
    for (double x = -5; x <= 5; x += 0.05)
      for (double y = -5; y <= 5; y += 0.05)
        if (IsInUvCell(kBox, {x, y}, i, robots)) {
          ASSERT_TRUE(Contains(cuv.polygon, {x, y})) << i << ": " << x << "," << y;
        }
  }
}

TEST(CuvCell, LocalDiscoveryEqualsWholeTeam) {
  std::vector<RobotEstimate> robots;
  for (int k = 0; k < 36; ++k)
    robots.push_back({k, {-4.5 + (k % 6) * 1.8 + 0.1 * std::sin(k), -4.5 + (k / 6) * 1.8 + 0.1 * std::cos(k)},
                      0.05 + 0.01 * (k % 5)});
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const auto query = [&](double radius) {
      std::vector<RobotEstimate> near;
      for (const RobotEstimate& r : robots)
        if (r.id != robots[i].id && (r.position - robots[i].position).norm() <= radius) near.push_back(r);
      return near;
    };
    const LocalCuvCell local = ComputeLocalCuvCell(kBox, robots[i], query, 2.0);
    const CuvCell global = ComputeCuvCell(kBox, robots, i);
    EXPECT_EQ(local.cell.polygon, global.polygon) << "robot " << i;
    EXPECT_EQ(local.cell.cuv_neighbors, global.cuv_neighbors);
    EXPECT_LT(local.discovery_radius, 10.0);
  }
}

// Finding 23: two robots packed 1.5e-6 m apart at a corner of E, seen from a robot 2.5 m away.
// Their relations p·x − a r = h are nearly the same plane, and the branch–branch corner between
// their arcs on ∂U_i was lost to cancellation: the polygon stayed right, both neighbours were
// dropped. The exact oracle (core/oracle/exact_cuv.h) measures arcs of 10 m and 1.4 m.
TEST(CuvCell, PackedPairFarAwayKeepsBothNeighbours) {
  const test::RegressionTeam team = test::PackedPairFarAway();
  EXPECT_EQ(ComputeCuvCell(Environment(team.environment), team.robots, 0).cuv_neighbors, (std::vector<int>{1, 4}));
}

// Finding 24: four robots within 1e-4 m of a corner of a 70 m environment. Robot 7's branch
// crosses a wall 2e-7 m before the corner, at t ≈ 1 − 1e-8 of a 20 m wall; ρ ≈ 1e-14 makes the
// wall quadratic a near double root that loses half its digits, the root came out beyond
// 1 + 1e-9 and was dropped before polishing, and robot 7 (an arc of 6e-5 m) with it.
TEST(CuvCell, CrossingJustInsideACornerIsKept) {
  const test::RegressionTeam team = test::CrossingJustInsideACorner();
  EXPECT_EQ(ComputeCuvCell(Environment(team.environment), team.robots, 0).cuv_neighbors,
            (std::vector<int>{1, 7, 10}));
}

// Finding 34: a pair 1e-9 m from touching, both 1e-8 m below the top wall, robot 0 2e-6 m from
// the right wall. Robot 0's needle bite takes only a sliver of E off robot 1's cell; the wall
// quadratics written about robot 1 cancelled to a double root on the needle's axis and lost
// both crossings, and C_1 was cut along a diagonal of the box (half of E missing).
TEST(CuvCell, NeedleIntoACornerKeepsItsWallCrossings) {
  const test::RegressionTeam team = test::NeedleIntoACorner();
  const Environment environment(team.environment);
  const CuvCell cell = ComputeCuvCell(environment, team.robots, 0);
  EXPECT_GT(Area(cell.polygon), (1.0 - 1e-6) * Area(environment.polygon()));
  EXPECT_TRUE(Contains(cell.polygon, Vec2(-3.9999880876674343, -49.0)));  // on the right wall, in U_1
}

// Two robots mirrored in the box's diagonal, ρ = 0: their bisector is the diagonal, which
// meets the walls exactly at two corners of E (t = 0 or 1 on each wall), and rounding puts
// the computed crossing a hair on either side. Both crossings must be kept (the wall slack),
// or the whole-diagonal arc loses an end and the neighbour goes unreported.
TEST(CuvCell, ABisectorThroughTwoCornersKeepsItsNeighbour) {
  for (int k = 0; k < 30; ++k) {
    const double a = -4.3 + 0.29 * k;
    const double b = 3.7 - 0.23 * k;
    if (std::abs(a - b) < 0.1) continue;
    const std::vector<RobotEstimate> robots = {{1, {a, b}, 0.0}, {2, {b, a}, 0.0}};
    EXPECT_EQ(ComputeCuvCell(kBox, robots, 0).cuv_neighbors, std::vector<int>{2}) << "a = " << a << ", b = " << b;
    EXPECT_EQ(ComputeCuvCell(kBox, robots, 1).cuv_neighbors, std::vector<int>{1}) << "a = " << a << ", b = " << b;
  }
}

}  // namespace
}  // namespace cuvtrack::geometry
