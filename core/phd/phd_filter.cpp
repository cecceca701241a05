#include "core/phd/phd_filter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cuvtrack::phd {

std::vector<ExactSum> PartialNormalizers(const ParticleGrid& grid, const SensorModel& sensor, const SensorScan& scan,
                                         std::span<const int> ids, std::span<const double> weights) {
  std::vector<ExactSum> sums(scan.measurements.size());
  for (const int id : ids) {
    if (id < 0 || static_cast<std::size_t>(id) >= weights.size() || id >= grid.size()) {
      throw std::invalid_argument("PartialNormalizers: ids must index the weights");
    }
    const Vec2 x = grid.Position(id);
    const double w = weights[static_cast<std::size_t>(id)];
    for (std::size_t k = 0; k < scan.measurements.size(); ++k) {
      sums[k].Add(sensor.Psi(scan.measurements[k], x, scan.position) * w);
    }
  }
  return sums;
}

std::vector<double> Normalizers(const SensorModel& sensor, const SensorScan& scan, std::span<const ExactSum> sums) {
  if (sums.size() != scan.measurements.size()) {
    throw std::invalid_argument("Normalizers: sums must hold one sum per measurement");
  }
  std::vector<double> eta;
  eta.reserve(sums.size());
  for (std::size_t k = 0; k < sums.size(); ++k) {
    ExactSum total = sums[k];
    total.Add(sensor.ClutterDensity(scan.measurements[k]));
    eta.push_back(total.Round());
  }
  return eta;
}

double UpdatedWeight(const SensorModel& sensor, const SensorScan& scan, std::span<const double> normalizers,
                     const Vec2& x, double weight) {
  if (normalizers.size() != scan.measurements.size()) {
    throw std::invalid_argument("UpdatedWeight: normalizers must hold one eta per measurement");
  }
  const double pd = sensor.DetectionProbability(x, scan.position);
  if (pd == 0.0) return weight;
  std::vector<double> psi;
  psi.reserve(normalizers.size());
  for (const Measurement& z : scan.measurements) psi.push_back(sensor.Psi(z, x, scan.position));
  return UpdatedWeightFromPsi(pd, psi, normalizers, weight);
}

double UpdatedWeightFromPsi(double detection_probability, std::span<const double> psi,
                            std::span<const double> normalizers, double weight) {
  if (detection_probability == 0.0) return weight;
  double updated = (1.0 - detection_probability) * weight;
  for (std::size_t k = 0; k < normalizers.size(); ++k) {
    if (normalizers[k] == 0.0) continue;
    updated += psi[k] * weight / normalizers[k];
  }
  return updated;
}

std::vector<int> FieldOfViewIds(const ParticleGrid& grid, const SensorModel& sensor, const SensorScan& scan) {
  return grid.IdsInDisc(scan.position, sensor.params().range);
}

std::vector<int> FieldOfViewIds(const ParticleGrid& grid, const SensorModel& sensor, const SensorScan& scan,
                                std::vector<Vec2>* positions) {
  return grid.IdsInDisc(scan.position, sensor.params().range, positions);
}

void FieldOfViewIds(const ParticleGrid& grid, const SensorModel& sensor, const SensorScan& scan, std::vector<int>* ids,
                    std::vector<Vec2>* positions) {
  FieldOfViewIds(grid, sensor, scan, grid.Window(), ids, positions);
}

void FieldOfViewIds(const ParticleGrid& grid, const SensorModel& sensor, const SensorScan& scan, const GridWindow& window,
                    std::vector<int>* ids, std::vector<Vec2>* positions) {
  grid.IdsInDisc(scan.position, sensor.params().range, window, ids, positions);
}

