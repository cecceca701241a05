#include "core/phd/target_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/phd/exact_sum.h"

namespace cuvtrack::phd {
namespace {

constexpr double kTravelTolerance = 1e-9;

void Require(bool condition, const char* message) {
  if (!condition) throw std::invalid_argument(message);
}

void Validate(const TargetModelParams& p) {
  Require(std::isfinite(p.max_speed) && p.max_speed >= 0.0, "TargetModelParams: max_speed must be finite and >= 0");
  Require(std::isfinite(p.time_step) && p.time_step > 0.0, "TargetModelParams: time_step must be finite and > 0");
  Require(p.survival >= 0.0 && p.survival <= 1.0, "TargetModelParams: survival must lie in [0, 1]");
  Require(std::isfinite(p.birth_rate) && p.birth_rate >= 0.0, "TargetModelParams: birth_rate must be finite and >= 0");
  Require(std::isfinite(p.boundary_width) && p.boundary_width >= 0.0,
          "TargetModelParams: boundary_width must be finite and >= 0");
  Require(std::isfinite(p.gaussian_sigma_fraction) && p.gaussian_sigma_fraction > 0.0,
          "TargetModelParams: gaussian_sigma_fraction must be finite and > 0");
}

// Offsets with ‖o‖ ≤ travel, canonical order, weights normalized (exactly summed).
std::vector<KernelOffset> BuildKernel(const TargetModelParams& p, double h) {
  const double travel = p.motion == MotionKind::kStatic ? 0.0 : p.max_speed * p.time_step;
  const double limit = travel * travel * (1.0 + kTravelTolerance);
  const double reach = std::floor(travel * (1.0 + kTravelTolerance) / h);
  if (reach > 1000.0) throw std::invalid_argument("TargetModelParams: max_speed·time_step exceeds 1000 cells");
  const int radius = static_cast<int>(reach);
  const double sigma = p.gaussian_sigma_fraction * travel;
  std::vector<KernelOffset> kernel;
  ExactSum total;
  for (int dy = -radius; dy <= radius; ++dy) {
    for (int dx = -radius; dx <= radius; ++dx) {
      const double distance_squared = (dx * h) * (dx * h) + (dy * h) * (dy * h);
      if (distance_squared > limit) continue;
      double weight = 1.0;
      if (p.profile == KernelProfile::kTruncatedGaussian && travel > 0.0) {
        weight = std::exp(-distance_squared / (2.0 * sigma * sigma));
      }
      kernel.push_back({dx, dy, weight});
      total.Add(weight);
    }
  }
  const double normalizer = total.Round();
  for (KernelOffset& o : kernel) o.weight /= normalizer;
  return kernel;
}

std::vector<double> BuildBirth(const TargetModelParams& p, const ParticleGrid& grid) {
  std::vector<double> birth(static_cast<std::size_t>(grid.size()), 0.0);
  if (p.birth == BirthKind::kNone || p.birth_rate == 0.0) return birth;
  std::vector<int> ids;
  const Vec2 lo = grid.params().origin;
  const Vec2 hi = lo + Vec2(grid.columns() * grid.resolution(), grid.rows() * grid.resolution());
  for (int id = 0; id < grid.size(); ++id) {
    if (p.birth == BirthKind::kUniform) {
      ids.push_back(id);
      continue;
    }
    const Vec2 x = grid.Position(id);
    const double to_edge = std::min({x.x() - lo.x(), hi.x() - x.x(), x.y() - lo.y(), hi.y() - x.y()});
    if (to_edge <= p.boundary_width) ids.push_back(id);
  }
  if (ids.empty()) throw std::invalid_argument("TargetModelParams: boundary_width selects no particle");
  const double each = p.birth_rate / static_cast<double>(ids.size());
  for (const int id : ids) birth[static_cast<std::size_t>(id)] = each;
  return birth;
}

}  // namespace

TargetModelParams StaticTargetParams() {
  TargetModelParams p;
  p.motion = MotionKind::kStatic;
  p.max_speed = 0.0;
  p.survival = 1.0;
  p.birth = BirthKind::kNone;
  p.birth_rate = 0.0;
  return p;
}

TargetModelParams DynamicTargetParams() { return TargetModelParams{}; }

TargetModel::TargetModel(const TargetModelParams& params, const ParticleGrid& grid)
    : params_(params), grid_(grid) {
  Validate(params);
  kernel_ = BuildKernel(params, grid.resolution());
  for (const KernelOffset& o : kernel_) kernel_radius_ = std::max({kernel_radius_, std::abs(o.dx), std::abs(o.dy)});
  birth_ = BuildBirth(params, grid);
}

double TargetModel::max_travel() const {
  return params_.motion == MotionKind::kStatic ? 0.0 : params_.max_speed * params_.time_step;
}

std::vector<double> TargetModel::Predict(std::span<const double> prior) const {
  if (prior.size() != static_cast<std::size_t>(grid_.size())) {
    throw std::invalid_argument("TargetModel::Predict: prior must have one weight per particle");
  }
  std::vector<double> predicted(prior.size());
  const std::vector<std::pair<int, int>> every_column(static_cast<std::size_t>(grid_.rows()), {0, grid_.columns() - 1});
  PredictRows(0, every_column, GridWindow{0, 0, grid_.columns(), grid_.rows()}, prior, predicted.data());
  return predicted;
}

void TargetModel::PredictRows(int first_row, std::span<const std::pair<int, int>> columns, const GridWindow& window,
                              std::span<const double> prior, double* out) const {
  const auto lookup = [&](int source) { return prior[window.Slot(grid_.Column(source), grid_.Row(source))]; };
  // Slot offsets of the sources i − o in the window.
  thread_local std::vector<std::ptrdiff_t> slot_offsets;
  slot_offsets.clear();
  for (const KernelOffset& o : kernel_) slot_offsets.push_back(-(static_cast<std::ptrdiff_t>(o.dy) * window.width + o.dx));
  const int r = kernel_radius_;
  const std::size_t taps = kernel_.size();
  // Plain pointers and copies: the stores through `out` cannot then alias them.
  const KernelOffset* kernel = kernel_.data();
  const std::ptrdiff_t* offsets = slot_offsets.data();
  const double* birth = birth_.data();
  const double survival = params_.survival;
  for (std::size_t k = 0; k < columns.size(); ++k) {
    const int row = first_row + static_cast<int>(k);
    const auto [first, last] = columns[k];
    // The interior columns [lo, hi] of an interior row by the offsets, the others by PredictAt.
    const bool interior_row = row >= r && row < grid_.rows() - r;
    const int lo = interior_row ? std::max(first, r) : last + 1;
    const int hi = interior_row ? std::min(last, grid_.columns() - 1 - r) : last;
    int column = first;
    for (; column <= last && column < lo; ++column) *out++ = PredictAt(grid_.Id(column, row), lookup);
    for (; column <= hi; ++column) {
      const double* source = prior.data() + window.Slot(column, row);
      double sum = 0.0;
      for (std::size_t t = 0; t < taps; ++t) sum += kernel[t].weight * (survival * source[offsets[t]]);
      *out++ = birth[grid_.Id(column, row)] + sum;
    }
    for (; column <= last; ++column) *out++ = PredictAt(grid_.Id(column, row), lookup);
  }
}

}  // namespace cuvtrack::phd
