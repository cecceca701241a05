#include "core/phd/sensor_model.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "core/phd/random.h"

namespace cuvtrack::phd {
namespace {

TEST(SensorModel, DetectionTableIsScaledToTheRange) {
  const SensorModel sensor(SensorParams{}, 1.0);  // R = 6 m, table for 5 m: scale 1.2
  EXPECT_DOUBLE_EQ(sensor.DetectionProbability(0.0), 0.99);
  EXPECT_DOUBLE_EQ(sensor.DetectionProbability(2.36 * 1.2), 0.99);
  EXPECT_NEAR(sensor.DetectionProbability(0.5 * (2.36 + 2.5) * 1.2), 0.5 * (0.99 + 0.9365), 1e-12);
  EXPECT_DOUBLE_EQ(sensor.DetectionProbability(3.0 * 1.2), 0.7804);
  EXPECT_DOUBLE_EQ(sensor.DetectionProbability(6.0), 0.4682);
  EXPECT_EQ(sensor.DetectionProbability(std::nextafter(6.0, 7.0)), 0.0);
  EXPECT_EQ(sensor.DetectionProbability(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(sensor.DetectionProbability(Vec2(3, 4), Vec2(0, 0)), sensor.DetectionProbability(5.0));
}

TEST(SensorModel, ClutterDensityIntegratesToTheRate) {
  const SensorModel sensor(SensorParams{}, 1.0);
  const double c = sensor.ClutterDensity({1.0, 0.3});
  EXPECT_NEAR(c * 2.0 * std::numbers::pi * 6.0, 0.04, 1e-15);
  EXPECT_EQ(sensor.ClutterDensity({6.5, 0.0}), 0.0);
}

TEST(SensorModel, LikelihoodIsANormalizedDensityInMeasurementSpace) {
  SensorParams p;
  p.range_sigma = 0.1;
  p.bearing_sigma = 0.05;
  p.grid_spread_in_likelihood = false;
  const SensorModel sensor(p, 1.0);
  const Vec2 q(1.0, 2.0);
  const Vec2 x(4.0, 6.0);  // range 5, bearing atan2(4, 3)
  double integral = 0.0;
  const double dr = 0.002;
  const double db = 0.001;
  for (double r = 4.0; r < 6.0; r += dr) {
    for (double b = 0.7; b < 1.15; b += db) integral += sensor.Likelihood({r, b}, x, q) * dr * db;
  }
  EXPECT_NEAR(integral, 1.0, 1e-3);
  EXPECT_NEAR(sensor.Psi({5.0, std::atan2(4.0, 3.0)}, x, q),
              sensor.DetectionProbability(5.0) / (2.0 * std::numbers::pi * 0.1 * 0.05), 1e-9);
}

TEST(SensorModel, GridSpreadWidensTheLikelihood) {
  const SensorModel raw([] {
    SensorParams p;
    p.grid_spread_in_likelihood = false;
    return p;
  }(), 1.0);
  const SensorModel spread(SensorParams{}, 1.0);
  const Vec2 q(0, 0);
  const Measurement z{3.0, 0.0};
  // A particle half a cell away in range: hopeless for σ_r = 2 cm, plausible with the spread.
  EXPECT_LT(raw.Likelihood(z, Vec2(3.5, 0.0), q), 1e-100);
  EXPECT_GT(spread.Likelihood(z, Vec2(3.5, 0.0), q), 0.1 * spread.Likelihood(z, Vec2(3.0, 0.0), q));
}

// Finding 33: a target in the cell the sensor stands in can lie at any bearing. The spread
// h²/(12 r̂²) grows as r̂ → 0 up to π²/3, the variance of a uniform bearing; with the old floor
// r̂ ≥ h/2 the opposite side of the cell had likelihood ~1e-7 of the near side, so such a
// detection was taken for clutter and the target's mass decayed by (1 − p_d) each scan.
TEST(SensorModel, TargetInTheSensorsOwnCellIsNotTakenForClutter) {
  const SensorModel sensor(SensorParams{}, 1.0);
  const Vec2 q(10.3, 10.5);
  const Vec2 cell_centre(10.5, 10.5);  // r̂ = 0.2 m at bearing 0
  const double near_side = sensor.Likelihood(Measurement{0.2, 0.0}, cell_centre, q);
  const double far_side = sensor.Likelihood(Measurement{0.2, std::numbers::pi - 1e-9}, cell_centre, q);
  EXPECT_GT(far_side / near_side, 0.05);  // σ_b′² = 0.02² + 1/(12 · 0.04) ≈ 2.08: ratio e^{-π²/4.17} ≈ 0.094
  EXPECT_LT(far_side / near_side, 0.15);
  // On top of the cell centre the bearing is uniform-like: the capped variance π²/3.
  const double at_centre = sensor.Likelihood(Measurement{0.0, 0.0}, cell_centre, cell_centre);
  const double opposite = sensor.Likelihood(Measurement{0.0, std::numbers::pi - 1e-9}, cell_centre, cell_centre);
  EXPECT_TRUE(std::isfinite(at_centre));
  const double sigma_b2 = std::pow(SensorParams{}.bearing_sigma, 2) + std::numbers::pi * std::numbers::pi / 3.0;
  EXPECT_NEAR(opposite / at_centre, std::exp(-0.5 * std::numbers::pi * std::numbers::pi / sigma_b2), 1e-6);
}

// p_d by the table's definition: the count of (scaled) table ranges ≤ r, then the
// interpolation of its segment, the reference the bucketed search must reproduce bit for bit.
double TableDetection(const SensorParams& p, double r) {
  if (!(r >= 0.0) || r > p.range) return 0.0;
  std::vector<double> t;
  for (const double x : p.detection_table_range) t.push_back(x * (p.range / p.detection_table_range.back()));
  t.back() = p.range;
  std::size_t k = 0;
  while (k < t.size() && t[k] <= r) ++k;
  const auto& pd = p.detection_table_probability;
  if (k == t.size()) return pd.back();
  return pd[k - 1] + (pd[k] - pd[k - 1]) * ((r - t[k - 1]) / (t[k] - t[k - 1]));
}

// The default table, one whose ranges crowd (entries 10⁻⁹ R apart: more buckets, or none),
// and random tables; at every table range, its neighbours, and random ranges.
TEST(SensorModel, DetectionProbabilityIsTheTablesInterpolationBitForBit) {
  std::vector<SensorParams> tables(1);
  SensorParams crowded;
  crowded.detection_table_range = {0.0, 1.0, 1.0 + 1e-9, 1.0 + 2e-9, 1.0 + 3e-9, 5.0};
  crowded.detection_table_probability = {0.9, 0.8, 0.7, 0.6, 0.5, 0.4};
  tables.push_back(crowded);
  std::mt19937_64 rng(11);
  for (int n = 0; n < 20; ++n) {
    SensorParams p;
    p.range = 0.5 + 10.0 * UniformUnit(rng);
    p.detection_table_range = {0.0};
    p.detection_table_probability = {UniformUnit(rng)};
    const int entries = 2 + static_cast<int>(30.0 * UniformUnit(rng));
    for (int k = 0; k < entries; ++k) {
      p.detection_table_range.push_back(p.detection_table_range.back() + 0.01 + UniformUnit(rng));
      p.detection_table_probability.push_back(UniformUnit(rng));
    }
    tables.push_back(p);
  }
  for (const SensorParams& p : tables) {
    const SensorModel sensor(p, 1.0);
    std::vector<double> ranges = {0.0, p.range, -1.0, std::nextafter(p.range, 2.0 * p.range)};
    for (const double x : p.detection_table_range) {
      const double r = x * (p.range / p.detection_table_range.back());
      ranges.insert(ranges.end(), {r, std::nextafter(r, 0.0), std::nextafter(r, 2.0 * p.range)});
    }
    for (int k = 0; k < 20000; ++k) ranges.push_back(p.range * UniformUnit(rng));
    for (const double r : ranges) {
      ASSERT_EQ(std::bit_cast<std::uint64_t>(sensor.DetectionProbability(r)), std::bit_cast<std::uint64_t>(TableDetection(p, r)))
          << "r = " << r << ", R = " << p.range;
    }
  }
}

// The update skips std::exp where its argument is ≤ −746, taking the library's result to be
// +0 there (sensor_model.cpp): checked on this library, at the edges and on a sweep.
TEST(SensorModel, ExpIsPositiveZeroWhereTheUpdateSkipsIt) {
  std::vector<double> xs = {-746.0, std::nextafter(-746.0, -800.0), -1024.0, std::nextafter(-1024.0, 0.0),
                            std::nextafter(-1024.0, -2000.0), -1e300, -std::numeric_limits<double>::max()};
  for (int k = 0; k <= 100000; ++k) xs.push_back(-746.0 - 400.0 * k / 100000.0);
  for (const double x : xs) ASSERT_EQ(std::bit_cast<std::uint64_t>(std::exp(x)), std::uint64_t{0}) << "x = " << x;
  EXPECT_GT(std::exp(-745.0), 0.0);  // the threshold is not loose by a whole unit
}

// DetectionsAndPsi against DetectionProbability and Likelihood · p_d one particle at a time,
// bit for bit, with particles all around the sensor (bearing factors that underflow to 0 on
// the far side of a measurement, whose range factor DetectionsAndPsi skips), at R's edge and
// beyond it.
TEST(SensorModel, DetectionsAndPsiAreTheSingleCallsBitForBit) {
  const SensorModel sensor(SensorParams{}, 1.0);
  std::mt19937_64 rng(3);
  const Vec2 q(30.2, 29.7);
  std::vector<Vec2> positions;
  for (int k = 0; k < 3000; ++k) positions.push_back(UniformInBox(rng, q - Vec2(7.0, 7.0), q + Vec2(7.0, 7.0)));
  positions.emplace_back(q + Vec2(6.0, 0.0));
  positions.push_back(q);
  const std::vector<Measurement> z = {{3.0, 0.4}, {5.9, -2.9}, {0.1, 3.1}, {std::numeric_limits<double>::infinity(), 1.0}};
  std::vector<double> pd;
  std::vector<double> psi;
  sensor.DetectionsAndPsi(positions, q, z, &pd, &psi);
  ASSERT_EQ(psi.size(), positions.size() * z.size());
  int zeros = 0;
  for (std::size_t k = 0; k < positions.size(); ++k) {
    const double p = sensor.DetectionProbability(positions[k], q);
    ASSERT_EQ(std::bit_cast<std::uint64_t>(pd[k]), std::bit_cast<std::uint64_t>(p));
    for (std::size_t m = 0; m < z.size(); ++m) {
      const double expected = p == 0.0 ? 0.0 : sensor.Likelihood(z[m], sensor.Expect(positions[k], q)) * p;
      ASSERT_EQ(std::bit_cast<std::uint64_t>(psi[k * z.size() + m]), std::bit_cast<std::uint64_t>(expected)) << k << " " << m;
      zeros += p != 0.0 && expected == 0.0 ? 1 : 0;
    }
  }
  EXPECT_GT(zeros, 100);  // the skipped factors were reached
  // Given the squared ranges, the same bits.
  std::vector<double> squared;
  for (const Vec2& x : positions) squared.push_back((x - q).squaredNorm());
  std::vector<double> pd_given;
  std::vector<double> psi_given;
  sensor.DetectionsAndPsi(positions, q, squared, z, &pd_given, &psi_given);
  EXPECT_EQ(pd_given, pd);
  ASSERT_EQ(psi_given.size(), psi.size());
  for (std::size_t k = 0; k < psi.size(); ++k) ASSERT_EQ(std::bit_cast<std::uint64_t>(psi_given[k]), std::bit_cast<std::uint64_t>(psi[k]));
}

TEST(SensorModel, SimulationIsDeterministicAndWithinTheFieldOfView) {
  SensorParams p;
  p.clutter_rate = 2.0;
  const SensorModel sensor(p, 1.0);
  const std::vector<Vec2> targets = {{1, 1}, {3, 2}, {20, 20}, {-2, 4}};
  std::mt19937_64 a(42);
  std::mt19937_64 b(42);
  for (int k = 0; k < 100; ++k) {
    const std::vector<Measurement> za = sensor.Simulate(Vec2(0.5, 0.5), targets, a);
    const std::vector<Measurement> zb = sensor.Simulate(Vec2(0.5, 0.5), targets, b);
    ASSERT_EQ(za.size(), zb.size());
    for (std::size_t i = 0; i < za.size(); ++i) {
      EXPECT_EQ(std::bit_cast<std::uint64_t>(za[i].range), std::bit_cast<std::uint64_t>(zb[i].range));
      EXPECT_EQ(std::bit_cast<std::uint64_t>(za[i].bearing), std::bit_cast<std::uint64_t>(zb[i].bearing));
      EXPECT_LE(za[i].bearing, std::numbers::pi);
      EXPECT_GT(za[i].bearing, -std::numbers::pi);
      EXPECT_LT(za[i].range, 6.5);
    }
  }
}

TEST(SensorModel, DetectionsMatchTheTargets) {
  SensorParams p;
  p.clutter_rate = 0.0;
  p.detection_table_probability.assign(p.detection_table_range.size(), 1.0);
  const SensorModel sensor(p, 1.0);
  std::mt19937_64 rng(1);
  const std::vector<Measurement> z = sensor.Simulate(Vec2(0, 0), std::vector<Vec2>{{3, 4}, {10, 0}}, rng);
  ASSERT_EQ(z.size(), 1u);
  EXPECT_NEAR(z[0].range, 5.0, 0.2);
  EXPECT_NEAR(z[0].bearing, std::atan2(4.0, 3.0), 0.2);
}

TEST(SensorModel, RejectsBadParameters) {
  SensorParams p;
  p.range = 0.0;
  EXPECT_THROW(SensorModel(p, 1.0), std::invalid_argument);
  p = SensorParams{};
  p.detection_table_range = {0.0, 2.0, 1.0};
  p.detection_table_probability = {1.0, 1.0, 1.0};
  EXPECT_THROW(SensorModel(p, 1.0), std::invalid_argument);
  p = SensorParams{};
  p.detection_table_probability.back() = 1.5;
  EXPECT_THROW(SensorModel(p, 1.0), std::invalid_argument);
  p = SensorParams{};
  p.clutter_rate = -0.1;
  EXPECT_THROW(SensorModel(p, 1.0), std::invalid_argument);
  EXPECT_THROW(SensorModel(SensorParams{}, 0.0), std::invalid_argument);
}

TEST(Random, DrawsHaveTheRightMoments) {
  std::mt19937_64 rng(5);
  const int n = 200000;
  double sum = 0.0;
  double sum_squares = 0.0;
  double uniform_sum = 0.0;
  double poisson_sum = 0.0;
  for (int k = 0; k < n; ++k) {
    const double x = StandardNormal(rng);
    sum += x;
    sum_squares += x * x;
    const double u = UniformUnit(rng);
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
    uniform_sum += u;
    poisson_sum += Poisson(rng, 3.5);
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum_squares / n, 1.0, 0.02);
  EXPECT_NEAR(uniform_sum / n, 0.5, 0.005);
  EXPECT_NEAR(poisson_sum / n, 3.5, 0.03);
  double large = 0.0;
  for (int k = 0; k < 200; ++k) large += Poisson(rng, 1000.0);
  EXPECT_NEAR(large / 200, 1000.0, 10.0);
  EXPECT_EQ(Poisson(rng, 0.0), 0);
  EXPECT_THROW((void)Poisson(rng, -1.0), std::invalid_argument);
}

TEST(Random, SequenceIsFixedBySeed) {
  std::mt19937_64 rng(2026);
  // mt19937_64's sequence is standardized, and the draws are ours, so these bits are fixed.
  const double u = UniformUnit(rng);
  std::mt19937_64 again(2026);
  EXPECT_EQ(u, static_cast<double>(again() >> 11) / 9007199254740992.0);
}

}  // namespace
}  // namespace cuvtrack::phd
