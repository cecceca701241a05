#include "core/phd/extraction.h"

#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace cuvtrack::phd {
namespace {

TEST(Extraction, FindsRoundedCountOfPeaks) {
  const ParticleGrid grid(GridParams{});
  std::vector<double> w(3600, 1e-5);  // 0.036 of diffuse mass
  // Target A: mass 0.9 split between two neighbouring cells; target B: 0.7 in one cell.
  w[static_cast<std::size_t>(grid.Id(10, 10))] = 0.6;
  w[static_cast<std::size_t>(grid.Id(11, 10))] = 0.3;
  w[static_cast<std::size_t>(grid.Id(40, 50))] = 0.7;
  const std::vector<TargetEstimate> peaks = ExtractTargets(grid, w);
  ASSERT_EQ(peaks.size(), 2u);  // round(1.636) = 2
  // B's particle (0.7) is the heaviest single particle, so B comes first.
  EXPECT_NEAR(peaks[0].position.x(), 40.5, 0.01);
  EXPECT_NEAR(peaks[0].position.y(), 50.5, 0.01);
  EXPECT_NEAR(peaks[1].position.x(), (0.6 * 10.5 + 0.3 * 11.5) / 0.9, 0.01);
  EXPECT_NEAR(peaks[1].position.y(), 10.5, 0.01);
  EXPECT_NEAR(peaks[1].mass, 0.9, 0.001);
  EXPECT_EQ(ExtractTargetPositions(grid, w).size(), 2u);
}

TEST(Extraction, NothingForLowMass) {
  const ParticleGrid grid(GridParams{});
  EXPECT_TRUE(ExtractTargets(grid, std::vector<double>(3600, 1e-4)).empty());  // round(0.36) = 0
  EXPECT_TRUE(ExtractTargets(grid, std::vector<double>(3600, 0.0)).empty());
}

TEST(Extraction, TiesBreakByLowestId) {
  const ParticleGrid grid(GridParams{});
  std::vector<double> w(3600, 0.0);
  w[100] = 0.5;
  w[900] = 0.5;
  const std::vector<TargetEstimate> peaks = ExtractTargets(grid, w);
  ASSERT_EQ(peaks.size(), 1u);
  EXPECT_EQ(peaks[0].position, grid.Position(100));
}

TEST(Extraction, RejectsBadInput) {
  const ParticleGrid grid(GridParams{});
  EXPECT_THROW((void)ExtractTargets(grid, std::vector<double>(3, 0.0)), std::invalid_argument);
  ExtractionParams p;
  p.suppression_radius = -1.0;
  EXPECT_THROW((void)ExtractTargets(grid, std::vector<double>(3600, 0.0), p), std::invalid_argument);
}

}  // namespace
}  // namespace cuvtrack::phd
