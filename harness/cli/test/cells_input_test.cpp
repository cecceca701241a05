#include "harness/cli/cells_input.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "harness/cli/test/input_error_test_util.h"

namespace cuvtrack::cli {
namespace {

constexpr const char* kSquare = R"("environment": [[0,0],[10,0],[10,10],[0,10]])";

// A document with the square environment, the given robots array and extra top-level members.
std::string Doc(const std::string& robots, const std::string& extra = "") {
  return std::string("{") + kSquare + R"(, "robots": )" + robots + (extra.empty() ? "" : ", " + extra) + "}";
}

// The message of the InputError that parsing `text` throws (see InputErrorOf).
std::string ErrorOf(const std::string& text) { return test::InputErrorOf(ParseCellsInput, text); }

using ErrorCase = test::InputErrorCase;

class CellsInputErrorTest : public ::testing::TestWithParam<ErrorCase> {};

TEST_P(CellsInputErrorTest, NamesTheFieldAndTheProblem) {
  EXPECT_EQ(ErrorOf(GetParam().text), GetParam().message);
}

const std::string kRobot0 = R"({"id": 0, "position": [2,3], "rho": 0.3})";

INSTANTIATE_TEST_SUITE_P(
    AllErrors, CellsInputErrorTest,
    ::testing::Values(
        // Document structure.
        ErrorCase{"NotAnObject", "[1, 2]", "expected an object, got an array"},
        ErrorCase{"UnknownTopLevelKey", Doc("[" + kRobot0 + "]", R"("seed": 1)"),
                  "seed: unknown key (allowed: environment, robots, c, b_buffer)"},
        ErrorCase{"MissingEnvironment", R"({"robots": [)" + kRobot0 + "]}", "environment: missing"},
        ErrorCase{"MissingRobots", std::string("{") + kSquare + "}", "robots: missing"},
        ErrorCase{"DuplicateTopLevelKey", Doc("[" + kRobot0 + "]", R"("c": 2, "c": 3)"), "c: duplicate key"},
        ErrorCase{"DuplicateRobotKey", Doc(R"([{"id": 0, "position": [2,3], "rho": 0.3, "rho": -1}])"),
                  "robots[0].rho: duplicate key"},
        ErrorCase{"DuplicateKeyInSecondRobot",
                  Doc("[" + kRobot0 + R"(, {"id": 1, "id": 2, "position": [5,5], "rho": 0}])"),
                  "robots[1].id: duplicate key"},
        // Environment.
        ErrorCase{"EnvironmentNotArray", R"({"environment": {"x": 1}, "robots": [)" + kRobot0 + "]}",
                  "environment: expected an array, got an object"},
        ErrorCase{"EnvironmentTooFewVertices", R"({"environment": [[0,0],[1,0]], "robots": [)" + kRobot0 + "]}",
                  "environment: expected at least 3 vertices, got 2"},
        ErrorCase{"EnvironmentVertexShape", R"({"environment": [[0,0],[10,0],[10]], "robots": [)" + kRobot0 + "]}",
                  "environment[2]: expected a point [x, y], got an array of 1"},
        ErrorCase{"EnvironmentVertexType",
                  R"({"environment": [[0,0],["10",0],[10,10]], "robots": [)" + kRobot0 + "]}",
                  "environment[1][0]: expected a number, got a string"},
        ErrorCase{"EnvironmentNotConvex",
                  R"({"environment": [[0,0],[10,0],[10,10],[5,5],[0,10]], "robots": [)" + kRobot0 + "]}",
                  "environment: is not convex"},
        ErrorCase{"EnvironmentZeroArea", R"({"environment": [[0,0],[5,0],[10,0]], "robots": [)" + kRobot0 + "]}",
                  "environment: has zero area"},
        // Robots array.
        ErrorCase{"RobotsNotArray", Doc(R"({"id": 0})"), "robots: expected an array, got an object"},
        ErrorCase{"RobotsEmpty", Doc("[]"), "robots: expected at least one robot"},
        ErrorCase{"RobotNotObject", Doc("[" + kRobot0 + ", 7]"), "robots[1]: expected an object, got a number"},
        ErrorCase{"UnknownRobotKey", Doc("[" + kRobot0 + R"(, {"id": 1, "position": [7,3], "radius": 0.3}])"),
                  "robots[1].radius: unknown key (allowed: id, position, rho, covariance)"},
        // Ids.
        ErrorCase{"MissingId", Doc(R"([{"position": [2,3], "rho": 0.3}])"), "robots[0].id: missing"},
        ErrorCase{"IdNotInteger", Doc(R"([{"id": 0.5, "position": [2,3], "rho": 0.3}])"),
                  "robots[0].id: expected an integer, got 0.5"},
        ErrorCase{"IdString", Doc(R"([{"id": "a", "position": [2,3], "rho": 0.3}])"),
                  "robots[0].id: expected a number, got a string"},
        ErrorCase{"IdBoolean", Doc(R"([{"id": true, "position": [2,3], "rho": 0.3}])"),
                  "robots[0].id: expected a number, got a boolean"},
        ErrorCase{"IdTooLarge", Doc(R"([{"id": 4294967296, "position": [2,3], "rho": 0.3}])"),
                  "robots[0].id: out of range for a 32-bit integer"},
        ErrorCase{"IdTooNegative", Doc(R"([{"id": -2147483649, "position": [2,3], "rho": 0.3}])"),
                  "robots[0].id: out of range for a 32-bit integer"},
        ErrorCase{"IdRealTooLarge", Doc(R"([{"id": 1e10, "position": [2,3], "rho": 0.3}])"),
                  "robots[0].id: out of range for a 32-bit integer"},
        ErrorCase{"DuplicateId",
                  Doc(R"([{"id": 4, "position": [2,3], "rho": 0.3}, {"id": 4, "position": [7,3], "rho": 0.3}])"),
                  "robots[1].id: duplicate id 4 (also robots[0])"},
        // Positions.
        ErrorCase{"MissingPosition", Doc(R"([{"id": 0, "rho": 0.3}])"), "robots[0].position: missing"},
        ErrorCase{"PositionShape", Doc(R"([{"id": 0, "position": [2,3,4], "rho": 0.3}])"),
                  "robots[0].position: expected a point [x, y], got an array of 3"},
        ErrorCase{"PositionNull", Doc(R"([{"id": 0, "position": [2,null], "rho": 0.3}])"),
                  "robots[0].position[1]: expected a number, got null"},
        ErrorCase{"PositionOutside", Doc("[" + kRobot0 + R"(, {"id": 1, "position": [12,3], "rho": 0.3}])"),
                  "robots[1].position: outside the environment"},
        ErrorCase{"PositionHugeOutside", Doc(R"([{"id": 0, "position": [1e308,3], "rho": 0.3}])"),
                  "robots[0].position: outside the environment"},
        ErrorCase{"PositionsCoincide", Doc("[" + kRobot0 + R"(, {"id": 1, "position": [2.0,3.0], "rho": 0.1}])"),
                  "robots[1].position: coincides with robots[0]"},
        ErrorCase{"PositionsCoincideSignedZero",
                  Doc(R"([{"id": 0, "position": [0,3], "rho": 0}, {"id": 1, "position": [-0.0,3], "rho": 0}])"),
                  "robots[1].position: coincides with robots[0]"},
        // Radius.
        ErrorCase{"NegativeRho", Doc(R"([{"id": 0, "position": [2,3], "rho": -0.3}])"),
                  "robots[0].rho: negative (must be >= 0)"},
        ErrorCase{"RhoString", Doc(R"([{"id": 0, "position": [2,3], "rho": "0.3"}])"),
                  "robots[0].rho: expected a number, got a string"},
        ErrorCase{"RhoOverflow", Doc(R"([{"id": 0, "position": [2,3], "rho": 1e400}])"),
                  "invalid JSON: number overflow parsing '1e400'"},
        ErrorCase{"RhoAndCovariance",
                  Doc(R"([{"id": 0, "position": [2,3], "rho": 0.3, "covariance": [[1,0],[0,1]]}])"),
                  "robots[0]: give exactly one of rho or covariance, not both"},
        ErrorCase{"NeitherRhoNorCovariance", Doc(R"([{"id": 0, "position": [2,3]}])"),
                  "robots[0]: missing rho or covariance (give exactly one)"},
        // Covariance.
        ErrorCase{"CovarianceNotSymmetric",
                  Doc("[" + kRobot0 + R"(, {"id": 1, "position": [7,3], "covariance": [[0.01,0.005],[0,0.02]]}])"),
                  "robots[1].covariance: not symmetric"},
        ErrorCase{"CovarianceNotPsd",
                  Doc("[" + kRobot0 + R"(, {"id": 1, "position": [7,3], "covariance": [[0.01,0],[0,-0.02]]}])"),
                  "robots[1].covariance: not positive semi-definite"},
        ErrorCase{"CovarianceIndefinite",
                  Doc(R"([{"id": 0, "position": [2,3], "covariance": [[0.01,0.02],[0.02,0.01]]}])"),
                  "robots[0].covariance: not positive semi-definite"},
        ErrorCase{"CovarianceShape", Doc(R"([{"id": 0, "position": [2,3], "covariance": [[1,0]]}])"),
                  "robots[0].covariance: expected a 2x2 matrix [[a, b], [c, d]], got an array of 1"},
        ErrorCase{"CovarianceRowShape", Doc(R"([{"id": 0, "position": [2,3], "covariance": [[1,0],[0]]}])"),
                  "robots[0].covariance[1]: expected a matrix row [a, b], got an array of 1"},
        ErrorCase{"CovarianceEntryType", Doc(R"([{"id": 0, "position": [2,3], "covariance": [[1,0],[0,"x"]]}])"),
                  "robots[0].covariance[1][1]: expected a number, got a string"},
        ErrorCase{"CovarianceScalar", Doc(R"([{"id": 0, "position": [2,3], "covariance": 0.01}])"),
                  "robots[0].covariance: expected a 2x2 matrix [[a, b], [c, d]], got a number"},
        // Scalars.
        ErrorCase{"CZero", Doc("[" + kRobot0 + "]", R"("c": 0)"), "c: must be > 0"},
        ErrorCase{"CNegative", Doc("[" + kRobot0 + "]", R"("c": -3)"), "c: must be > 0"},
        ErrorCase{"CString", Doc("[" + kRobot0 + "]", R"("c": "3")"), "c: expected a number, got a string"},
        ErrorCase{"BBufferNegative", Doc("[" + kRobot0 + "]", R"("b_buffer": -0.01)"),
                  "b_buffer: negative (must be >= 0)"},
        ErrorCase{"BBufferNull", Doc("[" + kRobot0 + "]", R"("b_buffer": null)"),
                  "b_buffer: expected a number, got null"}),
    test::InputErrorCaseName);

TEST(CellsInputTest, SyntaxErrorsAreReportedWithTheirPosition) {
  const std::string message = ErrorOf(Doc("[" + kRobot0));
  EXPECT_EQ(message.rfind("invalid JSON: parse error at line 1, column ", 0), 0u) << message;
  EXPECT_EQ(ErrorOf("").rfind("invalid JSON: ", 0), 0u);
  EXPECT_EQ(ErrorOf("{} {}").rfind("invalid JSON: ", 0), 0u);
  EXPECT_EQ(ErrorOf("{\"c\": NaN}").rfind("invalid JSON: ", 0), 0u);
  EXPECT_EQ(ErrorOf("{\"c\": Infinity}").rfind("invalid JSON: ", 0), 0u);
  EXPECT_EQ(ErrorOf("// comment\n{}").rfind("invalid JSON: ", 0), 0u);
}

// Geometry's own checks run after the parser's and are located by the element they name.
TEST(CellsInputTest, GeometryChecksKeepTheirLocation) {
  try {
    (void)ParseCellsInput(Doc(R"([{"id": 0, "position": [5,5], "rho": 0},
                                  {"id": 1, "position": [5,5.0000000000001], "rho": 0}])"));
    FAIL() << "accepted nearly coincident robots";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field().rfind("robots[1]", 0), 0u) << e.what();
    EXPECT_NE(e.problem().find("coincides"), std::string::npos) << e.what();
  }
}

TEST(CellsInputTest, IssueExampleParses) {
  const CellsInput input = ParseCellsInput(Doc(
      R"([{"id": 0, "position": [2,3], "rho": 0.3},
          {"id": 1, "position": [7,3], "covariance": [[0.01,0],[0,0.02]]}])",
      R"("c": 3.0, "b_buffer": 0.05)"));
  ASSERT_EQ(input.robots.size(), 2u);
  EXPECT_EQ(input.robots[0].id, 0);
  EXPECT_EQ(input.robots[0].position, geometry::Vec2(2, 3));
  EXPECT_EQ(input.robots[0].rho, 0.3);
  EXPECT_EQ(input.robots[1].id, 1);
  EXPECT_DOUBLE_EQ(input.robots[1].rho, 3.0 * std::sqrt(0.02));
  EXPECT_EQ(input.c, 3.0);
  EXPECT_EQ(input.b_buffer, 0.05);
  EXPECT_EQ(input.environment.polygon().size(), 4u);
}

