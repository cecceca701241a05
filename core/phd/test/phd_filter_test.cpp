#include "core/phd/phd_filter.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "core/phd/extraction.h"

namespace cuvtrack::phd {
namespace {

// Perfect detection inside the range, no clutter.
SensorParams PerfectSensor() {
  SensorParams p;
  p.clutter_rate = 0.0;
  p.detection_table_probability.assign(p.detection_table_range.size(), 1.0);
  return p;
}

double MassNear(const PhdFilter& filter, const Vec2& centre, double radius) {
  ExactSum mass;
  for (const int id : filter.grid().IdsInDisc(centre, radius)) mass.Add(filter.weights()[static_cast<std::size_t>(id)]);
  return mass.Round();
}

TEST(PhdFilter, StartsAtThePaperInitialWeight) {
  const PhdFilter filter(PhdParams{});
  EXPECT_EQ(filter.weights().size(), 3600u);
  EXPECT_EQ(filter.weights()[17], 2.7e-4);
  EXPECT_NEAR(filter.ExpectedCount(), 0.972, 1e-12);
}

TEST(PhdFilter, UpdateWithoutMeasurementsIsMissedDetection) {
  PhdParams params;
  params.target = StaticTargetParams();
  PhdFilter filter(params);
  const std::vector<double> before(filter.weights().begin(), filter.weights().end());
  const SensorScan scan{3, Vec2(20.2, 31.7), {}};
  filter.Update(std::span<const SensorScan>(&scan, 1));
  for (int id = 0; id < filter.grid().size(); ++id) {
    const double pd = filter.sensor_model().DetectionProbability(filter.grid().Position(id), scan.position);
    EXPECT_EQ(filter.weights()[static_cast<std::size_t>(id)], (1.0 - pd) * before[static_cast<std::size_t>(id)]) << id;
  }
}

TEST(PhdFilter, SingleClutterFreeMeasurementAddsOneTarget) {
  PhdParams params;
  params.target = StaticTargetParams();
  params.sensor = PerfectSensor();
  PhdFilter filter(params);
  const SensorScan scan{0, Vec2(30, 30), {{2.0, 0.4}}};
  const double outside = filter.ExpectedCount() - MassNear(filter, scan.position, 6.0);
  filter.Update(std::span<const SensorScan>(&scan, 1));
  // p_d = 1 in the field of view: the missed-detection term vanishes there and Σ ψ v / η = 1.
  EXPECT_NEAR(filter.ExpectedCount(), outside + 1.0, 1e-12);
}

// Eq. (5) written out with clutter: v'(x) = (1 − p_D(x)) v(x) + Σ_z ψ_z(x) v(x) / η_z with
// η_z = κ(z) + Σ_j ψ_z(x_j) v(x_j), summed here in long double over every particle.
TEST(PhdFilter, UpdateFollowsTheFormulaWithClutter) {
  PhdParams params;
  params.target = StaticTargetParams();
  params.sensor.clutter_rate = 0.5;
  PhdFilter filter(params);
  const SensorScan scan{0, Vec2(30.3, 29.6), {{2.0, 0.4}, {4.5, -1.2}}};
  const SensorModel& sensor = filter.sensor_model();
  const std::vector<double> before(filter.weights().begin(), filter.weights().end());
  std::vector<long double> eta;
  for (const Measurement& z : scan.measurements) {
    long double sum = 0.0L;
    for (int id = 0; id < filter.grid().size(); ++id) {
      sum += static_cast<long double>(sensor.Psi(z, filter.grid().Position(id), scan.position)) * before[static_cast<std::size_t>(id)];
    }
    const double clutter = sensor.ClutterDensity(z);
    ASSERT_GT(clutter, 1e-2 * static_cast<double>(sum)) << "clutter must matter for the test to mean anything";
    eta.push_back(sum + clutter);
  }
  filter.Update(std::span<const SensorScan>(&scan, 1));
  for (int id = 0; id < filter.grid().size(); ++id) {
    const Vec2 x = filter.grid().Position(id);
    const double w = before[static_cast<std::size_t>(id)];
    long double expected = (1.0L - sensor.DetectionProbability(x, scan.position)) * w;
    for (std::size_t k = 0; k < eta.size(); ++k) expected += sensor.Psi(scan.measurements[k], x, scan.position) * w / eta[k];
    EXPECT_NEAR(filter.weights()[static_cast<std::size_t>(id)], static_cast<double>(expected), 1e-12 * w) << id;
  }
}

TEST(PhdFilter, SingleTargetIsLocalizedAfterSomeSteps) {
  PhdParams params;
  params.target = StaticTargetParams();
  params.sensor = PerfectSensor();
  PhdFilter filter(params);
  const Vec2 target(32.3, 31.6);
  const std::vector<Vec2> truth = {target};
  std::mt19937_64 rng(11);
  for (int step = 0; step < 10; ++step) {
    const Vec2 robot(29.0 + 0.2 * step, 30.0);
    const SensorScan scan{0, robot, filter.sensor_model().Simulate(robot, truth, rng)};
    filter.Step(std::span<const SensorScan>(&scan, 1));
  }
  EXPECT_NEAR(MassNear(filter, target, 1.5), 1.0, 0.05);
  const std::vector<TargetEstimate> peaks = ExtractTargets(filter.grid(), filter.weights());
  ASSERT_FALSE(peaks.empty());
  EXPECT_LT((peaks.front().position - target).norm(), 0.8);
}

// Finding 33, in the filter: a robot parked on a static target (where the coverage controller
// takes it) keeps the target's mass under the default clutter, and the default extraction
// finds it.
TEST(PhdFilter, StaticTargetUnderTheRobotKeepsItsMassUnderClutter) {
  PhdParams params;
  params.target = StaticTargetParams();  // default sensor: clutter 0.04 per scan, p_d 0.99 near
  PhdFilter filter(params);
  const Vec2 target(20.8, 30.3);
  const Vec2 robot(20.2, 30.6);  // in the same cell, 0.67 m away
  const std::vector<Vec2> truth = {target};
  std::mt19937_64 rng(5);
  for (int step = 0; step < 30; ++step) {
    const SensorScan scan{0, robot, filter.sensor_model().Simulate(robot, truth, rng)};
    filter.Step(std::span<const SensorScan>(&scan, 1));
  }
  EXPECT_GT(MassNear(filter, target, 1.5), 0.9);
  const std::vector<TargetEstimate> peaks = ExtractTargets(filter.grid(), filter.weights());
  ASSERT_EQ(peaks.size(), 1u);
  EXPECT_LT((peaks.front().position - target).norm(), 0.8);
}

TEST(PhdFilter, MovingTargetIsTracked) {
  PhdParams params;  // dynamic defaults: random walk, v_max = 1 m/s, boundary births
  params.sensor = PerfectSensor();
  PhdFilter filter(params);
  std::mt19937_64 rng(12);
  Vec2 target(20.0, 20.0);
  for (int step = 0; step < 15; ++step) {
    target += Vec2(0.6, 0.3);
    const std::vector<Vec2> truth = {target};
    const Vec2 robot = target + Vec2(-2.0, 1.0);
    const SensorScan scan{0, robot, filter.sensor_model().Simulate(robot, truth, rng)};
    filter.Step(std::span<const SensorScan>(&scan, 1));
  }
  EXPECT_NEAR(MassNear(filter, target, 1.5), 1.0, 0.1);
}

TEST(PhdFilter, MultiSensorUpdateRunsInAscendingRobotId) {
  PhdParams params;
  PhdFilter forward(params);
  PhdFilter reversed(params);
  PhdFilter sequential(params);
  std::vector<SensorScan> scans = {
      {1, Vec2(30, 30), {{2.0, 0.1}, {4.0, -2.0}}},
      {4, Vec2(33, 31), {{1.5, 2.9}}},
      {7, Vec2(29, 34), {{3.3, -1.2}, {0.5, 0.0}}},
  };
  forward.Update(scans);
  std::reverse(scans.begin(), scans.end());
  reversed.Update(scans);
  for (auto it = scans.rbegin(); it != scans.rend(); ++it) sequential.Update(std::span<const SensorScan>(&*it, 1));
  for (std::size_t i = 0; i < forward.weights().size(); ++i) {
    ASSERT_EQ(std::bit_cast<std::uint64_t>(forward.weights()[i]), std::bit_cast<std::uint64_t>(reversed.weights()[i]));
    ASSERT_EQ(std::bit_cast<std::uint64_t>(forward.weights()[i]), std::bit_cast<std::uint64_t>(sequential.weights()[i]));
  }
  scans.push_back(scans.front());
  EXPECT_THROW(forward.Update(scans), std::invalid_argument);
}

TEST(PhdFilter, PartialNormalizersOverSplitIdsMatchTheWhole) {
  const PhdFilter filter(PhdParams{});
  const SensorScan scan{2, Vec2(10.0, 10.0), {{2.0, 0.1}, {5.5, 3.0}, {0.3, -0.7}}};
  const std::vector<int> ids = FieldOfViewIds(filter.grid(), filter.sensor_model(), scan);
  const std::vector<double> whole =
      Normalizers(filter.sensor_model(), scan, PartialNormalizers(filter.grid(), filter.sensor_model(), scan, ids, filter.weights()));
  // Three "robots" holding interleaved subsets of the field of view, merged in reverse order.
  std::vector<std::vector<int>> parts(3);
  for (std::size_t k = 0; k < ids.size(); ++k) parts[(k * 7) % 3].push_back(ids[k]);
  std::vector<ExactSum> merged(scan.measurements.size());
  for (auto part = parts.rbegin(); part != parts.rend(); ++part) {
    const std::vector<ExactSum> partial =
        PartialNormalizers(filter.grid(), filter.sensor_model(), scan, *part, filter.weights());
    for (std::size_t z = 0; z < merged.size(); ++z) merged[z].Add(partial[z]);
  }
  const std::vector<double> distributed = Normalizers(filter.sensor_model(), scan, merged);
  for (std::size_t z = 0; z < whole.size(); ++z) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(whole[z]), std::bit_cast<std::uint64_t>(distributed[z]));
  }
}

TEST(PhdFilter, RejectsBadParameters) {
  PhdParams params;
  params.initial_weight = -1.0;
  EXPECT_THROW(PhdFilter{params}, std::invalid_argument);
  PhdFilter filter{PhdParams{}};
  EXPECT_THROW(filter.set_weights(std::vector<double>(5, 0.0)), std::invalid_argument);
  const SensorScan scan{0, Vec2(1, 1), {{1.0, 0.0}}};
  EXPECT_THROW((void)Normalizers(filter.sensor_model(), scan, std::vector<ExactSum>{}), std::invalid_argument);
  const std::vector<int> bad_ids = {5000};
  EXPECT_THROW((void)PartialNormalizers(filter.grid(), filter.sensor_model(), scan, bad_ids, filter.weights()),
               std::invalid_argument);
}

}  // namespace
}  // namespace cuvtrack::phd