void ApplyScan(const ParticleGrid& grid, const SensorModel& sensor, const SensorScan& scan, std::span<double> weights) {
  if (weights.size() != static_cast<std::size_t>(grid.size())) {
    throw std::invalid_argument("ApplyScan: weights must hold one weight per particle");
  }
  // Per-thread scratch, its capacity reused from scan to scan (the update runs for every scan
  // of every step).
  thread_local std::vector<int> ids;
  thread_local std::vector<Vec2> positions;
  thread_local std::vector<double> pd;
  thread_local std::vector<double> psi;
  thread_local std::vector<ExactSum> sums;
  thread_local std::vector<double> squared_ranges;
  // FieldOfViewIds's particles, with their squared distances from the same pass.
  grid.IdsInDisc(scan.position, sensor.params().range, grid.Window(), &ids, &positions, &squared_ranges);
  const std::size_t measurements = scan.measurements.size();
  // p_d and ψ once per (particle, measurement), for both the normalizers and the update, as
  // the call agent::PhdAgent makes gives them.
  sensor.DetectionsAndPsi(positions, scan.position, squared_ranges, scan.measurements, &pd, &psi);
  sums.assign(measurements, ExactSum());
  // Plain pointers: the buffers' addresses stay in registers across the out-of-line Add.
  const int* id = ids.data();
  const std::size_t count = ids.size();
  if (measurements > 0) {
    const double* terms = psi.data();
    ExactSum* sum = sums.data();
    for (std::size_t k = 0; k < count; ++k) {
      const double w = weights[static_cast<std::size_t>(id[k])];
      for (std::size_t z = 0; z < measurements; ++z) sum[z].Add(terms[k * measurements + z] * w);
    }
  }
  const std::vector<double> eta = Normalizers(sensor, scan, sums);
  const std::span<const double> all_psi(psi);
  for (std::size_t k = 0; k < count; ++k) {
    auto& w = weights[static_cast<std::size_t>(id[k])];
    w = UpdatedWeightFromPsi(pd[k], all_psi.subspan(k * measurements, measurements), eta, w);
  }
}

double ExpectedCount(std::span<const double> weights) { return ExactTotal(weights); }

PhdFilter::PhdFilter(const PhdParams& params)
    : params_(params),
      grid_(params.grid),
      target_(params.target, grid_),
      sensor_(params.sensor, grid_.resolution()) {
  if (!std::isfinite(params.initial_weight) || params.initial_weight < 0.0) {
    throw std::invalid_argument("PhdParams: initial_weight must be finite and >= 0");
  }
  weights_.assign(static_cast<std::size_t>(grid_.size()), params.initial_weight);
}

void PhdFilter::set_weights(std::vector<double> weights) {
  if (weights.size() != static_cast<std::size_t>(grid_.size())) {
    throw std::invalid_argument("PhdFilter::set_weights: weights must hold one weight per particle");
  }
  weights_ = std::move(weights);
}

void PhdFilter::Predict() {
  // TargetModel::Predict's rows (every column of every row), into a buffer kept from step to
  // step instead of a new zeroed vector: PredictRows writes every particle.
  predicted_.resize(weights_.size());
  every_column_.assign(static_cast<std::size_t>(grid_.rows()), {0, grid_.columns() - 1});
  target_.PredictRows(0, every_column_, grid_.Window(), weights_, predicted_.data());
  weights_.swap(predicted_);
}

void PhdFilter::Update(std::span<const SensorScan> scans) {
  std::vector<const SensorScan*> order;
  order.reserve(scans.size());
  for (const SensorScan& scan : scans) order.push_back(&scan);
  std::sort(order.begin(), order.end(), [](const SensorScan* a, const SensorScan* b) { return a->robot_id < b->robot_id; });
  for (std::size_t k = 1; k < order.size(); ++k) {
    if (order[k - 1]->robot_id == order[k]->robot_id) {
      throw std::invalid_argument("PhdFilter::Update: scans must have distinct robot ids");
    }
  }
  for (const SensorScan* scan : order) ApplyScan(grid_, sensor_, *scan, weights_);
}

void PhdFilter::Step(std::span<const SensorScan> scans) {
  Predict();
  Update(scans);
}

}  // namespace cuvtrack::phd
