#include "core/phd/target_model.h"

#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "core/phd/exact_sum.h"

namespace cuvtrack::phd {
namespace {

double KernelTotal(const TargetModel& model) {
  ExactSum total;
  for (const KernelOffset& o : model.kernel()) total.Add(o.weight);
  return total.Round();
}

// A blob of mass far from the grid edges.
std::vector<double> InteriorBlob(const ParticleGrid& grid) {
  std::vector<double> w(static_cast<std::size_t>(grid.size()), 0.0);
  for (int row = 25; row < 35; ++row) {
    for (int column = 20; column < 40; ++column) w[static_cast<std::size_t>(grid.Id(column, row))] = 0.01 * (1 + (row * column) % 7);
  }
  return w;
}

TEST(TargetModel, PaperRandomWalkKernelHasFiveUniformOffsets) {
  const ParticleGrid grid(GridParams{});
  TargetModelParams p = DynamicTargetParams();
  p.birth = BirthKind::kNone;
  const TargetModel model(p, grid);
  ASSERT_EQ(model.kernel().size(), 5u);
  for (const KernelOffset& o : model.kernel()) {
    EXPECT_LE(o.dx * o.dx + o.dy * o.dy, 1);
    EXPECT_DOUBLE_EQ(o.weight, 0.2);
  }
  EXPECT_EQ(model.kernel_radius_cells(), 1);
}

TEST(TargetModel, KernelsAreProperAndBoundedByTheMaximumTravel) {
  GridParams g;
  g.resolution = 0.5;
  const ParticleGrid grid(g);
  for (const KernelProfile profile : {KernelProfile::kUniform, KernelProfile::kTruncatedGaussian}) {
    for (const double speed : {0.0, 0.4, 1.0, 1.7, 3.0}) {
      TargetModelParams p;
      p.max_speed = speed;
      p.profile = profile;
      const TargetModel model(p, grid);
      EXPECT_NEAR(KernelTotal(model), 1.0, 1e-15);
      for (const KernelOffset& o : model.kernel()) {
        EXPECT_GE(o.weight, 0.0);
        EXPECT_LE(std::hypot(o.dx * 0.5, o.dy * 0.5), speed + 1e-9);
        // Symmetric: the reversed offset has the same weight.
        bool found = false;
        for (const KernelOffset& r : model.kernel()) found = found || (r.dx == -o.dx && r.dy == -o.dy && r.weight == o.weight);
        EXPECT_TRUE(found);
      }
    }
  }
  TargetModelParams p;
  p.max_speed = 1.0;
  EXPECT_EQ(TargetModel(p, grid).kernel().size(), 13u);  // ‖(dx, dy)‖ ≤ 2 cells
}

TEST(TargetModel, PredictionConservesInteriorMassTimesSurvival) {
  const ParticleGrid grid(GridParams{});
  for (const TargetModelParams& base : {StaticTargetParams(), DynamicTargetParams()}) {
    TargetModelParams p = base;
    p.birth = BirthKind::kNone;
    p.survival = 0.9;
    const TargetModel model(p, grid);
    const std::vector<double> prior = InteriorBlob(grid);
    const std::vector<double> predicted = model.Predict(prior);
    EXPECT_NEAR(ExactTotal(predicted), 0.9 * ExactTotal(prior), 1e-14);
  }
}

TEST(TargetModel, MassLeavingTheGridIsLost) {
  const ParticleGrid grid(GridParams{});
  TargetModelParams p;
  p.birth = BirthKind::kNone;
  p.survival = 1.0;
  const TargetModel model(p, grid);
  std::vector<double> prior(static_cast<std::size_t>(grid.size()), 0.0);
  prior[0] = 1.0;  // corner: two of five offsets leave the grid
  const std::vector<double> predicted = model.Predict(prior);
  EXPECT_DOUBLE_EQ(ExactTotal(predicted), 0.6);
  EXPECT_DOUBLE_EQ(predicted[0], 0.2);
  EXPECT_DOUBLE_EQ(predicted[1], 0.2);
  EXPECT_DOUBLE_EQ(predicted[static_cast<std::size_t>(grid.Id(0, 1))], 0.2);
}

TEST(TargetModel, BirthModels) {
  const ParticleGrid grid(GridParams{});
  TargetModelParams p;
  p.birth_rate = 0.5;
  p.birth = BirthKind::kBoundary;
  const TargetModel boundary(p, grid);
  EXPECT_NEAR(ExactTotal(boundary.birth()), 0.5, 1e-15);
  EXPECT_GT(boundary.birth()[static_cast<std::size_t>(grid.Id(0, 30))], 0.0);
  EXPECT_EQ(boundary.birth()[static_cast<std::size_t>(grid.Id(1, 30))], 0.0);
  EXPECT_DOUBLE_EQ(boundary.birth()[0], 0.5 / 236.0);  // 4 · 60 − 4 particles on the outer ring
  p.birth = BirthKind::kUniform;
  const TargetModel uniform(p, grid);
  EXPECT_DOUBLE_EQ(uniform.birth()[1234], 0.5 / 3600.0);
  const std::vector<double> zero(3600, 0.0);
  EXPECT_NEAR(ExactTotal(uniform.Predict(zero)), 0.5, 1e-15);
  EXPECT_EQ(ExactTotal(TargetModel(StaticTargetParams(), grid).birth()), 0.0);
}

TEST(TargetModel, WholeGridPredictionEqualsPerParticlePrediction) {
  const ParticleGrid grid(GridParams{});
  for (const double speed : {0.0, 1.0, 2.5}) {
    TargetModelParams p;
    p.max_speed = speed;
    p.profile = KernelProfile::kTruncatedGaussian;
    const TargetModel model(p, grid);
    std::vector<double> prior(3600);
    for (std::size_t i = 0; i < prior.size(); ++i) prior[i] = 1e-4 * static_cast<double>((i * 7919) % 101);
    const std::vector<double> predicted = model.Predict(prior);
    for (int id = 0; id < grid.size(); ++id) {
      const double single = model.PredictAt(id, [&](int source) { return prior[static_cast<std::size_t>(source)]; });
      ASSERT_EQ(predicted[static_cast<std::size_t>(id)], single) << id;
    }
  }
}

TEST(TargetModel, PredictionOnRowsOfAWindowEqualsPerParticlePrediction) {
  const ParticleGrid grid(GridParams{});
  for (const double speed : {0.0, 1.0, 2.5}) {
    TargetModelParams p;
    p.max_speed = speed;
    const TargetModel model(p, grid);
    const int r = model.kernel_radius_cells();
    // Rows 0 … 5 of a cell at the grid's bottom-left corner, ragged, one row empty; the prior
    // given on the window of its sources only.
    const int first_row = 0;
    const std::vector<std::pair<int, int>> columns = {{0, 4}, {1, 6}, {3, 2}, {0, 8}, {2, 7}, {5, 5}};
    const GridWindow window{0, 0, 8 + r + 1, 6 + r};
    std::vector<double> prior(window.size());
    for (std::size_t i = 0; i < prior.size(); ++i) prior[i] = 1e-3 * static_cast<double>((i * 7919) % 101);
    std::vector<double> predicted(27, std::nan(""));
    model.PredictRows(first_row, columns, window, prior, predicted.data());
    std::size_t k = 0;
    for (std::size_t j = 0; j < columns.size(); ++j) {
      const int row = first_row + static_cast<int>(j);
      for (int column = columns[j].first; column <= columns[j].second; ++column, ++k) {
        const double single = model.PredictAt(grid.Id(column, row), [&](int source) {
          return prior[window.Slot(grid.Column(source), grid.Row(source))];
        });
        ASSERT_EQ(predicted[k], single) << speed << " " << column << " " << row;
      }
    }
    EXPECT_EQ(k, predicted.size());
  }
}

TEST(TargetModel, RejectsBadParameters) {
  const ParticleGrid grid(GridParams{});
  TargetModelParams p;
  p.survival = 1.5;
  EXPECT_THROW(TargetModel(p, grid), std::invalid_argument);
  p = TargetModelParams{};
  p.time_step = 0.0;
  EXPECT_THROW(TargetModel(p, grid), std::invalid_argument);
  p = TargetModelParams{};
  p.max_speed = -1.0;
  EXPECT_THROW(TargetModel(p, grid), std::invalid_argument);
  p = TargetModelParams{};
  p.birth_rate = std::nan("");
  EXPECT_THROW(TargetModel(p, grid), std::invalid_argument);
  EXPECT_THROW((void)TargetModel(TargetModelParams{}, grid).Predict(std::vector<double>(3, 0.0)), std::invalid_argument);
}

}  // namespace
}  // namespace cuvtrack::phd
