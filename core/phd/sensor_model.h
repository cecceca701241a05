#pragma once
/// @file
/// Sensor models of the PHD update, eqs. (10b)–(10d): detection p_d, likelihood g, clutter c,
/// and measurement simulation.

#include <random>
#include <span>
#include <vector>

#include "core/phd/particle_grid.h"

namespace cuvtrack::phd {

/// A range-bearing measurement z = (r, b): range r in m, bearing b in rad in (−π, π],
/// measured from the world x-axis (robots are holonomic points without a heading; a robot's
/// sensor frame is its position with the world orientation).
struct Measurement {
  /// r in m.
  double range = 0.0;
  /// b in rad, (−π, π].
  double bearing = 0.0;
  friend bool operator==(const Measurement&, const Measurement&) = default;
};

/// Parameters of the isotropic range-bearing sensor.
struct SensorParams {
  /// Sensing range R in m: p_d = 0 beyond it. Default 6 m (paper, Sec. 5.2).
  double range = 6.0;
  /// Range noise σ_r in m. Default 0.02 m (ours, docs/design.md §6).
  double range_sigma = 0.02;
  /// Bearing noise σ_b in rad. Default 2° (ours, docs/design.md §6).
  double bearing_sigma = 2.0 * 3.14159265358979323846 / 180.0;
  /// Expected clutter count λ per scan. Default 0.04 (ours, docs/design.md §6).
  double clutter_rate = 0.04;
  /// Ranges of the p_d table, for a sensor whose range is the last entry; scaled by
  /// R / r_last. Default r = 0, 2.36, 2.5, …, 5.0 m (ours, docs/design.md §6).
  std::vector<double> detection_table_range = {0.0,  2.36, 2.5,  2.75, 3.0,  3.25, 3.5,
                                               3.75, 4.0,  4.25, 4.5,  4.75, 5.0};
  /// p_d at those ranges. Default 0.99, 0.99, 0.9365, …, 0.4682 (ours, docs/design.md §6).
  std::vector<double> detection_table_probability = {0.99,   0.99,   0.9365, 0.8514, 0.7804, 0.7204, 0.6689,
                                                     0.6243, 0.5853, 0.5509, 0.5203, 0.4929, 0.4682};
  /// Add the spread of a target inside a grid cell to the filter's likelihood (see
  /// SensorModel::Likelihood). Default true (ours: with σ_r = 0.02 m on a 1 m grid the raw
  /// likelihood at cell centres is ≈ 0 and the filter would ignore its measurements).
  bool grid_spread_in_likelihood = true;
  /// Extra isotropic variance s² in m² of the target's position relative to the sensor, added
  /// to the spread of the likelihood like the cell's (e.g. the sensor's own localization error,
  /// the scans being applied at the estimated pose). Default 0 (the paper's eq. (10): none).
  double pose_variance = 0.0;
};

/// The isotropic range-bearing sensor at position q.
///
/// - Detection: p_d(x | q) = P(‖x − q‖), P the piecewise-linear interpolation of the table
///   (ranges scaled to R) for ‖x − q‖ ≤ R and 0 beyond (the field of view is the closed disc).
/// - Measurement: z = (‖x − q‖ + σ_r n₁, wrap(atan2(x − q) + σ_b n₂)), n₁, n₂ ~ N(0, 1).
/// - Clutter: Poisson(λ) false alarms per scan, uniform over the field of view in measurement
///   coordinates, (r, b) ∈ [0, R) × [−π, π); their PHD is c(z | q) = λ / (2π R) for r ∈ [0, R]
///   and 0 otherwise.
/// - ψ_{z,q}(x) = g(z | x, q) p_d(x | q), eq. (10d).
class SensorModel {
 public:
  /// `cell_size` h is the grid resolution used for the filter's likelihood spread (ignored when
  /// grid_spread_in_likelihood is false).
  /// @throws std::invalid_argument naming the parameter for R ≤ 0, σ ≤ 0, λ < 0, a table that
  /// is not strictly increasing from 0 with probabilities in [0, 1] and at least two entries,
  /// h ≤ 0, or non-finite values.
  SensorModel(const SensorParams& params, double cell_size);

  /// The parameters.
  [[nodiscard]] const SensorParams& params() const { return params_; }

  /// p_d at range r = ‖x − q‖.
  [[nodiscard]] double DetectionProbability(double range) const;

  /// p_d(x | q).
  [[nodiscard]] double DetectionProbability(const Vec2& x, const Vec2& q) const;

  /// g(z | x, q) = N(r_z − r̂; σ_r′) · N(wrap(b_z − b̂); σ_b′), r̂ = ‖x − q‖, b̂ = atan2(x − q),
  /// N(e; σ) = exp(−e²/(2σ²)) / (σ√(2π)). With the grid spread, σ_r′² = σ_r² + h²/12 + s² and
  /// σ_b′² = σ_b² + min((h²/12 + s²)/r̂², π²/3) (s² = pose_variance, 0 by default): the measurement density of a target uniform in a
  /// cell of side h, matched in its first two moments (h²/12 is the variance of the uniform
  /// cell along any direction, seen under the angle h/r̂); as the sensor comes into the cell the
  /// bearing tends to uniform on the circle, whose variance π²/3 caps the term (docs/findings.md, finding
  /// 33); without the spread σ′ = σ.
  [[nodiscard]] double Likelihood(const Measurement& z, const Vec2& x, const Vec2& q) const;

