#include "core/phd/extraction.h"

#include <cmath>
#include <limits>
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

// --- kLocalMaxima options: the cell-weight test and the hold threshold ---

TEST(LocalMaximaExtraction, CellWeightTestReadsThePeakCellNotItsWindow) {
  const ParticleGrid grid(GridParams{});
  std::vector<double> w(3600, 0.0);
  Put(w, grid, 10, 10, 0.3);  // a sharp peak: window mass 0.35, under the window rule's 0.5
  Put(w, grid, 11, 10, 0.05);
  for (int c = 39; c <= 41; ++c) {
    for (int r = 39; r <= 41; ++r) Put(w, grid, c, r, c == 40 && r == 40 ? 0.12 : 0.1);  // a flat one: 0.92
  }
  const std::vector<TargetEstimate> by_window = ExtractTargets(grid, w);
  ASSERT_EQ(by_window.size(), 1u);
  EXPECT_NEAR((by_window[0].position - Vec2(40.5, 40.5)).norm(), 0.0, 1e-12);
  ExtractionParams on_cell;
  on_cell.cell_weight_threshold = 0.25;
  const std::vector<TargetEstimate> by_cell = ExtractTargets(grid, w, on_cell);
  ASSERT_EQ(by_cell.size(), 1u);
  EXPECT_NEAR(by_cell[0].mass, 0.35, 1e-12);  // still the window's mass and weighted mean
  EXPECT_NEAR(by_cell[0].position.x(), (0.3 * 10.5 + 0.05 * 11.5) / 0.35, 1e-12);
  on_cell.cell_weight_threshold = 0.3;  // inclusive
  EXPECT_EQ(ExtractTargets(grid, w, on_cell).size(), 1u);
  on_cell.cell_weight_threshold = 0.31;
  EXPECT_TRUE(ExtractTargets(grid, w, on_cell).empty());
}

// A found target's mass after one missed detection at p_d = 0.99 (the mass times 1 − p_d):
// the window rule drops it; the hold threshold keeps it where the last step had an estimate,
// and only there.
TEST(LocalMaximaExtraction, HoldThresholdKeepsAFoundTargetThroughOneMissedDetection) {
  const ParticleGrid grid(GridParams{});
  std::vector<double> w(3600, 1e-6);
  Put(w, grid, 30, 30, 0.6);
  Put(w, grid, 31, 30, 0.3);
  Put(w, grid, 12, 45, 0.9);  // an unconfirmed bump of the same shape, nowhere near an estimate
  Put(w, grid, 13, 45, 0.0);
  const std::vector<Vec2> before = ExtractTargetPositions(grid, w);
  ASSERT_EQ(before.size(), 2u);
  const std::vector<Vec2> previous = {before[0]};  // the one at (30, 30) (ids ascend)
  ASSERT_NEAR(previous[0].x(), 30.83, 0.01);
  for (double& v : w) v *= 1.0 - 0.99;
  EXPECT_TRUE(ExtractTargets(grid, w).empty());  // the paper lineage: both gone
  ExtractionParams hold;
  hold.hold_threshold = 0.005;
  EXPECT_TRUE(ExtractTargets(grid, w, hold).empty());  // without a previous estimate: no memory
  const std::vector<TargetEstimate> held = ExtractTargets(grid, w, hold, previous);
  ASSERT_EQ(held.size(), 1u);  // the bump at (12, 45) has no estimate to hold it
  EXPECT_NEAR((held[0].position - previous[0]).norm(), 0.0, 1e-4);
  // A second miss takes the mass under the hold threshold as well.
  for (double& v : w) v *= 1.0 - 0.99;
  EXPECT_TRUE(ExtractTargets(grid, w, hold, previous).empty());
}

TEST(LocalMaximaExtraction, HoldReachesOnlyAWindowFromThePreviousEstimate) {
  const ParticleGrid grid(GridParams{});
  std::vector<double> w(3600, 0.0);
  Put(w, grid, 20, 20, 0.01);
  ExtractionParams hold;
  hold.hold_threshold = 0.005;
  const std::vector<Vec2> two_away = {grid.Position(grid.Id(22, 18))};    // k = 2 columns and rows
  const std::vector<Vec2> three_away = {grid.Position(grid.Id(23, 20))};  // k + 1 columns
  EXPECT_EQ(ExtractTargets(grid, w, hold, two_away).size(), 1u);
  EXPECT_TRUE(ExtractTargets(grid, w, hold, three_away).empty());
  const std::vector<Vec2> outside = {Vec2(-5.0, 20.5)};  // off the grid: holds nothing
  EXPECT_TRUE(ExtractTargets(grid, w, hold, outside).empty());
  // With the cell-weight test the hold threshold replaces the cell threshold.
  hold.cell_weight_threshold = 0.05;
  EXPECT_TRUE(ExtractTargets(grid, w, hold).empty());
  EXPECT_EQ(ExtractTargets(grid, w, hold, two_away).size(), 1u);
}