TEST(CellsInputTest, DefaultsAndCScaling) {
  const std::string robots = R"([{"id": 7, "position": [5,5], "covariance": [[0.04,0],[0,0.01]]}])";
  const CellsInput defaults = ParseCellsInput(Doc(robots));
  EXPECT_EQ(defaults.c, 3.0);
  EXPECT_EQ(defaults.b_buffer, 0.0);
  EXPECT_DOUBLE_EQ(defaults.robots[0].rho, 3.0 * 0.2);
  const CellsInput scaled = ParseCellsInput(Doc(robots, R"("c": 2)"));
  EXPECT_DOUBLE_EQ(scaled.robots[0].rho, 2.0 * 0.2);
}

TEST(CellsInputTest, AcceptsIntegralRealIdsAndBoundaryValues) {
  const CellsInput input = ParseCellsInput(Doc(
      R"([{"id": 2.0, "position": [0,0], "rho": 0},
          {"id": -2147483648, "position": [10,10], "covariance": [[0,0],[0,0]]},
          {"id": 2147483647, "position": [5,0], "rho": 1e-300}])"));
  ASSERT_EQ(input.robots.size(), 3u);
  EXPECT_EQ(input.robots[0].id, 2);
  EXPECT_EQ(input.robots[1].id, -2147483648);
  EXPECT_EQ(input.robots[1].rho, 0.0);
  EXPECT_EQ(input.robots[2].id, 2147483647);
}

