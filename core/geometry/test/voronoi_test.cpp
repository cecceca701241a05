#include "core/geometry/voronoi.h"

#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "core/geometry/convex_polygon.h"

namespace cuvtrack::geometry {
namespace {

const Environment kSquare({{0, 0}, {10, 0}, {10, 10}, {0, 10}});

TEST(Voronoi, TwoRobotsSplitAlongBisector) {
  const std::vector<RobotEstimate> robots = {{7, {2, 5}, 0.1}, {3, {6, 5}, 0.1}};
  const VoronoiCell left = ComputeVoronoiCell(kSquare, robots, 0);
  EXPECT_DOUBLE_EQ(Area(left.polygon), 40.0);
  EXPECT_EQ(left.neighbors, std::vector<int>{3});
  const VoronoiCell right = ComputeVoronoiCell(kSquare, robots, 1);
  EXPECT_DOUBLE_EQ(Area(right.polygon), 60.0);
  EXPECT_EQ(right.neighbors, std::vector<int>{7});
}

TEST(Voronoi, NeighboursNeedAnEdgeNotAPoint) {
  // Four robots on a square's corners: diagonal pairs meet at one point only.
  const std::vector<RobotEstimate> robots = {{0, {2, 2}, 0}, {1, {8, 2}, 0}, {2, {8, 8}, 0}, {3, {2, 8}, 0}};
  EXPECT_EQ(ComputeVoronoiCell(kSquare, robots, 0).neighbors, (std::vector<int>{1, 3}));
  double total = 0.0;
  for (std::size_t i = 0; i < robots.size(); ++i) total += Area(ComputeVoronoiCell(kSquare, robots, i).polygon);
  EXPECT_NEAR(total, 100.0, 1e-9);
}

TEST(Voronoi, CollinearRobots) {
  const std::vector<RobotEstimate> robots = {{0, {1, 5}, 0}, {1, {3, 5}, 0}, {2, {9, 5}, 0}};
  const VoronoiCell middle = ComputeVoronoiCell(kSquare, robots, 1);
  EXPECT_DOUBLE_EQ(Area(middle.polygon), 40.0);  // x ∈ [2, 6]
  EXPECT_EQ(middle.neighbors, (std::vector<int>{0, 2}));
  EXPECT_EQ(ComputeVoronoiCell(kSquare, robots, 0).neighbors, std::vector<int>{1});
}

TEST(ValidateRobots, NamesTheOffendingRobot) {
  const auto message = [](const std::vector<RobotEstimate>& robots) {
    try {
      ValidateRobots(kSquare, robots);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message({{0, {1, 1}, 0}, {0, {2, 2}, 0}}), "robots[1] (id 0): id repeats robots[0]");
  EXPECT_EQ(message({{0, {1, 1}, 0}, {1, {11, 2}, 0}}), "robots[1] (id 1): position lies outside the environment");
  EXPECT_EQ(message({{0, {1, 1}, -0.1}}), "robots[0] (id 0): rho must be finite and non-negative");
  EXPECT_EQ(message({{0, {1, 1}, 0}, {5, {1, 1}, 0}}),
            "robots[1] (id 5): position coincides with robots[0] (id 0)");
  EXPECT_EQ(message({{0, {std::numeric_limits<double>::quiet_NaN(), 1}, 0}}),
            "robots[0] (id 0): position is not finite");
  EXPECT_EQ(message({{0, {0, 0}, 0}, {1, {10, 10}, 0}}), "no error");  // corners of E are in E
}

}  // namespace
}  // namespace cuvtrack::geometry