// A static target's mass after many scans is close to a sampled Gaussian narrower than a cell:
// its window mean sits near the peak cell's centre, the log-quadratic vertex at the mean.
TEST(LocalMaximaExtraction, LogQuadraticPositionFindsASampledGaussiansCentreInsideACell) {
  const ParticleGrid grid(GridParams{});
  const Vec2 centre(20.3, 30.8);
  const double s = 0.3;
  std::vector<double> w(3600, 0.0);
  for (int id = 0; id < grid.size(); ++id) {
    const double d2 = (grid.Position(id) - centre).squaredNorm();
    if (d2 < 25.0) w[static_cast<std::size_t>(id)] = std::exp(-d2 / (2.0 * s * s));
  }
  const std::vector<TargetEstimate> mean = ExtractTargets(grid, w);
  ASSERT_EQ(mean.size(), 1u);
  EXPECT_GT((mean[0].position - centre).norm(), 0.2);
  ExtractionParams quadratic;
  quadratic.position = PeakPosition::kLogQuadratic;
  const std::vector<TargetEstimate> vertex = ExtractTargets(grid, w, quadratic);
  ASSERT_EQ(vertex.size(), 1u);
  EXPECT_NEAR((vertex[0].position - centre).norm(), 0.0, 1e-9);
  EXPECT_EQ(vertex[0].mass, mean[0].mass);
  // All the mass in one cell, or a neighbour off the grid: that axis keeps the window mean.
  std::vector<double> single(3600, 0.0);
  Put(single, grid, 7, 0, 0.7);
  Put(single, grid, 8, 0, 0.2);
  Put(single, grid, 6, 0, 0.1);
  const std::vector<TargetEstimate> edge = ExtractTargets(grid, single, quadratic);
  ASSERT_EQ(edge.size(), 1u);
  EXPECT_NEAR(edge[0].position.x(), 7.5 + 0.5 * (std::log(0.1) - std::log(0.2)) / (std::log(0.1) - 2 * std::log(0.7) + std::log(0.2)), 1e-12);
  EXPECT_NEAR(edge[0].position.y(), 0.5, 1e-12);  // row 0: no row below it
}

// Two static targets 0.6 m apart: their mass makes one peak of about 2, one estimate under the
// lineage's rule (a missed target for OSPA), two under the rounded window mass.
TEST(LocalMaximaExtraction, RoundedMassPerPeakCountsACloserPairTwice) {
  const ParticleGrid grid(GridParams{});
  std::vector<double> w(3600, 0.0);
  Put(w, grid, 30, 30, 1.1);
  Put(w, grid, 31, 30, 0.8);  // the pair: one window, mass 1.9
  Put(w, grid, 10, 50, 1.4);  // a lone target with mass 1.4: round() gives 1
  Put(w, grid, 50, 10, 0.3);  // a weak peak: max(1, round(0.3)) = 1
  Put(w, grid, 20, 20, 1.0);
  Put(w, grid, 22, 20, 0.9);  // two cells away: outside the 3 x 3 that counts, one estimate
  ExtractionParams one;
  one.window_mass_threshold = 0.2;
  ASSERT_EQ(ExtractTargets(grid, w, one).size(), 4u);
  ExtractionParams rounded = one;
  rounded.targets_per_peak = TargetsPerPeak::kRoundedMass;
  const std::vector<TargetEstimate> peaks = ExtractTargets(grid, w, rounded);
  ASSERT_EQ(peaks.size(), 5u);  // ascending peak id: (50, 10), (20, 20), the pair twice, (10, 50)
  EXPECT_NEAR(peaks[0].mass, 0.3, 1e-12);
  EXPECT_NEAR(peaks[1].mass, 1.9, 1e-12);  // its window's mass, but 1.0 within one cell
  EXPECT_NEAR(peaks[2].mass, 0.95, 1e-12);
  EXPECT_EQ(peaks[2].position, peaks[3].position);
  EXPECT_NEAR(peaks[2].position.x(), (1.1 * 30.5 + 0.8 * 31.5) / 1.9, 1e-12);
  EXPECT_NEAR(peaks[4].mass, 1.4, 1e-12);
}

TEST(LocalMaximaExtraction, RejectsBadOptionThresholds) {
  const ParticleGrid grid(GridParams{});
  const std::vector<double> w(3600, 0.0);
  for (const double bad : {0.0, -0.1, std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()}) {
    ExtractionParams p;
    p.cell_weight_threshold = bad;
    EXPECT_THROW((void)ExtractTargets(grid, w, p), std::invalid_argument) << bad;
    p = ExtractionParams{};
    p.hold_threshold = bad;
    EXPECT_THROW((void)ExtractTargets(grid, w, p), std::invalid_argument) << bad;
  }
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
