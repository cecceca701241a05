#include "harness/cli/cells_output.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/geometry/convex_polygon.h"
#include "core/geometry/diagram.h"
#include "harness/cli/cells_input.h"

namespace cuvtrack::cli {
namespace {

using nlohmann::json;

// Bitwise, so that -0.0 ≠ 0.0 and the test checks exact round-tripping, not closeness.
void ExpectSameBits(const json& printed, double expected, const std::string& where) {
  ASSERT_TRUE(printed.is_number()) << where;
  EXPECT_EQ(std::bit_cast<std::uint64_t>(printed.get<double>()), std::bit_cast<std::uint64_t>(expected))
      << where << ": printed " << printed.dump() << ", computed " << expected;
}

void ExpectPolygonRoundTrips(const json& printed, const geometry::Polygon& polygon, const std::string& where) {
  ASSERT_TRUE(printed.is_array()) << where;
  ASSERT_EQ(printed.size(), polygon.size()) << where;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    ASSERT_EQ(printed[k].size(), 2u) << where;
    ExpectSameBits(printed[k][0], polygon[k].x(), where + "[" + std::to_string(k) + "][0]");
    ExpectSameBits(printed[k][1], polygon[k].y(), where + "[" + std::to_string(k) + "][1]");
  }
}

struct Diagram {
  CellsInput input;
  std::vector<geometry::RobotCells> cells;
};

Diagram ComputeFile(const std::string& path) {
  CellsInput input = ReadCellsInput(path);
  std::vector<geometry::RobotCells> cells = geometry::ComputeDiagram(input.environment, input.robots, input.b_buffer);
  return Diagram{.input = std::move(input), .cells = std::move(cells)};
}

TEST(CellsOutputTest, PrintedNumbersParseBackToTheComputedBits) {
  const Diagram diagram = ComputeFile(std::string(CUV_EXAMPLES_DIR) + "/cells_default.json");
  const json parsed = json::parse(DumpCellsJson(CellsToJson(diagram.cells)));
  ASSERT_EQ(parsed.at("robots").size(), diagram.cells.size());
  for (std::size_t k = 0; k < diagram.cells.size(); ++k) {
    const geometry::RobotCells& cell = diagram.cells[k];
    const json& robot = parsed["robots"][k];
    const std::string where = "robots[" + std::to_string(k) + "]";
    EXPECT_EQ(robot.at("id").get<int>(), cell.id);
    ExpectSameBits(robot.at("rho"), cell.rho, where + ".rho");
    ExpectPolygonRoundTrips(robot.at("voronoi"), cell.voronoi, where + ".voronoi");
    ExpectPolygonRoundTrips(robot.at("cuv"), cell.cuv, where + ".cuv");
    if (cell.car) {
      ExpectPolygonRoundTrips(robot.at("car"), *cell.car, where + ".car");
    } else {
      EXPECT_TRUE(robot.at("car").is_null()) << where;
    }
    EXPECT_EQ(robot.at("voronoi_neighbors").get<std::vector<int>>(), cell.voronoi_neighbors);
    EXPECT_EQ(robot.at("cuv_neighbors").get<std::vector<int>>(), cell.cuv_neighbors);
    EXPECT_EQ(robot.at("ball_overlaps").get<std::vector<int>>(), cell.ball_overlaps);
  }
}

TEST(CellsOutputTest, HardDoublesRoundTrip) {
  const std::vector<double> values = {0.1,
                                      1.0 / 3.0,
                                      -0.0,
                                      std::numeric_limits<double>::denorm_min(),
                                      std::numeric_limits<double>::min(),
                                      std::numeric_limits<double>::max(),
                                      std::nextafter(1.0, 2.0),
                                      std::nextafter(10.0, 0.0),
                                      123456789.123456789,
                                      -2.5e-17};
  geometry::Polygon polygon;
  for (std::size_t k = 0; k + 1 < values.size(); k += 2) polygon.emplace_back(values[k], values[k + 1]);
  const json parsed = json::parse(PolygonToJson(polygon).dump());
  ExpectPolygonRoundTrips(parsed, polygon, "polygon");
}

TEST(CellsOutputTest, DocumentHasExactlyTheContractKeysInOrder) {
  const Diagram diagram = ComputeFile(std::string(CUV_CLI_TEST_DATA_DIR) + "/issue_example.json");
  const nlohmann::ordered_json document = CellsToJson(diagram.cells);
  ASSERT_EQ(document.size(), 1u);
  ASSERT_TRUE(document.contains("robots"));
  const std::vector<std::string> expected = {"id",           "rho",         "voronoi",
                                             "cuv",          "car",         "voronoi_neighbors",
                                             "cuv_neighbors", "ball_overlaps"};
  for (const auto& robot : document["robots"]) {
    std::vector<std::string> keys;
    for (const auto& [key, value] : robot.items()) keys.push_back(key);
    EXPECT_EQ(keys, expected);
  }
  EXPECT_EQ(document["robots"][0]["voronoi_neighbors"], nlohmann::ordered_json::array({1}));
}

TEST(CellsOutputTest, PolygonsAreCounterClockwiseWithoutClosingVertex) {
  const Diagram diagram = ComputeFile(std::string(CUV_EXAMPLES_DIR) + "/cells_default.json");
  const json parsed = json::parse(DumpCellsJson(CellsToJson(diagram.cells)));
  for (const auto& robot : parsed["robots"]) {
    for (const char* key : {"voronoi", "cuv", "car"}) {
      if (robot[key].is_null()) continue;
      geometry::Polygon polygon;
      for (const auto& vertex : robot[key]) polygon.emplace_back(vertex[0].get<double>(), vertex[1].get<double>());
      ASSERT_GE(polygon.size(), 3u) << key;
      EXPECT_GT(geometry::SignedArea(polygon), 0.0) << key << " of robot " << robot["id"];
      EXPECT_NE(polygon.front(), polygon.back()) << key << " of robot " << robot["id"];
    }
  }
}

TEST(CellsOutputTest, OverlappingBallsHaveNoCarAndAreListed) {
  const Diagram diagram = ComputeFile(std::string(CUV_CLI_TEST_DATA_DIR) + "/overlapping_balls.json");
  const json parsed = json::parse(DumpCellsJson(CellsToJson(diagram.cells)));
  const json& robots = parsed["robots"];
  ASSERT_EQ(robots.size(), 3u);
  EXPECT_TRUE(robots[0]["car"].is_null());
  EXPECT_TRUE(robots[1]["car"].is_null());
  EXPECT_EQ(robots[0]["ball_overlaps"], json::array({1}));
  EXPECT_EQ(robots[1]["ball_overlaps"], json::array({0}));
  EXPECT_EQ(robots[2]["ball_overlaps"], json::array());
  EXPECT_TRUE(robots[2]["car"].is_array());
  // The cells are still computed: an overlap is a state, not an error.
  EXPECT_GE(robots[0]["cuv"].size(), 3u);
}

TEST(CellsOutputTest, NonFiniteCoordinatesAreAnInternalError) {
  geometry::RobotCells cell;
  cell.voronoi = {{0, 0}, {1, 0}, {0, std::numeric_limits<double>::quiet_NaN()}};
  const std::vector<geometry::RobotCells> cells = {cell};
  EXPECT_THROW((void)CellsToJson(cells), std::logic_error);
}

}  // namespace
}  // namespace cuvtrack::cli