  /// The parts of g(z | x, q) that do not depend on z: r̂, b̂, σ_r′ and σ_b′.
  struct ExpectedReading {
    double range;
    double bearing;
    double range_sigma;
    double bearing_sigma;
  };

  /// r̂, b̂, σ_r′, σ_b′ of a target at x seen from q, for the Likelihood of every measurement
  /// of a scan from one computation (an atan2 and three square roots per particle, not per pair).
  [[nodiscard]] ExpectedReading Expect(const Vec2& x, const Vec2& q) const;

  /// g(z | x, q) from Expect(x, q): bit for bit Likelihood(z, x, q).
  [[nodiscard]] double Likelihood(const Measurement& z, const ExpectedReading& expected) const;

  /// ψ_{z,q}(x) = g(z | x, q) p_d(x | q), eq. (10d); 0 outside the field of view.
  [[nodiscard]] double Psi(const Measurement& z, const Vec2& x, const Vec2& q) const;

  /// p_d and ψ of the particles at `positions` for the scan `measurements` taken at q, as the
  /// update uses them (phd::ApplyScan and agent::PhdAgent): pd[k] = p_d(x_k | q) and
  /// psi[k · |Z| + z] = pd[k] == 0 ? 0 : Likelihood(z, Expect(x_k, q)) · pd[k], bit for bit the
  /// values of those calls (r̂ = ‖x_k − q‖ computed once for p_d and the reading). Computed in
  /// passes over the particles (ranges, their roots two at a time; p_d; then per particle its
  /// expected reading and terms), so that the work of different particles overlaps; a term's
  /// range factor is not computed where its bearing factor is 0 (g = 0 whatever it is, for a
  /// finite r_z). Replaces *pd and *psi.
  void DetectionsAndPsi(std::span<const Vec2> positions, const Vec2& q, std::span<const Measurement> measurements,
                        std::vector<double>* pd, std::vector<double>* psi) const;

  /// DetectionsAndPsi(positions, q, measurements, pd, psi) given squared_ranges[k] =
  /// (x_k − q).squaredNorm() (as ParticleGrid::IdsInDisc gives them), bit for bit the same.
  void DetectionsAndPsi(std::span<const Vec2> positions, const Vec2& q, std::span<const double> squared_ranges,
                        std::span<const Measurement> measurements, std::vector<double>* pd,
                        std::vector<double>* psi) const;

  /// c(z | q) = λ / (2π R) for 0 ≤ r_z ≤ R, else 0.
  [[nodiscard]] double ClutterDensity(const Measurement& z) const;

  /// One scan from a sensor at the true position q: for every target in order, if
  /// ‖x − q‖ ≤ R and u < p_d, a noisy measurement; then Poisson(λ) clutter points. Draw order:
  /// per target within range one uniform (detection) and, if detected, two normals (range,
  /// bearing); then the clutter count and two uniforms (range, bearing) per clutter point.
  /// Detections come first, in target order, then clutter. Same seed ⇒ bitwise identical scan.
  /// With `detected`, it receives the indices of the detected targets (one per detection, in
  /// scan order; the draws are the same either way).
  [[nodiscard]] std::vector<Measurement> Simulate(const Vec2& q, std::span<const Vec2> targets,
                                                  std::mt19937_64& rng, std::vector<int>* detected = nullptr) const;

 private:
  // σ_r′ = √(σ_r² + h²/12 + s²), the same for every particle.
  [[nodiscard]] double RangeSigma() const;

  // σ_b′ = √(σ_b² + min((h²/12 + s²)/r̂², π²/3)) at r̂ = range (σ_b without the spread).
  [[nodiscard]] double BearingSigma(double range) const;

  // Expect(x, q) from d = x − q and r̂ = ‖d‖.
  [[nodiscard]] ExpectedReading ExpectFrom(const Vec2& d, double range) const;

  // The count of table ranges ≤ range, for 0 ≤ range ≤ R (std::upper_bound's index).
  [[nodiscard]] std::size_t TableIndex(double range) const;

  // DetectionProbability(range), inline in sensor_model.cpp (its loops call it per particle).
  [[nodiscard]] double DetectionAt(double range) const;

  // Fills buckets_ (or leaves it empty when no bucket count up to 4096 works).
  void BuildTableBuckets();

  // Fills segments_ from table_range_ and the probabilities.
  void BuildTableSegments();

  // The terms of DetectionsAndPsi for the particles of *pd with p_d ≠ 0 (*psi zeroed).
  void PsiTerms(std::span<const Vec2> positions, const Vec2& q, std::span<const double> ranges,
                std::span<const Measurement> measurements, const std::vector<double>& pd, std::vector<double>* psi) const;

  // Table segment k (ranges r_k … r_{k+1}): r_k, r_{k+1} − r_k, p_k and p_{k+1} − p_k as
  // DetectionAt's expression rounds them; one past the last (r = R exactly): p_last, rise 0.
  struct TableSegment {
    double start;
    double width;
    double probability;
    double rise;
  };

  // One of B equal parts of [0, R]: the table ranges below all that can fall in it, and the
  // (at most two, padded with +∞) that lie in it, margins included.
  struct TableBucket {
    std::size_t below;
    double first;
    double second;
  };

  SensorParams params_;
  std::vector<double> table_range_;  // scaled to R
  double cell_variance_ = 0.0;       // h²/12 or 0
  std::vector<TableBucket> buckets_;
  std::vector<TableSegment> segments_;
  double bucket_scale_ = 0.0;  // B / R
};

/// b wrapped to (−π, π].
[[nodiscard]] double WrapAngle(double angle);

}  // namespace cuvtrack::phd
