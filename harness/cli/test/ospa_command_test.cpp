#include "harness/cli/ospa_command.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "harness/cli/test/input_error_test_util.h"

namespace cuvtrack::cli {
namespace {

// The message of the InputError that parsing `text` throws (see InputErrorOf).
std::string ErrorOf(const std::string& text) { return test::InputErrorOf(ParseOspaInput, text); }

using ErrorCase = test::InputErrorCase;

class OspaInputErrorTest : public ::testing::TestWithParam<ErrorCase> {};

TEST_P(OspaInputErrorTest, NamesTheFieldAndTheProblem) { EXPECT_EQ(ErrorOf(GetParam().text), GetParam().message); }

INSTANTIATE_TEST_SUITE_P(
    AllErrors, OspaInputErrorTest,
    ::testing::Values(
        ErrorCase{"NotAnObject", "[[0, 0]]", "expected an object, got an array"},
        ErrorCase{"MissingX", R"({"Y": []})", "X: missing"},
        ErrorCase{"MissingY", R"({"X": []})", "Y: missing"},
        ErrorCase{"UnknownKey", R"({"X": [], "Y": [], "c": 10})", "c: unknown key (allowed: X, Y)"},
        ErrorCase{"LowerCaseKey", R"({"x": [], "Y": []})", "x: unknown key (allowed: X, Y)"},
        ErrorCase{"DuplicateKey", R"({"X": [], "Y": [], "X": [[1, 1]]})", "X: duplicate key"},
        ErrorCase{"XNotAnArray", R"({"X": {"0": [1, 2]}, "Y": []})", "X: expected an array, got an object"},
        ErrorCase{"YNull", R"({"X": [], "Y": null})", "Y: expected an array, got null"},
        ErrorCase{"PointTooShort", R"({"X": [], "Y": [[0, 0], [1, 1], [2, 2], [3]]})",
                  "Y[3]: expected a point [x, y], got an array of 1"},
        ErrorCase{"PointTooLong", R"({"X": [[0, 0, 0]], "Y": []})", "X[0]: expected a point [x, y], got an array of 3"},
        ErrorCase{"PointNotAnArray", R"({"X": [], "Y": [5]})", "Y[0]: expected a point [x, y], got a number"},
        ErrorCase{"CoordinateString", R"({"X": [[0, "1"]], "Y": []})", "X[0][1]: expected a number, got a string"},
        ErrorCase{"CoordinateNull", R"({"X": [], "Y": [[0, 0], [null, 1]]})", "Y[1][0]: expected a number, got null"}),
    test::InputErrorCaseName);

TEST(OspaInput, NumbersBeyondDoubleRangeAreInvalidJson) {
  EXPECT_EQ(ErrorOf(R"({"X": [[1e999, 0]], "Y": []})").rfind("invalid JSON: ", 0), 0u);
}

TEST(OspaInput, ParsesBothSetsInOrder) {
  const OspaInput input = ParseOspaInput(R"({"Y": [[3, 4], [100, 100.5]], "X": [[0, -0.25]]})");
  ASSERT_EQ(input.x.size(), 1u);
  ASSERT_EQ(input.y.size(), 2u);
  EXPECT_EQ(input.x[0], geometry::Vec2(0, -0.25));
  EXPECT_EQ(input.y[0], geometry::Vec2(3, 4));
  EXPECT_EQ(input.y[1], geometry::Vec2(100, 100.5));
  const OspaInput empty = ParseOspaInput(R"({"X": [], "Y": []})");
  EXPECT_TRUE(empty.x.empty());
  EXPECT_TRUE(empty.y.empty());
}

TEST(OspaInput, ReadLocatesDocumentErrorsByPath) {
  EXPECT_EQ(test::InputErrorOf(ReadOspaInput, "/nonexistent/ospa.json"),
            "/nonexistent/ospa.json: cannot be read: No such file or directory");
  const std::string syntax = std::string(CUV_CLI_TEST_DATA_DIR) + "/bad_syntax.json";
  const std::string message = test::InputErrorOf(ReadOspaInput, syntax);
  EXPECT_EQ(message.rfind(syntax + ": invalid JSON: ", 0), 0u) << message;
}

TEST(OspaOptions, ValidatesCutoffAndOrder) {
  const double inf = std::numeric_limits<double>::infinity();
  const auto error_of = [](double c, double p) -> std::string {
    try {
      ValidateOspaOptions(OspaOptions{.input_path = "-", .cutoff = c, .order = p});
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error_of(10.0, 1.0), "");
  EXPECT_EQ(error_of(1e-300, 1e6), "");
  EXPECT_EQ(error_of(0.0, 1.0), "--c: must be finite and > 0");
  EXPECT_EQ(error_of(-1.0, 1.0), "--c: must be finite and > 0");
  EXPECT_EQ(error_of(inf, 1.0), "--c: must be finite and > 0");
  EXPECT_EQ(error_of(std::nan(""), 1.0), "--c: must be finite and > 0");
  EXPECT_EQ(error_of(10.0, 0.999), "--p: must be finite and >= 1");
  EXPECT_EQ(error_of(10.0, inf), "--p: must be finite and >= 1");
  EXPECT_EQ(error_of(10.0, std::nan("")), "--p: must be finite and >= 1");
}

TEST(OspaOutput, PrintsTheShortestRoundTripForm) {
  EXPECT_EQ(OspaToJson(7.5), R"({"ospa": 7.5})");
  const double third = 10.0 / 3.0;
  const nlohmann::json parsed = nlohmann::json::parse(OspaToJson(third));
  EXPECT_EQ(parsed.at("ospa").get<double>(), third);
  EXPECT_EQ(nlohmann::json::parse(OspaToJson(0.0)).at("ospa").get<double>(), 0.0);
  EXPECT_THROW((void)OspaToJson(std::nan("")), std::logic_error);
}

TEST(RunOspa, BadOptionsGiveOneLineAndNothingOnStdout) {
  std::ostringstream out;
  std::ostringstream err;
  EXPECT_EQ(RunOspa(OspaOptions{.input_path = "/nonexistent/ospa.json", .cutoff = 0.0, .order = 1.0}, out, err),
            kExitBadInput);
  EXPECT_EQ(out.str(), "");
  EXPECT_EQ(err.str(), "error: --c: must be finite and > 0\n");
}

}  // namespace
}  // namespace cuvtrack::cli
