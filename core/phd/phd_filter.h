#pragma once
/// @file
/// The centralized particle PHD filter, eqs. (10a)–(10d): the oracle for the distributed one.

#include <span>
#include <utility>
#include <vector>

#include "core/phd/exact_sum.h"
#include "core/phd/particle_grid.h"
#include "core/phd/sensor_model.h"
#include "core/phd/target_model.h"

namespace cuvtrack::phd {

/// All parameters of the filter. Each default is marked paper (Sec. 5.2) or ours
/// (docs/design.md §6) at its declaration.
struct PhdParams {
  /// Grid: 60 m × 60 m, 1 m (paper).
  GridParams grid;
  /// Initial weight per particle w_j: 2.7e-4 (paper; 3600 · 2.7e-4 ≈ 0.97 expected targets).
  double initial_weight = 2.7e-4;
  /// Target models (defaults: dynamic targets, v_max = 1 m/s paper, Δt = 1 s, rest ours).
  TargetModelParams target;
  /// Sensor model (defaults: R = 6 m paper, noise, clutter and p_d table ours).
  SensorParams sensor;
};

/// One robot's scan: its id, the position q the filter uses (its estimate q̂), and Z_r.
struct SensorScan {
  /// The robot's id: the update order key (ascending).
  int robot_id = 0;
  /// Sensor position q used by the filter (the robot's estimate q̂).
  Vec2 position = Vec2::Zero();
  /// Z_r, in the order the robot reports them.
  std::vector<Measurement> measurements;
};

/// Per-measurement partial normalizers of one scan over a set of particles:
///   S_z = Σ_{j ∈ ids} fl(ψ_{z,q}(x_j) · w_j),
/// each product rounded to double and then summed exactly. Partial sums over disjoint id sets
/// merge with ExactSum::Add into the same total as one sum over their union.
/// @throws std::invalid_argument ("ids") for an id outside the weights.
[[nodiscard]] std::vector<ExactSum> PartialNormalizers(const ParticleGrid& grid, const SensorModel& sensor,
                                                       const SensorScan& scan, std::span<const int> ids,
                                                       std::span<const double> weights);

/// η_z = fl(c(z | q) + S_z), eq. (10c): the clutter density added to the exact sum S_z, then
/// rounded once. @throws std::invalid_argument ("sums") if there is not one sum per measurement.
[[nodiscard]] std::vector<double> Normalizers(const SensorModel& sensor, const SensorScan& scan,
                                              std::span<const ExactSum> sums);

/// The updated weight of one particle at x, eq. (10b):
///   w⁺ = (1 − p_d(x | q)) w + Σ_z ψ_{z,q}(x) w / η_z,
/// the sum over the measurements in scan order, skipping measurements with η_z = 0 (only when
/// c(z) = 0 and no particle explains z: such a z carries no information). The arithmetic is
/// fixed, so any robot updating this particle with the same η gets the same bits.
/// @throws std::invalid_argument ("normalizers") if there is not one η per measurement.
[[nodiscard]] double UpdatedWeight(const SensorModel& sensor, const SensorScan& scan,
                                   std::span<const double> normalizers, const Vec2& x, double weight);

/// The same update from precomputed p_d = p_d(x | q) and ψ_z = ψ_{z,q}(x) (one per
/// measurement): w⁺ = (1 − p_d) w + Σ_z ψ_z w / η_z, identical arithmetic to UpdatedWeight.
/// Precondition: psi and normalizers have one entry per measurement.
[[nodiscard]] double UpdatedWeightFromPsi(double detection_probability, std::span<const double> psi,
                                          std::span<const double> normalizers, double weight);

/// The particles a scan can change: the closed disc of radius R around q (IdsInDisc); outside
/// it p_d = 0 and (10b) leaves w unchanged.
[[nodiscard]] std::vector<int> FieldOfViewIds(const ParticleGrid& grid, const SensorModel& sensor,
                                              const SensorScan& scan);

/// FieldOfViewIds(grid, sensor, scan), with the particles' positions in *positions (replaced),
/// bit for bit ParticleGrid::Position of each.
[[nodiscard]] std::vector<int> FieldOfViewIds(const ParticleGrid& grid, const SensorModel& sensor, const SensorScan& scan,
                                              std::vector<Vec2>* positions);

/// FieldOfViewIds(grid, sensor, scan, positions), into *ids (replaced; its capacity reused).
void FieldOfViewIds(const ParticleGrid& grid, const SensorModel& sensor, const SensorScan& scan, std::vector<int>* ids,
                    std::vector<Vec2>* positions);

/// The particles of FieldOfViewIds(grid, sensor, scan, ids, positions) that `window` holds.
void FieldOfViewIds(const ParticleGrid& grid, const SensorModel& sensor, const SensorScan& scan, const GridWindow& window,
                    std::vector<int>* ids, std::vector<Vec2>* positions);

/// Applies one scan's update (10b)–(10d) to all particles.
/// @throws std::invalid_argument ("weights") if the size is not the grid's.
void ApplyScan(const ParticleGrid& grid, const SensorModel& sensor, const SensorScan& scan,
               std::span<double> weights);

/// E[N] = fl(Σ_j w_j), summed exactly (order-independent).
[[nodiscard]] double ExpectedCount(std::span<const double> weights);

/// The centralized PHD filter on the particle grid. Weights w_j = v(x_j) h² (mass per cell).
///
/// Predict(): (10a) by TargetModel::Predict. Update(scans): the multi-sensor update as a
/// sequence of single-sensor updates (10b)–(10d), one robot at a time in ascending robot id
/// (Sec. 4.4), each scan's normalizers computed on the weights left by the previous robot.
class PhdFilter {
 public:
  /// Every particle starts at `initial_weight`.
  /// @throws std::invalid_argument naming the parameter for invalid grid, target or sensor
  /// parameters or an initial weight that is negative or not finite.
  explicit PhdFilter(const PhdParams& params);

  /// The parameters.
  [[nodiscard]] const PhdParams& params() const { return params_; }
  /// The grid.
  [[nodiscard]] const ParticleGrid& grid() const { return grid_; }
  /// The target models.
  [[nodiscard]] const TargetModel& target_model() const { return target_; }
  /// The sensor model.
  [[nodiscard]] const SensorModel& sensor_model() const { return sensor_; }
  /// Weights w_j by particle id.
  [[nodiscard]] std::span<const double> weights() const { return weights_; }

  /// Replaces the weights. @throws std::invalid_argument ("weights") for a wrong size.
  void set_weights(std::vector<double> weights);

  /// v̄ = b + ∫ f p_s v, eq. (10a).
  void Predict();

  /// Applies the scans in ascending robot id, whatever their order in `scans`.
  /// @throws std::invalid_argument ("scans") if two scans share a robot id.
  void Update(std::span<const SensorScan> scans);

  /// Predict() then Update(scans).
  void Step(std::span<const SensorScan> scans);

  /// E[N] = fl(Σ_j w_j), exact sum.
  [[nodiscard]] double ExpectedCount() const { return phd::ExpectedCount(weights_); }

 private:
  PhdParams params_;
  ParticleGrid grid_;
  TargetModel target_;
  SensorModel sensor_;
  std::vector<double> weights_;
  // Predict's output buffer and its rows' column ranges, kept from step to step.
  std::vector<double> predicted_;
  std::vector<std::pair<int, int>> every_column_;
};

}  // namespace cuvtrack::phd
