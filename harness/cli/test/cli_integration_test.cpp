// End-to-end tests of the `cuv` binary: exit codes, what goes to stdout and stderr, and the
// files it writes.

#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/geometry/diagram.h"
#include "core/metrics/ospa.h"
#include "harness/cli/cells_input.h"
#include "harness/cli/test/run_process.h"

namespace cuvtrack::cli::test {
namespace {

using nlohmann::json;

const std::string kCuv = CUV_BINARY;
const std::string kData = CUV_CLI_TEST_DATA_DIR;
const std::string kDefaultExample = std::string(CUV_EXAMPLES_DIR) + "/cells_default.json";

ProcessResult Cuv(const std::vector<std::string>& arguments, const std::string& stdin_path = "/dev/null") {
  return RunProcess(kCuv, arguments, stdin_path);
}

// Bad input: exit 2, nothing on stdout, exactly one line on stderr starting "error: ".
void ExpectBadInput(const ProcessResult& result) {
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_EQ(result.out, "");
  const std::vector<std::string> lines = Lines(result.err);
  ASSERT_EQ(lines.size(), 1u) << result.err;
  EXPECT_EQ(lines[0].rfind("error: ", 0), 0u) << lines[0];
  EXPECT_EQ(result.err.back(), '\n');
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A fresh directory for files the binary writes, removed afterwards.
class CuvCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("cuv_cli_test_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  [[nodiscard]] std::string Path(const std::string& name) const { return (dir_ / name).string(); }

 private:
  std::filesystem::path dir_;
};

TEST_F(CuvCliTest, VersionExitsZero) {
  const ProcessResult result = Cuv({"--version"});
  EXPECT_EQ(result.exit_code, 0);
  EXPECT_EQ(result.out.rfind("cuv ", 0), 0u) << result.out;
}

TEST_F(CuvCliTest, HelpExitsZero) {
  const ProcessResult top = Cuv({"--help"});
  EXPECT_EQ(top.exit_code, 0);
  EXPECT_NE(top.out.find("cells"), std::string::npos) << top.out;
  EXPECT_EQ(top.err, "");

  const ProcessResult cells = Cuv({"cells", "--help"});
  EXPECT_EQ(cells.exit_code, 0);
  for (const char* expected : {"FILE", "--svg", "environment", "covariance", "b_buffer", "ball_overlaps"}) {
    EXPECT_NE(cells.out.find(expected), std::string::npos) << expected << " missing from\n" << cells.out;
  }
  EXPECT_EQ(cells.err, "");
}

TEST_F(CuvCliTest, UsageErrorsExitTwoWithOneLine) {
  ExpectBadInput(Cuv({}));
  ExpectBadInput(Cuv({"--bogus"}));
  ExpectBadInput(Cuv({"nosuchcommand"}));
  ExpectBadInput(Cuv({"cells"}));
  ExpectBadInput(Cuv({"cells", "--bogus", kDefaultExample}));
  ExpectBadInput(Cuv({"cells", kDefaultExample, "extra.json"}));
  ExpectBadInput(Cuv({"cells", kDefaultExample, "--svg"}));
}

TEST_F(CuvCliTest, UnreadableFilesExitTwo) {
  const ProcessResult missing = Cuv({"cells", Path("missing.json")});
  ExpectBadInput(missing);
  EXPECT_EQ(missing.err, "error: " + Path("missing.json") + ": cannot be read: No such file or directory\n");
  ExpectBadInput(Cuv({"cells", kData}));
}

struct BadFile {
  const char* file;
  const char* message;  // The whole stderr line after "error: "; empty to check the prefix only.
};

TEST_F(CuvCliTest, EveryBadInputFileExitsTwoNamingTheField) {
  const std::vector<BadFile> cases = {
      {"bad_unknown_key.json", "robots[1].radius: unknown key (allowed: id, position, rho, covariance)"},
      {"bad_covariance_not_psd.json", "robots[1].covariance: not positive semi-definite"},
      {"bad_covariance_not_symmetric.json", "robots[1].covariance: not symmetric"},
      {"bad_duplicate_id.json", "robots[1].id: duplicate id 4 (also robots[0])"},
      {"bad_outside.json", "robots[1].position: outside the environment"},
      {"bad_nonconvex_environment.json", "environment: is not convex"},
      {"bad_rho_and_covariance.json", "robots[0]: give exactly one of rho or covariance, not both"},
      {"bad_negative_rho.json", "robots[0].rho: negative (must be >= 0)"},
      {"bad_coincident.json", "robots[1].position: coincides with robots[0]"},
      {"bad_c_not_positive.json", "c: must be > 0"},
      {"bad_id_not_integer.json", "robots[0].id: expected an integer, got 0.5"},
      {"bad_number_overflow.json", ""},
      {"bad_syntax.json", ""},
  };
  for (const BadFile& bad : cases) {
    SCOPED_TRACE(bad.file);
    const std::string path = kData + "/" + bad.file;
    const ProcessResult result = Cuv({"cells", path});
    ExpectBadInput(result);
    if (*bad.message != '\0') {
      EXPECT_EQ(result.err, "error: " + std::string(bad.message) + "\n");
    } else {
      // Whole-document problems are located by the file.
      EXPECT_EQ(result.err.rfind("error: " + path + ": invalid JSON: ", 0), 0u) << result.err;
    }
  }
}

TEST_F(CuvCliTest, IssueExampleGivesTheContractDocument) {
  const ProcessResult result = Cuv({"cells", kData + "/issue_example.json"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.err, "");
  const std::vector<std::string> lines = Lines(result.out);
  ASSERT_EQ(lines.size(), 4u) << "one line per robot between the brackets expected";
  const json document = json::parse(result.out);
  ASSERT_EQ(document.size(), 1u);
  const json& robots = document.at("robots");
  ASSERT_EQ(robots.size(), 2u);
  EXPECT_EQ(robots[0]["id"], 0);
  EXPECT_EQ(robots[1]["id"], 1);
  EXPECT_EQ(robots[0]["rho"].get<double>(), 0.3);
  for (const auto& robot : robots) {
    EXPECT_EQ(robot.size(), 8u);
    for (const char* key : {"id", "rho", "voronoi", "cuv", "car", "voronoi_neighbors", "cuv_neighbors",
                            "ball_overlaps"}) {
      EXPECT_TRUE(robot.contains(key)) << key;
    }
  }
}

// --certify: the same document plus a certificate per robot, one stderr line per robot, exit 0
// when every cell passes (every shipped example does).
TEST_F(CuvCliTest, CertifyAddsACertificatePerRobot) {
  const ProcessResult plain = Cuv({"cells", kDefaultExample});
  const ProcessResult result = Cuv({"cells", "--certify", kDefaultExample});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const json document = json::parse(result.out);
  const json& robots = document.at("robots");
  json stripped = document;
  for (auto& robot : stripped["robots"]) {
    ASSERT_TRUE(robot.contains("certificate"));
    const json& c = robot["certificate"];
    EXPECT_TRUE(c["certified"].get<bool>()) << c.dump();
    EXPECT_TRUE(c["contains"].get<bool>());
    EXPECT_LE(c["gap"].get<double>(), c["gap_bound"].get<double>());
    EXPECT_GT(c["gap_bound"].get<double>(), 0.0);
    EXPECT_TRUE(c["missing"].empty());
    robot.erase("certificate");
  }
  EXPECT_EQ(stripped, json::parse(plain.out)) << "--certify must not change the cells";
  const std::vector<std::string> lines = Lines(result.err);
  ASSERT_EQ(lines.size(), robots.size()) << result.err;
  EXPECT_EQ(lines[0].rfind("certify: robot 0: yes, gap ", 0), 0u) << lines[0];
}

TEST_F(CuvCliTest, ReadsStandardInput) {
  const ProcessResult from_file = Cuv({"cells", kDefaultExample});
  const ProcessResult from_stdin = Cuv({"cells", "-"}, kDefaultExample);
  ASSERT_EQ(from_stdin.exit_code, 0) << from_stdin.err;
  EXPECT_EQ(from_stdin.out, from_file.out);
}

TEST_F(CuvCliTest, OutputMatchesTheGeometryBitForBit) {
  const ProcessResult result = Cuv({"cells", kDefaultExample});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const json document = json::parse(result.out);

  const CellsInput input = ReadCellsInput(kDefaultExample);
  const std::vector<geometry::RobotCells> cells =
      geometry::ComputeDiagram(input.environment, input.robots, input.b_buffer);
  const json& robots = document.at("robots");
  ASSERT_EQ(robots.size(), cells.size());
  const auto bits = [](double x) { return std::bit_cast<std::uint64_t>(x); };
  const auto same_polygon = [&](const json& printed, const geometry::Polygon& polygon) {
    if (printed.size() != polygon.size()) return false;
    for (std::size_t k = 0; k < polygon.size(); ++k) {
      if (bits(printed[k][0].get<double>()) != bits(polygon[k].x())) return false;
      if (bits(printed[k][1].get<double>()) != bits(polygon[k].y())) return false;
    }
    return true;
  };
  for (std::size_t k = 0; k < cells.size(); ++k) {
    SCOPED_TRACE("robot " + std::to_string(cells[k].id));
    EXPECT_EQ(robots[k]["id"].get<int>(), cells[k].id);
    EXPECT_EQ(bits(robots[k]["rho"].get<double>()), bits(cells[k].rho));
    EXPECT_TRUE(same_polygon(robots[k]["voronoi"], cells[k].voronoi));
    EXPECT_TRUE(same_polygon(robots[k]["cuv"], cells[k].cuv));
    EXPECT_EQ(robots[k]["car"].is_null(), !cells[k].car.has_value());
    if (cells[k].car) {
      EXPECT_TRUE(same_polygon(robots[k]["car"], *cells[k].car));
    }
  }
}

TEST_F(CuvCliTest, SvgIsWrittenAndByteIdenticalAcrossRuns) {
  const ProcessResult first = Cuv({"cells", "--svg", Path("a.svg"), kDefaultExample});
  const ProcessResult second = Cuv({"cells", kDefaultExample, "--svg", Path("b.svg")});
  ASSERT_EQ(first.exit_code, 0) << first.err;
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_EQ(first.err, "");
  // The JSON still goes to stdout, unchanged by --svg.
  EXPECT_EQ(first.out, Cuv({"cells", kDefaultExample}).out);
  EXPECT_TRUE(json::accept(first.out));
  const std::string a = ReadFile(Path("a.svg"));
  const std::string b = ReadFile(Path("b.svg"));
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a.rfind("<?xml", 0), 0u);
  EXPECT_EQ(a, b);
}

TEST_F(CuvCliTest, SvgWriteFailureExitsOneWithNothingOnStdout) {
  const std::string target = Path("no-such-dir") + "/out.svg";
  const ProcessResult result = Cuv({"cells", "--svg", target, kDefaultExample});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(result.out, "");
  EXPECT_EQ(result.err, "error: cannot write " + target + ": No such file or directory\n");
}

// ---- cuv ospa ------------------------------------------------------------------------------

class CuvOspaTest : public CuvCliTest {
 protected:
  // Writes `text` to a file in the test directory and returns its path.
  [[nodiscard]] std::string WriteInput(const std::string& name, const std::string& text) const {
    const std::string path = Path(name);
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
};

TEST_F(CuvOspaTest, PrintsTheDistanceOfTheDocumentedExample) {
  // c = 10, p = 1: (min(10, 5) + 10 · (2 − 1)) / 2 = 7.5.
  const std::string input = WriteInput("in.json", R"({"X": [[0,0]], "Y": [[3,4],[100,100]]})");
  const ProcessResult result = Cuv({"ospa", input});
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.out, "{\"ospa\": 7.5}\n");
  EXPECT_EQ(result.err, "");
  // Options before or after the file, and standard input.
  EXPECT_EQ(Cuv({"ospa", "--c", "4", input}).out, "{\"ospa\": 4.0}\n");
  EXPECT_EQ(Cuv({"ospa", "-", "--p", "1"}, input).out, result.out);
}

TEST_F(CuvOspaTest, MatchesTheMetricBitForBit) {
  const std::vector<geometry::Vec2> x = {{0.1, 0.2}, {5.5, -3.25}, {40, 40}};
  const std::vector<geometry::Vec2> y = {{0.3, 0.1}, {6.0, -3.0}, {1e-3, 7}, {-2, -2}, {13, 17}};
  json document = {{"X", json::array()}, {"Y", json::array()}};
  for (const geometry::Vec2& p : x) document["X"].push_back({p.x(), p.y()});
  for (const geometry::Vec2& p : y) document["Y"].push_back({p.x(), p.y()});
  const std::string input = WriteInput("in.json", document.dump());
  const ProcessResult result = Cuv({"ospa", "--c", "3.5", "--p", "2", input});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const json printed = json::parse(result.out);
  ASSERT_EQ(printed.size(), 1u);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(printed.at("ospa").get<double>()),
            std::bit_cast<std::uint64_t>(metrics::Ospa(x, y, 3.5, 2.0)));
  EXPECT_EQ(json::parse(Cuv({"ospa", WriteInput("e.json", R"({"X": [], "Y": []})")}).out).at("ospa"), 0.0);
}

TEST_F(CuvOspaTest, BadInputExitsTwoNamingTheProblem) {
  const std::string good = WriteInput("good.json", R"({"X": [[0,0]], "Y": [[1,1]]})");
  const auto expect_error = [](const ProcessResult& result, const std::string& message) {
    ExpectBadInput(result);
    EXPECT_EQ(result.err, "error: " + message + "\n");
  };
  expect_error(Cuv({"ospa", Path("missing.json")}), Path("missing.json") + ": cannot be read: No such file or directory");
  expect_error(Cuv({"ospa", WriteInput("a.json", R"({"X": [], "Y": [[0,0],[1,1],[2,2],[3]]})")}),
               "Y[3]: expected a point [x, y], got an array of 1");
  expect_error(Cuv({"ospa", WriteInput("b.json", R"({"X": [], "Y": [], "c": 10})")}),
               "c: unknown key (allowed: X, Y)");
  expect_error(Cuv({"ospa", WriteInput("c.json", R"({"X": []})")}), "Y: missing");
  expect_error(Cuv({"ospa", WriteInput("d.json", R"({"X": [], "Y": [], "X": []})")}), "X: duplicate key");
  expect_error(Cuv({"ospa", WriteInput("e.json", R"({"X": 3, "Y": []})")}), "X: expected an array, got a number");
  expect_error(Cuv({"ospa", WriteInput("f.json", R"({"X": [[0, true]], "Y": []})")}),
               "X[0][1]: expected a number, got a boolean");
  expect_error(Cuv({"ospa", "--c", "0", good}), "--c: must be finite and > 0");
  expect_error(Cuv({"ospa", "--c", "inf", good}), "--c: must be finite and > 0");
  expect_error(Cuv({"ospa", "--c", "nan", good}), "--c: must be finite and > 0");
  expect_error(Cuv({"ospa", "--p", "0.5", good}), "--p: must be finite and >= 1");
  const ProcessResult not_json = Cuv({"ospa", WriteInput("g.json", "X = [0, 0]")});
  ExpectBadInput(not_json);
  EXPECT_EQ(not_json.err.rfind("error: " + Path("g.json") + ": invalid JSON: ", 0), 0u) << not_json.err;
  ExpectBadInput(Cuv({"ospa", "-"}));  // Empty standard input.
  ExpectBadInput(Cuv({"ospa", kData}));  // A directory.
  // Usage errors.
  ExpectBadInput(Cuv({"ospa"}));
  ExpectBadInput(Cuv({"ospa", "--c", "ten", good}));
  ExpectBadInput(Cuv({"ospa", good, "extra.json"}));
}

TEST_F(CuvOspaTest, HelpDescribesTheInput) {
  EXPECT_NE(Cuv({"--help"}).out.find("ospa"), std::string::npos);
  const ProcessResult help = Cuv({"ospa", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  for (const char* expected : {"FILE", "--c", "--p", "\"X\"", "\"Y\"", "7.5"}) {
    EXPECT_NE(help.out.find(expected), std::string::npos) << expected << " missing from\n" << help.out;
  }
}

}  // namespace
}  // namespace cuvtrack::cli::test