TEST(CellsInputTest, AcceptsClockwiseEnvironmentAndKeepsRobotOrder) {
  const CellsInput input = ParseCellsInput(
      R"({"environment": [[0,0],[0,10],[10,10],[10,0]],
          "robots": [{"id": 9, "position": [1,1], "rho": 0.1}, {"id": 3, "position": [9,9], "rho": 0.1}]})");
  ASSERT_EQ(input.robots.size(), 2u);
  EXPECT_EQ(input.robots[0].id, 9);
  EXPECT_EQ(input.robots[1].id, 3);
}

// Every prefix of a valid document is either valid or an InputError; nothing else escapes.
TEST(CellsInputTest, TruncatedDocumentsNeverCrash) {
  const std::string text = Doc(
      R"([{"id": 0, "position": [2,3], "rho": 0.3},
          {"id": 1, "position": [7,3], "covariance": [[0.01,0],[0,0.02]]}])",
      R"("c": 3.0, "b_buffer": 0.05)");
  for (std::size_t length = 0; length < text.size(); ++length) {
    try {
      (void)ParseCellsInput(text.substr(0, length));
      ADD_FAILURE() << "a strict prefix parsed: " << text.substr(0, length);
    } catch (const InputError&) {
    }
  }
}

TEST(CellsInputTest, ReadReportsMissingFilesAndSyntaxByPath) {
  try {
    (void)ReadCellsInput("/nonexistent/cells.json");
    FAIL() << "accepted a missing file";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/cells.json: cannot be read: No such file or directory");
  }
  const std::string syntax = std::string(CUV_CLI_TEST_DATA_DIR) + "/bad_syntax.json";
  try {
    (void)ReadCellsInput(syntax);
    FAIL() << "accepted bad syntax";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), syntax);
    EXPECT_EQ(e.problem().rfind("invalid JSON: ", 0), 0u) << e.problem();
  }
  try {
    (void)ReadCellsInput(CUV_CLI_TEST_DATA_DIR);
    FAIL() << "accepted a directory";
  } catch (const InputError& e) {
    EXPECT_EQ(e.problem(), "is a directory");
  }
}

TEST(CellsInputTest, ShippedExampleParses) {
  const CellsInput input = ReadCellsInput(std::string(CUV_EXAMPLES_DIR) + "/cells_default.json");
  EXPECT_GE(input.robots.size(), 8u);
  EXPECT_LE(input.robots.size(), 12u);
}

}  // namespace
}  // namespace cuvtrack::cli
