/// @file
/// ci/doc-figures, the check that every documented figure from a cheap run is what the run
/// gives now: it fires on a wrong figure, refuses malformed markers and unknown sources, and
/// --write puts the run's number in the page.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "harness/cli/test/run_process.h"

namespace cuvtrack::cli::test {
namespace {

namespace fs = std::filesystem;

const std::string kScript = std::string(CUV_SCENARIOS_DIR) + "/../ci/doc-figures";
const std::string kCuv = CUV_BINARY;

fs::path WritePage(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / ("doc_figures_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  fs::create_directories(dir);
  const fs::path page = dir / name;
  std::ofstream(page) << text;
  return page;
}

std::string Read(const fs::path& path) {
  std::ostringstream s;
  s << std::ifstream(path).rdbuf();
  return s.str();
}

ProcessResult Figures(const std::string& mode, const fs::path& page) {
  return RunProcess(kScript, {mode, "--cuv", kCuv, page.string()});
}

TEST(DocFigures, AWrongFigureIsNamedAndWriteFixesIt) {
  const fs::path page = WritePage("wrong.md", "gap <!-- fig run:hardware_4x4 min_ball_gap -->9.999<!-- /fig --> m\n");
  const ProcessResult check = Figures("--check", page);
  EXPECT_EQ(check.exit_code, 1) << check.err;
  EXPECT_NE(check.err.find("wrong.md:1: run:hardware_4x4 min_ball_gap gives "), std::string::npos) << check.err;
  EXPECT_NE(check.err.find("the page says 9.999"), std::string::npos) << check.err;
  ASSERT_EQ(Figures("--write", page).exit_code, 0);
  EXPECT_EQ(Read(page).find("9.999"), std::string::npos) << Read(page);
  const ProcessResult again = Figures("--check", page);
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("1 figures marked, 1 rerun and compared, 0 differ"), std::string::npos) << again.out;
}

TEST(DocFigures, BadMarkersAreRefusedWithTheirLine) {
  const struct {
    const char* text;
    const char* message;
  } cases[] = {
      {"x\n<!-- fig run:hardware_4x4 ospa_mean -->0.9\n", "bad.md:2: a fig marker without its pair"},
      {"<!-- fig run:hardware_4x4 ospa_mean -->about 1<!-- /fig -->\n", "bad.md:1: 'about 1' is not a number"},
      {"<!-- fig guess ospa_mean -->1<!-- /fig -->\n", "bad.md:1: unknown source 'guess'"},
      {"<!-- fig run:hardware_4x4 no_such_key -->1<!-- /fig -->\n", "the source has no 'no_such_key'"},
      {"<!-- fig run:nonexistent_scenario ospa_mean -->1<!-- /fig -->\n", "no scenario scenarios/nonexistent_scenario.json"},
  };
  for (const auto& c : cases) {
    const ProcessResult r = Figures("--check", WritePage("bad.md", c.text));
    EXPECT_EQ(r.exit_code, 2) << c.text << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.text << r.err;
  }
}

// A page whose figures are all only named (not rerun) compares nothing: that is a failure, not
// a pass.
TEST(DocFigures, ComparingNothingFails) {
  const ProcessResult r = Figures("--check", WritePage("named.md", "<!-- fig ros ospa -->0.98<!-- /fig -->\n"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("nothing was compared"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace cuvtrack::cli::test
