// Properties of the centralized PHD filter that the distributed filter relies on.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include "core/phd/phd_filter.h"
#include "testing/bits.h"
#include "testing/shuffled.h"

namespace cuvtrack::phd {
namespace {

using test_support::Shuffled;
using test_support::Bits;

// The paper's setup with more clutter, so scans are busy.
PhdParams BusyParams() {
  PhdParams params;
  params.sensor.clutter_rate = 3.0;
  return params;
}

// Random scans with distinct robot ids, simulated from random targets with a random seed.
std::vector<SensorScan> RandomScans(const PhdFilter& filter) {
  const auto seed = *rc::gen::arbitrary<std::uint64_t>();
  const int robots = *rc::gen::inRange(1, 7);
  const int targets = *rc::gen::inRange(0, 10);
  std::mt19937_64 rng(seed);
  std::vector<Vec2> truth;
  for (int k = 0; k < targets; ++k) truth.emplace_back(60.0 * (rng() >> 11) * 0x1p-53, 60.0 * (rng() >> 11) * 0x1p-53);
  std::vector<int> ids(20);
  for (int k = 0; k < 20; ++k) ids[static_cast<std::size_t>(k)] = k;
  std::shuffle(ids.begin(), ids.end(), rng);
  std::vector<SensorScan> scans;
  for (int r = 0; r < robots; ++r) {
    // Grid-aligned positions half the time: particles on the field-of-view circle.
    const bool aligned = (rng() & 1) != 0;
    Vec2 q(6.0 + 48.0 * (rng() >> 11) * 0x1p-53, 6.0 + 48.0 * (rng() >> 11) * 0x1p-53);
    if (aligned) q = Vec2(std::round(q.x()) + 0.5, std::round(q.y()) + 0.5);
    scans.push_back({ids[static_cast<std::size_t>(r)], q, filter.sensor_model().Simulate(q, truth, rng)});
  }
  return scans;
}

RC_GTEST_PROP(PhdProperty, MultiSensorUpdateIsIndependentOfScanOrder, ()) {
  PhdFilter a(BusyParams());
  PhdFilter b(BusyParams());
  std::vector<SensorScan> scans = RandomScans(a);
  a.Update(scans);
  const std::vector<SensorScan> shuffled = Shuffled(scans);
  b.Update(shuffled);
  for (std::size_t i = 0; i < a.weights().size(); ++i) RC_ASSERT(Bits(a.weights()[i]) == Bits(b.weights()[i]));
}

RC_GTEST_PROP(PhdProperty, PartialNormalizersMergeToTheCentralizedNormalizers, ()) {
  PhdFilter filter(BusyParams());
  // A non-uniform prior, as after some updates.
  filter.Update(RandomScans(filter));
  const std::vector<SensorScan> scans = RandomScans(filter);
  const SensorScan& scan = scans.front();
  const std::vector<int> ids = FieldOfViewIds(filter.grid(), filter.sensor_model(), scan);
  const std::vector<double> centralized = Normalizers(
      filter.sensor_model(), scan, PartialNormalizers(filter.grid(), filter.sensor_model(), scan, ids, filter.weights()));
  // Any split of the field of view over up to 6 robots, each summing in any order, merged in any order.
  const int parts = *rc::gen::inRange(1, 7);
  const auto owner = *rc::gen::container<std::vector<int>>(ids.size(), rc::gen::inRange(0, parts));
  std::vector<std::vector<int>> held(static_cast<std::size_t>(parts));
  for (std::size_t k = 0; k < ids.size(); ++k) held[static_cast<std::size_t>(owner[k])].push_back(ids[k]);
  std::vector<std::vector<ExactSum>> partials;
  for (auto& part : held) {
    part = Shuffled(part);
    partials.push_back(PartialNormalizers(filter.grid(), filter.sensor_model(), scan, part, filter.weights()));
  }
  partials = Shuffled(partials);
  std::vector<ExactSum> merged(scan.measurements.size());
  for (const auto& partial : partials) {
    for (std::size_t z = 0; z < merged.size(); ++z) merged[z].Add(partial[z]);
  }
  const std::vector<double> distributed = Normalizers(filter.sensor_model(), scan, merged);
  RC_ASSERT(distributed.size() == centralized.size());
  for (std::size_t z = 0; z < distributed.size(); ++z) RC_ASSERT(Bits(distributed[z]) == Bits(centralized[z]));
  // Per-particle updates with the merged η reproduce the centralized ApplyScan bit for bit.
  std::vector<double> oracle(filter.weights().begin(), filter.weights().end());
  ApplyScan(filter.grid(), filter.sensor_model(), scan, oracle);
  for (const int id : ids) {
    const double w = filter.weights()[static_cast<std::size_t>(id)];
    const double local = UpdatedWeight(filter.sensor_model(), scan, distributed, filter.grid().Position(id), w);
    RC_ASSERT(Bits(local) == Bits(oracle[static_cast<std::size_t>(id)]));
  }
}

RC_GTEST_PROP(PhdProperty, SameSeedGivesBitwiseIdenticalScans, ()) {
  const SensorModel sensor(BusyParams().sensor, 1.0);
  const auto seed = *rc::gen::arbitrary<std::uint64_t>();
  const auto coordinates = *rc::gen::container<std::vector<int>>(rc::gen::inRange(-8000, 8000));
  std::vector<Vec2> targets;
  for (std::size_t k = 0; k + 1 < coordinates.size(); k += 2) {
    targets.emplace_back(coordinates[k] * 1e-3, coordinates[k + 1] * 1e-3);
  }
  std::mt19937_64 first(seed);
  std::mt19937_64 second(seed);
  for (int step = 0; step < 5; ++step) {
    const std::vector<Measurement> a = sensor.Simulate(Vec2(0.25, -0.5), targets, first);
    const std::vector<Measurement> b = sensor.Simulate(Vec2(0.25, -0.5), targets, second);
    RC_ASSERT(a.size() == b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      RC_ASSERT(Bits(a[k].range) == Bits(b[k].range));
      RC_ASSERT(Bits(a[k].bearing) == Bits(b[k].bearing));
    }
  }
}

RC_GTEST_PROP(PhdProperty, PredictionLosesMassOnlyThroughSurvivalAndTheBoundary, ()) {
  const ParticleGrid grid(GridParams{});
  TargetModelParams p;
  p.birth = BirthKind::kNone;
  p.survival = *rc::gen::inRange(0, 101) / 100.0;
  p.max_speed = *rc::gen::inRange(0, 40) / 10.0;
  const TargetModel model(p, grid);
  const int margin = model.kernel_radius_cells();
  const auto raw = *rc::gen::container<std::vector<int>>(static_cast<std::size_t>(grid.size()), rc::gen::inRange(0, 1000));
  std::vector<double> interior(raw.size(), 0.0);
  std::vector<double> anywhere(raw.size(), 0.0);
  for (int id = 0; id < grid.size(); ++id) {
    const double w = raw[static_cast<std::size_t>(id)] * 1e-6;
    anywhere[static_cast<std::size_t>(id)] = w;
    const int c = grid.Column(id);
    const int r = grid.Row(id);
    if (c >= margin && r >= margin && c < grid.columns() - margin && r < grid.rows() - margin) {
      interior[static_cast<std::size_t>(id)] = w;
    }
  }
  const double kept = ExactTotal(model.Predict(interior));
  RC_ASSERT(std::abs(kept - p.survival * ExactTotal(interior)) <= 1e-12 * std::max(1.0, kept));
  RC_ASSERT(ExactTotal(model.Predict(anywhere)) <= p.survival * ExactTotal(anywhere) * (1 + 1e-12));
}

}  // namespace
}  // namespace cuvtrack::phd
