#include "harness/cli/svg_diagram.h"

#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/geometry/diagram.h"
#include "harness/cli/cells_input.h"

namespace cuvtrack::cli {
namespace {

std::string Render(const std::string& path, const SvgStyle& style = {}) {
  const CellsInput input = ReadCellsInput(path);
  const std::vector<geometry::RobotCells> cells =
      geometry::ComputeDiagram(input.environment, input.robots, input.b_buffer);
  return RenderSvgDiagram(input.environment, input.robots, cells, style);
}

const std::string kDefaultExample = std::string(CUV_EXAMPLES_DIR) + "/cells_default.json";

TEST(SvgDiagramTest, IsDeterministic) {
  const std::string first = Render(kDefaultExample);
  const std::string second = Render(kDefaultExample);
  EXPECT_EQ(first, second);
}

TEST(SvgDiagramTest, IsAnSvgDocumentOnTheRequestedCanvas) {
  const std::string svg = Render(kDefaultExample);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("width=\"800px\""), std::string::npos) << svg.substr(0, 400);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  // Dashed CARs are drawn.
  EXPECT_NE(svg.find("stroke-dasharray"), std::string::npos);
}

TEST(SvgDiagramTest, CanvasFollowsTheAspectRatio) {
  const std::string svg = Render(std::string(CUV_CLI_TEST_DATA_DIR) + "/issue_example.json", SvgStyle{400.0, 20.0});
  EXPECT_NE(svg.find("width=\"400px\""), std::string::npos) << svg.substr(0, 400);
  EXPECT_NE(svg.find("height=\"400px\""), std::string::npos) << svg.substr(0, 400);
}

TEST(SvgDiagramTest, RejectsMismatchedInputs) {
  const CellsInput input = ReadCellsInput(kDefaultExample);
  const std::vector<geometry::RobotCells> none;
  EXPECT_THROW((void)RenderSvgDiagram(input.environment, input.robots, none), std::invalid_argument);
}

TEST(SvgDiagramTest, WriteFailureNamesThePath) {
  try {
    WriteTextFile("/nonexistent-dir/out.svg", "<svg/>");
    FAIL() << "wrote into a missing directory";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write /nonexistent-dir/out.svg: No such file or directory");
  }
}

}  // namespace
}  // namespace cuvtrack::cli
