#include "core/phd/extraction.h"

#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace cuvtrack::phd {
namespace {

ExtractionParams RoundedMassParams() {
  ExtractionParams p;
  p.method = ExtractionMethod::kRoundedMass;
  return p;
}

void Put(std::vector<double>& w, const ParticleGrid& grid, int column, int row, double value) {
  w[static_cast<std::size_t>(grid.Id(column, row))] = value;
}

// --- kLocalMaxima (the default) ---

TEST(LocalMaximaExtraction, FindsAnIsolatedPeakAtItsWindowMean) {
  const ParticleGrid grid(GridParams{});
  std::vector<double> w(3600, 1e-5);
  Put(w, grid, 30, 20, 0.5);
  Put(w, grid, 31, 20, 0.2);
  Put(w, grid, 30, 21, 0.1);
  const std::vector<TargetEstimate> peaks = ExtractTargets(grid, w);
  ASSERT_EQ(peaks.size(), 1u);
  const double mass = 0.8 + 22 * 1e-5;  // the three cells and the other 22 of the 5 x 5 window
  EXPECT_NEAR(peaks[0].mass, mass, 1e-12);
  // Window columns 28..32, rows 18..22: Σ x over its 25 centres is 762.5, Σ y 512.5; the three
  // heavy cells take (30.5 + 31.5 + 30.5) and (20.5 + 20.5 + 21.5) of that from the background.
  EXPECT_NEAR(peaks[0].position.x(), (0.5 * 30.5 + 0.2 * 31.5 + 0.1 * 30.5 + 1e-5 * (762.5 - 92.5)) / mass, 1e-9);
  EXPECT_NEAR(peaks[0].position.y(), (0.5 * 20.5 + 0.2 * 20.5 + 0.1 * 21.5 + 1e-5 * (512.5 - 62.5)) / mass, 1e-9);
}

TEST(LocalMaximaExtraction, DiffuseMassIsNoTargetHoweverLargeItsTotal) {
  const ParticleGrid grid(GridParams{});
  // 3600 · 0.0015 = 5.4 expected targets in all, but 0.0375 in any window: no peak. The mass
  // rounding rule turns the same field into 5 targets.
  std::vector<double> w(3600, 0.0015);
  Put(w, grid, 12, 40, 0.019);  // a bump that is a strict maximum, window mass 0.0550
  EXPECT_TRUE(ExtractTargets(grid, w).empty());
  EXPECT_EQ(ExtractTargets(grid, w, RoundedMassParams()).size(), 5u);
}

TEST(LocalMaximaExtraction, ThresholdIsInclusiveAndConfigurable) {
  const ParticleGrid grid(GridParams{});
  std::vector<double> w(3600, 0.0);
  Put(w, grid, 10, 10, 0.25);
  Put(w, grid, 11, 11, 0.25);  // a diagonal neighbour of the same weight: id 671 > 610
  const std::vector<TargetEstimate> peaks = ExtractTargets(grid, w);
  ASSERT_EQ(peaks.size(), 1u);  // window mass exactly 0.5
  EXPECT_NEAR((peaks[0].position - Vec2(11.0, 11.0)).norm(), 0.0, 1e-12);
  ExtractionParams strict;
  strict.window_mass_threshold = 0.6;
  EXPECT_TRUE(ExtractTargets(grid, w, strict).empty());
}

TEST(LocalMaximaExtraction, PlateauTiesGoToTheLowestId) {
  const ParticleGrid grid(GridParams{});
  std::vector<double> w(3600, 0.0);
  for (int c = 20; c <= 22; ++c) {
    for (int r = 30; r <= 31; ++r) Put(w, grid, c, r, 0.2);  // a 3 x 2 plateau of 1.2
  }
  const std::vector<TargetEstimate> peaks = ExtractTargets(grid, w);
  ASSERT_EQ(peaks.size(), 1u);
  EXPECT_NEAR(peaks[0].mass, 1.2, 1e-12);
  EXPECT_NEAR(peaks[0].position.x(), 21.5, 1e-12);  // the whole plateau lies in the window of (20, 30)
  EXPECT_NEAR(peaks[0].position.y(), 31.0, 1e-12);
  // The same plateau one column to the right: the peak follows its lowest id.
  std::vector<double> shifted(3600, 0.0);
  for (int c = 21; c <= 23; ++c) {
    for (int r = 30; r <= 31; ++r) Put(shifted, grid, c, r, 0.2);
  }
  ASSERT_EQ(ExtractTargets(grid, shifted).size(), 1u);
  EXPECT_NEAR(ExtractTargets(grid, shifted)[0].position.x(), 22.5, 1e-12);
}

TEST(LocalMaximaExtraction, TwoTargetsFartherThanTheWindowAreBothFound) {
  const ParticleGrid grid(GridParams{});
  std::vector<double> w(3600, 0.0);
  Put(w, grid, 10, 10, 0.9);
  Put(w, grid, 13, 10, 0.8);  // 3 cells apart: outside each other's 5 x 5 window
  Put(w, grid, 40, 40, 0.9);
  Put(w, grid, 41, 40, 0.8);  // adjacent: one peak absorbs both
  const std::vector<TargetEstimate> peaks = ExtractTargets(grid, w);
  ASSERT_EQ(peaks.size(), 3u);
  EXPECT_NEAR((peaks[0].position - grid.Position(grid.Id(10, 10))).norm(), 0.0, 1e-12);
  EXPECT_NEAR((peaks[1].position - grid.Position(grid.Id(13, 10))).norm(), 0.0, 1e-12);
  EXPECT_NEAR(peaks[2].mass, 1.7, 1e-12);
}

TEST(LocalMaximaExtraction, WindowIsClippedAtTheGridEdge) {
  const ParticleGrid grid(GridParams{});
  std::vector<double> w(3600, 0.0);
  Put(w, grid, 0, 0, 0.3);    // corner: a 3 x 3 window
  Put(w, grid, 1, 1, 0.25);
  Put(w, grid, 59, 30, 0.6);  // right edge: a 3 x 5 window
  Put(w, grid, 57, 30, 0.1);
  const std::vector<TargetEstimate> peaks = ExtractTargets(grid, w);
  ASSERT_EQ(peaks.size(), 2u);
  EXPECT_NEAR(peaks[0].mass, 0.55, 1e-12);
  EXPECT_NEAR(peaks[0].position.x(), (0.3 * 0.5 + 0.25 * 1.5) / 0.55, 1e-12);
  EXPECT_NEAR(peaks[1].mass, 0.7, 1e-12);
  EXPECT_NEAR(peaks[1].position.x(), (0.6 * 59.5 + 0.1 * 57.5) / 0.7, 1e-12);
  EXPECT_NEAR(peaks[1].position.y(), 30.5, 1e-12);
}

TEST(LocalMaximaExtraction, RejectsBadParameters) {
  const ParticleGrid grid(GridParams{});
  const std::vector<double> w(3600, 0.0);
  ExtractionParams p;
  p.window_half_width = -1;
  EXPECT_THROW((void)ExtractTargets(grid, w, p), std::invalid_argument);
  p = ExtractionParams{};
  p.window_mass_threshold = 0.0;
  EXPECT_THROW((void)ExtractTargets(grid, w, p), std::invalid_argument);
  EXPECT_EQ(ExtractionMethodName(ExtractionMethod::kLocalMaxima), "local_maxima");
  EXPECT_EQ(ExtractionMethodName(ExtractionMethod::kRoundedMass), "rounded_mass");
}

// --- kRoundedMass ---

TEST(RoundedMassExtraction, FindsRoundedCountOfPeaks) {
  const ParticleGrid grid(GridParams{});
  std::vector<double> w(3600, 1e-5);  // 0.036 of diffuse mass
  // Target A: mass 0.9 split between two neighbouring cells; target B: 0.7 in one cell.
  w[static_cast<std::size_t>(grid.Id(10, 10))] = 0.6;
  w[static_cast<std::size_t>(grid.Id(11, 10))] = 0.3;
  w[static_cast<std::size_t>(grid.Id(40, 50))] = 0.7;
  const std::vector<TargetEstimate> peaks = ExtractTargets(grid, w, RoundedMassParams());
  ASSERT_EQ(peaks.size(), 2u);  // round(1.636) = 2
  // B's particle (0.7) is the heaviest single particle, so B comes first.
  EXPECT_NEAR(peaks[0].position.x(), 40.5, 0.01);
  EXPECT_NEAR(peaks[0].position.y(), 50.5, 0.01);
  EXPECT_NEAR(peaks[1].position.x(), (0.6 * 10.5 + 0.3 * 11.5) / 0.9, 0.01);
  EXPECT_NEAR(peaks[1].position.y(), 10.5, 0.01);
  EXPECT_NEAR(peaks[1].mass, 0.9, 0.001);
  EXPECT_EQ(ExtractTargetPositions(grid, w, RoundedMassParams()).size(), 2u);
}

TEST(RoundedMassExtraction, NothingForLowMass) {
  const ParticleGrid grid(GridParams{});
  EXPECT_TRUE(ExtractTargets(grid, std::vector<double>(3600, 1e-4), RoundedMassParams()).empty());  // round(0.36) = 0
  EXPECT_TRUE(ExtractTargets(grid, std::vector<double>(3600, 0.0), RoundedMassParams()).empty());
}

TEST(RoundedMassExtraction, TiesBreakByLowestId) {
  const ParticleGrid grid(GridParams{});
  std::vector<double> w(3600, 0.0);
  w[100] = 0.5;
  w[900] = 0.5;
  const std::vector<TargetEstimate> peaks = ExtractTargets(grid, w, RoundedMassParams());
  ASSERT_EQ(peaks.size(), 1u);
  EXPECT_EQ(peaks[0].position, grid.Position(100));
}

TEST(RoundedMassExtraction, RejectsBadInput) {
  const ParticleGrid grid(GridParams{});
  EXPECT_THROW((void)ExtractTargets(grid, std::vector<double>(3, 0.0)), std::invalid_argument);
  ExtractionParams p = RoundedMassParams();
  p.suppression_radius = -1.0;
  EXPECT_THROW((void)ExtractTargets(grid, std::vector<double>(3600, 0.0), p), std::invalid_argument);
}

}  // namespace
}  // namespace cuvtrack::phd
