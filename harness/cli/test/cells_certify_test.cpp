#include "harness/cli/cells_certify.h"

#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "harness/cli/cells_input.h"

namespace cuvtrack::cli {
namespace {

CellsInput Example() { return ReadCellsInput(CUV_EXAMPLES_DIR "/cells_default.json"); }

TEST(CellsCertify, ShippedDiagramIsCertified) {
  const CellsInput input = Example();
  const std::vector<geometry::RobotCells> cells = geometry::ComputeDiagram(input.environment, input.robots, 0.0);
  const std::vector<oracle::CellCertificate> certificates = CertifyCells(input.environment, input.robots, cells);
  ASSERT_EQ(certificates.size(), cells.size());
  for (const oracle::CellCertificate& c : certificates) {
    EXPECT_TRUE(c.certified());
    const nlohmann::ordered_json j = CertificateToJson(c);
    EXPECT_EQ(j["certified"], true);
    EXPECT_EQ(j["gap"].get<double>(), c.hausdorff);
  }
}

// A cell pulled in by 1e-5 m at one vertex misses an exact corner; a cell that forgets a
// neighbour lists it as missing. Both fail.
TEST(CellsCertify, DamagedCellsFail) {
  const CellsInput input = Example();
  std::vector<geometry::RobotCells> cells = geometry::ComputeDiagram(input.environment, input.robots, 0.0);
  geometry::Vec2 centre = geometry::Vec2::Zero();
  for (const geometry::Vec2& v : cells[4].cuv) centre += v;
  centre /= static_cast<double>(cells[4].cuv.size());
  cells[4].cuv[0] += 1e-5 * (centre - cells[4].cuv[0]).normalized();
  const std::vector<int> forgotten = cells[7].cuv_neighbors;
  ASSERT_FALSE(forgotten.empty());
  cells[7].cuv_neighbors.clear();
  const std::vector<oracle::CellCertificate> certificates = CertifyCells(input.environment, input.robots, cells);
  EXPECT_FALSE(certificates[4].certified());
  EXPECT_FALSE(certificates[4].contains);
  EXPECT_GT(certificates[4].outside, 0.0);
  EXPECT_FALSE(certificates[7].certified());
  EXPECT_EQ(certificates[7].missing, forgotten);
  EXPECT_TRUE(certificates[0].certified());
  EXPECT_EQ(CertificateToJson(certificates[7])["missing"], forgotten);
}

TEST(CellsCertify, MismatchedSpansThrow) {
  const CellsInput input = Example();
  EXPECT_THROW((void)CertifyCells(input.environment, input.robots, {}), std::invalid_argument);
}

}  // namespace
}  // namespace cuvtrack::cli
