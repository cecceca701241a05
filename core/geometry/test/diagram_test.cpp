#include "core/geometry/diagram.h"
#include "core/oracle/scan_diagram.h"

#include <algorithm>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/geometry/test/scale_teams.h"
#include "core/geometry/voronoi.h"

namespace cuvtrack::geometry {
namespace {

/// Every field of two diagrams equal, doubles compared exactly.
void ExpectSameDiagram(const std::vector<RobotCells>& got, const std::vector<RobotCells>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    SCOPED_TRACE("robot " + std::to_string(i));
    EXPECT_EQ(got[i].id, want[i].id);
    EXPECT_EQ(got[i].voronoi, want[i].voronoi);
    EXPECT_EQ(got[i].voronoi_neighbors, want[i].voronoi_neighbors);
    EXPECT_EQ(got[i].cuv, want[i].cuv);
    EXPECT_EQ(got[i].cuv_neighbors, want[i].cuv_neighbors);
    EXPECT_EQ(got[i].ball_overlaps, want[i].ball_overlaps);
    EXPECT_EQ(got[i].car, want[i].car);
    EXPECT_EQ(got[i].discovery_radius, want[i].discovery_radius);
  }
}

TEST(Diagram, IndexedEqualsScanOnASpreadTeam) {
  const test::ScaleTeam team = test::LatticeTeam(196, false);
  ExpectSameDiagram(ComputeDiagram(team.environment, team.robots, 0.05),
                    oracle::ComputeDiagramByScan(team.environment, team.robots, 0.05));
}

TEST(Diagram, IndexedEqualsScanNextToAnEmptyHalf) {
  const test::ScaleTeam team = test::LatticeTeam(72, true);
  const std::vector<RobotCells> indexed = ComputeDiagram(team.environment, team.robots, 0.05);
  ExpectSameDiagram(indexed, oracle::ComputeDiagramByScan(team.environment, team.robots, 0.05));
  // The top row's cells do reach across the empty half (what made the 2R rule ask everyone).
  const double side = team.environment.polygon()[1].x();
  double reach = 0.0;
  for (const RobotCells& c : indexed)
    for (const Vec2& v : c.cuv) reach = std::max(reach, v.y());
  EXPECT_EQ(reach, side);
}

TEST(Diagram, IndexedEqualsScanOnClustersWithOverlaps) {
  // Two tight clusters far apart, large balls that overlap across a cluster, and a lone robot.
  std::mt19937_64 engine(11);
  std::vector<RobotEstimate> robots;
  for (int k = 0; k < 60; ++k) {
    const Vec2 centre = k % 2 == 0 ? Vec2(5, 5) : Vec2(95, 60);
    robots.push_back({1000 - 7 * k, centre + Vec2(2.0 * test::Unit(engine), 2.0 * test::Unit(engine)),
                      k % 10 == 0 ? 1.5 : 0.05 * test::Unit(engine)});
  }
  robots.push_back({3, {50, 95}, 0.0});
  const Environment environment({{0, 0}, {100, 0}, {100, 100}, {0, 100}});
  ExpectSameDiagram(ComputeDiagram(environment, robots, 0.0), oracle::ComputeDiagramByScan(environment, robots, 0.0));
}

TEST(Diagram, RobotCellsFromHeardBeaconsUseTheIndexToo) {
  const test::ScaleTeam team = test::LatticeTeam(100, true);
  const std::vector<RobotCells> scan = oracle::ComputeDiagramByScan(team.environment, team.robots, 0.0);
  for (std::size_t i = 0; i < team.robots.size(); i += 7)
    ExpectSameDiagram({ComputeRobotCells(team.environment, team.robots, i, 0.0)}, {scan[i]});
}

/// The error ValidateRobots reports for `robots` in the unit square.
std::string ValidationError(const std::vector<RobotEstimate>& robots) {
  try {
    ValidateRobots(Environment({{0, 0}, {1, 0}, {1, 1}, {0, 1}}), robots);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Diagram, ValidationReportsTheFirstProblemInInputOrder) {
  std::vector<RobotEstimate> robots;
  for (int k = 0; k < 20; ++k) robots.push_back({k, {0.05 + 0.04 * k, 0.5}, 0.01});
  EXPECT_EQ(ValidationError(robots), "");
  std::vector<RobotEstimate> bad = robots;
  bad[9].position = bad[4].position;
  bad[12].position = bad[4].position;
  bad[15].position.x() = 2.0;
  EXPECT_EQ(ValidationError(bad), "robots[9] (id 9): position coincides with robots[4] (id 4)");
  bad[7].rho = -1.0;
  EXPECT_EQ(ValidationError(bad), "robots[7] (id 7): rho must be finite and non-negative");
  bad = robots;
  bad[3].position.x() = 2.0;
  bad[6].position = bad[1].position;
  EXPECT_EQ(ValidationError(bad), "robots[3] (id 3): position lies outside the environment");
  bad = robots;
  bad[5].id = 2;
  bad[8].position = bad[2].position;
  EXPECT_EQ(ValidationError(bad), "robots[5] (id 2): id repeats robots[2]");
}

}  // namespace
}  // namespace cuvtrack::geometry
