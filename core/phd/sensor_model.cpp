#include "core/phd/sensor_model.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "core/geometry/angles.h"
#include "core/phd/random.h"

namespace cuvtrack::phd {
namespace {

void Require(bool condition, const char* message) {
  if (!condition) throw std::invalid_argument(message);
}

bool Finite(double x) { return std::isfinite(x); }

void Validate(const SensorParams& p, double cell_size) {
  Require(Finite(p.range) && p.range > 0.0, "SensorParams: range must be finite and > 0");
  Require(Finite(p.range_sigma) && p.range_sigma > 0.0, "SensorParams: range_sigma must be finite and > 0");
  Require(Finite(p.bearing_sigma) && p.bearing_sigma > 0.0, "SensorParams: bearing_sigma must be finite and > 0");
  Require(Finite(p.clutter_rate) && p.clutter_rate >= 0.0, "SensorParams: clutter_rate must be finite and >= 0");
  Require(Finite(p.pose_variance) && p.pose_variance >= 0.0, "SensorParams: pose_variance must be finite and >= 0");
  Require(Finite(cell_size) && cell_size > 0.0, "SensorModel: cell_size must be finite and > 0");
  const auto& r = p.detection_table_range;
  const auto& pd = p.detection_table_probability;
  Require(r.size() >= 2 && r.size() == pd.size(),
          "SensorParams: detection_table_range and detection_table_probability need equal sizes >= 2");
  Require(r.front() == 0.0, "SensorParams: detection_table_range must start at 0");
  for (std::size_t k = 0; k < r.size(); ++k) {
    Require(Finite(r[k]) && (k == 0 || r[k] > r[k - 1]), "SensorParams: detection_table_range must increase strictly");
    Require(pd[k] >= 0.0 && pd[k] <= 1.0, "SensorParams: detection_table_probability must lie in [0, 1]");
  }
}

// Below this std::exp returns +0: e^−746 < 2⁻¹⁰⁷⁶ is under half the least subnormal
// 2⁻¹⁰⁷⁴, and glibc's exp (the same library under GCC and Clang) rounds it to +0: for
// x ≤ −1024 by its underflow return, for −1024 < x ≤ −746 by its subnormal case, which
// rounds e^x · 2¹⁰²² (< 2⁻⁵⁴) against 1 before scaling (its test checks the library).
constexpr double kExpZeroBelow = -746.0;

// std::exp(x), bit for bit, without the library call where x ≤ kExpZeroBelow (the subnormal
// and underflow cases, glibc's slowest: a tenth of the bearing terms at the edge of the field
// of view).
double ExpOrZero(double x) { return x <= kExpZeroBelow ? 0.0 : std::exp(x); }

// N(e; σ) = exp(−e²/(2σ²)) / (σ√(2π)), with σ√(2π) given (for a σ shared by many terms).
double Gaussian(double error, double sigma, double normalizer) {
  const double t = error / sigma;
  return ExpOrZero(-0.5 * t * t) / normalizer;
}

double GaussianNormalizer(double sigma) { return sigma * std::sqrt(2.0 * std::numbers::pi); }

double Gaussian(double error, double sigma) { return Gaussian(error, sigma, GaussianNormalizer(sigma)); }

// A bucket count that leaves at most two table ranges in every bucket, searched up to this.
constexpr std::size_t kMaxTableBuckets = 4096;
// Relative margin of a bucket's range interval: ≫ the roundings of b / s and of r · s.
constexpr double kBucketMargin = 1e-9;

// The variance of a bearing uniform on [−π, π).
constexpr double kUniformBearingVariance = std::numbers::pi * std::numbers::pi / 3.0;

}  // namespace

double WrapAngle(double angle) {
  const double two_pi = 2.0 * std::numbers::pi;
  double wrapped = geometry::RemainderTwoPi(angle);  // std::remainder(angle, 2π), in [−π, π]
  if (wrapped <= -std::numbers::pi) wrapped += two_pi;
  return wrapped;
}

SensorModel::SensorModel(const SensorParams& params, double cell_size) : params_(params) {
  Validate(params, cell_size);
  const double scale = params.range / params.detection_table_range.back();
  table_range_.reserve(params.detection_table_range.size());
  for (const double r : params.detection_table_range) table_range_.push_back(r * scale);
  table_range_.back() = params.range;
  if (params.grid_spread_in_likelihood) cell_variance_ = cell_size * cell_size / 12.0;
  BuildTableBuckets();
  BuildTableSegments();
}

void SensorModel::BuildTableSegments() {
  const std::vector<double>& p = params_.detection_table_probability;
  segments_.clear();
  for (std::size_t k = 0; k + 1 < table_range_.size(); ++k) {
    segments_.push_back({table_range_[k], table_range_[k + 1] - table_range_[k], p[k], p[k + 1] - p[k]});
  }
}

// Bucket b = min(⌊fl(r · s)⌋, B − 1), s = B / R, holds every r with b ≤ fl(r · s) < b + 1, so
// b (1 − 2⁻⁵³) / s ≤ r < (b + 1) / s (and r ≤ R in the last): inside [lo, hi] below, whose
// margin exceeds the roundings. The count of table ranges ≤ r is then the count below lo plus
// those of [lo, hi] that are ≤ r, whatever r of the bucket.
void SensorModel::BuildTableBuckets() {
  const double infinity = std::numeric_limits<double>::infinity();
  for (std::size_t count = 64; count <= kMaxTableBuckets; count *= 2) {
    const double scale = static_cast<double>(count) / params_.range;
    if (!std::isfinite(scale)) return;
    std::vector<TableBucket> buckets;
    buckets.reserve(count);
    bool fits = true;
    for (std::size_t b = 0; b < count && fits; ++b) {
      const double lo = static_cast<double>(b) / scale * (1.0 - kBucketMargin);
      const double upper = static_cast<double>(b + 1) / scale * (1.0 + kBucketMargin);
      const double hi = b + 1 == count ? std::max(params_.range, upper) : upper;
      TableBucket bucket{0, infinity, infinity};
      std::size_t inside = 0;
      for (const double t : table_range_) {
        if (t < lo) {
          ++bucket.below;
        } else if (t <= hi) {
          (inside == 0 ? bucket.first : bucket.second) = t;
          ++inside;
        }
      }
      fits = inside <= 2;
      buckets.push_back(bucket);
    }
    if (fits) {
      buckets_ = std::move(buckets);
      bucket_scale_ = scale;
      return;
    }
  }
}

inline std::size_t SensorModel::TableIndex(double range) const {
  if (buckets_.empty()) {
    std::size_t k = 0;
    for (const double r : table_range_) k += r <= range ? 1 : 0;
    return k;
  }
  // One bucket and two comparisons instead of a comparison per table range.
  // 0 ≤ range · B / R ≤ B (1 + ε): a signed conversion, the same value.
  const auto b = std::min(static_cast<std::size_t>(static_cast<std::int64_t>(range * bucket_scale_)), buckets_.size() - 1);
  const TableBucket& bucket = buckets_[b];
  return bucket.below + (bucket.first <= range ? 1 : 0) + (bucket.second <= range ? 1 : 0);
}

inline double SensorModel::DetectionAt(double range) const {
  if (!(range >= 0.0) || range > params_.range) return 0.0;
  // std::upper_bound's index (the table increases strictly).
  const std::size_t k = TableIndex(range);
  if (k == table_range_.size()) return params_.detection_table_probability.back();
  // p₀ + (p₁ − p₀) · ((r − r₀) / (r₁ − r₀)), its differences rounded once, in BuildTableSegments.
  const TableSegment& segment = segments_[k - 1];
  return segment.probability + segment.rise * ((range - segment.start) / segment.width);
}

double SensorModel::DetectionProbability(double range) const { return DetectionAt(range); }

double SensorModel::DetectionProbability(const Vec2& x, const Vec2& q) const {
  return DetectionProbability((x - q).norm());
}

SensorModel::ExpectedReading SensorModel::Expect(const Vec2& x, const Vec2& q) const {
  const Vec2 d = x - q;
  return ExpectFrom(d, d.norm());
}

double SensorModel::RangeSigma() const {
  const double spread = cell_variance_ + params_.pose_variance;
  return std::sqrt(params_.range_sigma * params_.range_sigma + spread);
}

double SensorModel::BearingSigma(double range) const {
  const double spread = cell_variance_ + params_.pose_variance;
  // h²/(12 r̂²) is the bearing variance of a target uniform in the cell while the cell
  // subtends a small angle; as the sensor comes into the cell the bearing becomes uniform
  // on the circle, whose variance π²/3 caps it (finding 33).
  const double tangential = spread > 0.0 ? std::min(spread / (range * range), kUniformBearingVariance) : 0.0;
  return std::sqrt(params_.bearing_sigma * params_.bearing_sigma + tangential);
}

SensorModel::ExpectedReading SensorModel::ExpectFrom(const Vec2& d, double range) const {
  return {range, std::atan2(d.y(), d.x()), RangeSigma(), BearingSigma(range)};
}

double SensorModel::Likelihood(const Measurement& z, const ExpectedReading& expected) const {
  return Gaussian(z.range - expected.range, expected.range_sigma) *
         Gaussian(WrapAngle(z.bearing - expected.bearing), expected.bearing_sigma);
}

double SensorModel::Likelihood(const Measurement& z, const Vec2& x, const Vec2& q) const {
  return Likelihood(z, Expect(x, q));
}

double SensorModel::Psi(const Measurement& z, const Vec2& x, const Vec2& q) const {
  const double pd = DetectionProbability(x, q);
  return pd == 0.0 ? 0.0 : Likelihood(z, x, q) * pd;
}

void SensorModel::DetectionsAndPsi(std::span<const Vec2> positions, const Vec2& q, std::span<const Measurement> measurements,
                                   std::vector<double>* pd, std::vector<double>* psi) const {
  // Per-thread scratch: the update runs this for every scan of every step.
  thread_local std::vector<double> squared;
  squared.resize(positions.size());
  // DetectionProbability(x, q)'s range ‖x − q‖ = √(squaredNorm) (Eigen's norm()).
  for (std::size_t k = 0; k < positions.size(); ++k) squared[k] = (positions[k] - q).squaredNorm();
  DetectionsAndPsi(positions, q, squared, measurements, pd, psi);
}

void SensorModel::DetectionsAndPsi(std::span<const Vec2> positions, const Vec2& q, std::span<const double> squared_ranges,
                                   std::span<const Measurement> measurements, std::vector<double>* pd,
                                   std::vector<double>* psi) const {
  const std::size_t n = positions.size();
  if (squared_ranges.size() != n) throw std::invalid_argument("DetectionsAndPsi: one squared range per position");
  thread_local std::vector<double> ranges;
  ranges.resize(n);
  // The roots two at a time (IEEE square roots, correctly rounded, so the same bits).
  const Eigen::Map<const Eigen::ArrayXd> squares(squared_ranges.data(), static_cast<Eigen::Index>(n));
  Eigen::Map<Eigen::ArrayXd>(ranges.data(), static_cast<Eigen::Index>(n)) = squares.sqrt();
  pd->resize(n);
  for (std::size_t k = 0; k < n; ++k) (*pd)[k] = DetectionAt(ranges[k]);
  psi->assign(n * measurements.size(), 0.0);
  if (!measurements.empty()) PsiTerms(positions, q, ranges, measurements, *pd, psi);
}

void SensorModel::PsiTerms(std::span<const Vec2> positions, const Vec2& q, std::span<const double> ranges,
                           std::span<const Measurement> measurements, const std::vector<double>& pd,
                           std::vector<double>* psi) const {
  const std::size_t nz = measurements.size();
  // The particles seen (p_d ≠ 0), then their bearings in a pass of their own (the atan2 calls
  // independent of each other and of the terms' exp calls, so that they overlap), then σ_b′.
  thread_local std::vector<std::size_t> seen;
  thread_local std::vector<double> bearings;
  thread_local std::vector<double> sigmas;
  seen.clear();
  for (std::size_t k = 0; k < pd.size(); ++k) {
    if (pd[k] != 0.0) seen.push_back(k);
  }
  bearings.resize(seen.size());
  sigmas.resize(seen.size());
  for (std::size_t j = 0; j < seen.size(); ++j) {
    const Vec2 d = positions[seen[j]] - q;
    bearings[j] = std::atan2(d.y(), d.x());  // ExpectFrom's, without σ_r′
  }
  for (std::size_t j = 0; j < seen.size(); ++j) sigmas[j] = BearingSigma(ranges[seen[j]]);
  // ExpectFrom's σ_r′ is the same for every particle: its root and Gaussian normalizer once.
  const double sigma_r = RangeSigma();
  const double normalizer_r = GaussianNormalizer(sigma_r);
  for (std::size_t j = 0; j < seen.size(); ++j) {
    const std::size_t k = seen[j];
    const double p = pd[k];
    const double range = ranges[k];
    const double expected_bearing = bearings[j];
    const double sigma_b = sigmas[j];
    const double normalizer_b = GaussianNormalizer(sigma_b);
    double* out = psi->data() + k * nz;
    for (std::size_t z = 0; z < nz; ++z) {
      const Measurement& m = measurements[z];
      // Likelihood(m, e) · p, its bearing factor first: when that is 0, the range factor
      // (finite for a finite range) cannot change g = 0, so its exp is skipped.
      const double bearing = Gaussian(WrapAngle(m.bearing - expected_bearing), sigma_b, normalizer_b);
      if (bearing == 0.0 && std::isfinite(m.range)) {
        out[z] = 0.0 * p;
        continue;
      }
      out[z] = Gaussian(m.range - range, sigma_r, normalizer_r) * bearing * p;
    }
  }
}

double SensorModel::ClutterDensity(const Measurement& z) const {
  if (!(z.range >= 0.0 && z.range <= params_.range)) return 0.0;
  return params_.clutter_rate / (2.0 * std::numbers::pi * params_.range);
}

std::vector<Measurement> SensorModel::Simulate(const Vec2& q, std::span<const Vec2> targets,
                                               std::mt19937_64& rng, std::vector<int>* detected) const {
  std::vector<Measurement> scan;
  if (detected != nullptr) detected->clear();
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const Vec2 d = targets[i] - q;
    const double range = d.norm();
    if (range > params_.range) continue;
    if (!(UniformUnit(rng) < DetectionProbability(range))) continue;
    const double noisy_range = range + params_.range_sigma * StandardNormal(rng);
    const double noisy_bearing = std::atan2(d.y(), d.x()) + params_.bearing_sigma * StandardNormal(rng);
    scan.push_back({noisy_range, WrapAngle(noisy_bearing)});
    if (detected != nullptr) detected->push_back(static_cast<int>(i));
  }
  const int clutter = Poisson(rng, params_.clutter_rate);
  for (int k = 0; k < clutter; ++k) {
    const double range = UniformReal(rng, 0.0, params_.range);
    const double bearing = UniformReal(rng, -std::numbers::pi, std::numbers::pi);
    scan.push_back({range, WrapAngle(bearing)});
  }
  return scan;
}

}  // namespace cuvtrack::phd
