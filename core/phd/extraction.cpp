#include "core/phd/extraction.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "core/phd/exact_sum.h"

namespace cuvtrack::phd {
namespace {

// Particle ids by weight descending, ties by ascending id, as a heap popped one at a time:
// extraction stops after a few peaks, so sorting the whole grid (every step, for OSPA) was
// most of its cost. The order is total, so the pops come out as a full sort would give them.
class ByWeight {
 public:
  explicit ByWeight(std::span<const double> weights) : weights_(weights) {
    ids_.reserve(weights.size());
    for (std::size_t k = 0; k < weights.size(); ++k)
      if (weights[k] > 0.0) ids_.push_back(static_cast<int>(k));
    std::make_heap(ids_.begin(), ids_.end(), Lighter{weights_});
  }

  /// The heaviest id not yet popped, or -1 when no positive weight is left.
  int Pop() {
    if (ids_.empty()) return -1;
    std::pop_heap(ids_.begin(), ids_.end(), Lighter{weights_});
    const int id = ids_.back();
    ids_.pop_back();
    return id;
  }

 private:
  // a ranks below b: lighter, or as heavy with a larger id.
  struct Lighter {
    std::span<const double> weights;
    bool operator()(int a, int b) const {
      const double wa = weights[static_cast<std::size_t>(a)];
      const double wb = weights[static_cast<std::size_t>(b)];
      return wa != wb ? wa < wb : a > b;
    }
  };

  std::span<const double> weights_;
  std::vector<int> ids_;
};

// Σ w, Σ w x, Σ w y over the particles added (positive weights only), summed exactly.
class WeightedMean {
 public:
  void Add(double w, const Vec2& x) {
    if (!(w > 0.0)) return;
    mass_.Add(w);
    sum_x_.Add(w * x.x());
    sum_y_.Add(w * x.y());
  }
  [[nodiscard]] TargetEstimate Estimate() const {
    const double m = mass_.Round();
    return {Vec2(sum_x_.Round() / m, sum_y_.Round() / m), m};
  }

 private:
  ExactSum mass_;
  ExactSum sum_x_;
  ExactSum sum_y_;
};

// Absorbs the unsuppressed neighbourhood of `peak` into one estimate and suppresses it.
TargetEstimate Absorb(const ParticleGrid& grid, std::span<const double> weights, int peak, double radius,
                      std::vector<bool>& suppressed) {
  WeightedMean mean;
  for (const int id : grid.IdsInDisc(grid.Position(peak), radius)) {
    if (suppressed[static_cast<std::size_t>(id)]) continue;
    suppressed[static_cast<std::size_t>(id)] = true;
    mean.Add(weights[static_cast<std::size_t>(id)], grid.Position(id));
  }
  return mean.Estimate();
}

std::vector<TargetEstimate> RoundedMass(const ParticleGrid& grid, std::span<const double> weights,
                                        const ExtractionParams& params) {
  const double expected = ExactTotal(weights);
  const auto count = static_cast<std::size_t>(std::max(0.0, std::round(expected)));
  std::vector<TargetEstimate> estimates;
  std::vector<bool> suppressed(weights.size(), false);
  ByWeight heaviest(weights);
  while (estimates.size() < count) {
    const int id = heaviest.Pop();
    if (id < 0) break;
    if (suppressed[static_cast<std::size_t>(id)]) continue;
    estimates.push_back(Absorb(grid, weights, id, params.suppression_radius, suppressed));
  }
  return estimates;
}

// The window of half-width k around `id`, clipped to the grid: column and row ranges.
struct Window {
  int column_lo, column_hi, row_lo, row_hi;
  [[nodiscard]] int cells() const { return (column_hi - column_lo + 1) * (row_hi - row_lo + 1); }
};

Window WindowAround(const ParticleGrid& grid, int id, int k) {
  const int c = grid.Column(id);
  const int r = grid.Row(id);
  return {std::max(0, c - k), std::min(grid.columns() - 1, c + k), std::max(0, r - k), std::min(grid.rows() - 1, r + k)};
}

// True when no other particle of the window outranks `id`: a heavier one, or an equal one
// with a lower id (so exactly one particle of a plateau can be its peak).
bool IsWindowMaximum(const ParticleGrid& grid, std::span<const double> weights, int id, const Window& window) {
  const double w = weights[static_cast<std::size_t>(id)];
  for (int row = window.row_lo; row <= window.row_hi; ++row) {
    for (int column = window.column_lo; column <= window.column_hi; ++column) {
      const int j = grid.Id(column, row);
      const double v = weights[static_cast<std::size_t>(j)];
      if (v > w || (v == w && j < id)) return false;
    }
  }
  return true;
}

TargetEstimate WindowEstimate(const ParticleGrid& grid, std::span<const double> weights, const Window& window) {
  WeightedMean mean;
  for (int row = window.row_lo; row <= window.row_hi; ++row) {
    for (int column = window.column_lo; column <= window.column_hi; ++column) {
      const int j = grid.Id(column, row);
      mean.Add(weights[static_cast<std::size_t>(j)], grid.Position(j));
    }
  }
  return mean.Estimate();
}

// The vertex offset, in cells, of the parabola through ln w at the cells (column, row) − step,
// (column, row) and + step; nullopt when a cell is off the grid or empty, or the three do not
// curve downwards. |offset| ≤ ½ when the middle cell is the heaviest.
std::optional<double> LogQuadraticOffset(const ParticleGrid& grid, std::span<const double> weights, int column, int row,
                                         int step_column, int step_row) {
  const int c_lo = column - step_column, r_lo = row - step_row, c_hi = column + step_column, r_hi = row + step_row;
  if (!grid.InGrid(c_lo, r_lo) || !grid.InGrid(c_hi, r_hi)) return std::nullopt;
  const double lo = weights[static_cast<std::size_t>(grid.Id(c_lo, r_lo))];
  const double mid = weights[static_cast<std::size_t>(grid.Id(column, row))];
  const double hi = weights[static_cast<std::size_t>(grid.Id(c_hi, r_hi))];
  if (!(lo > 0.0) || !(mid > 0.0) || !(hi > 0.0)) return std::nullopt;
  const double l_lo = std::log(lo), l_mid = std::log(mid), l_hi = std::log(hi);
  const double curvature = l_lo - 2.0 * l_mid + l_hi;
  if (!(curvature < 0.0)) return std::nullopt;
  return std::clamp((l_lo - l_hi) / (2.0 * curvature), -0.5, 0.5);
}

// The peak's sub-cell position (PeakPosition::kLogQuadratic), each axis falling back to the
// window mean's coordinate.
Vec2 LogQuadraticPosition(const ParticleGrid& grid, std::span<const double> weights, int id, const Vec2& window_mean) {
  const int c = grid.Column(id), r = grid.Row(id);
  const Vec2 centre = grid.Position(id);
  const double h = grid.resolution();
  const std::optional<double> dx = LogQuadraticOffset(grid, weights, c, r, 1, 0);
  const std::optional<double> dy = LogQuadraticOffset(grid, weights, c, r, 0, 1);
  return {dx ? centre.x() + h * *dx : window_mean.x(), dy ? centre.y() + h * *dy : window_mean.y()};
}

// The cells whose window of half-width k holds one of `previous` (a previous estimate's cell
// within k columns and k rows), as one flag per particle; empty when nothing is held.
std::vector<char> HeldCells(const ParticleGrid& grid, std::span<const Vec2> previous, int k) {
  std::vector<char> held;
  if (previous.empty()) return held;
  held.assign(static_cast<std::size_t>(grid.size()), 0);
  for (const Vec2& x : previous) {
    const std::optional<int> cell = grid.Locate(x);
    if (!cell) continue;
    const Window around = WindowAround(grid, *cell, k);
    for (int row = around.row_lo; row <= around.row_hi; ++row) {
      for (int column = around.column_lo; column <= around.column_hi; ++column) held[static_cast<std::size_t>(grid.Id(column, row))] = 1;
    }
  }
  return held;
}

// The peak test's threshold at `id`: the hold threshold where a previous estimate is held,
// else the window-mass or cell-weight threshold.
double ThresholdAt(const ExtractionParams& params, const std::vector<char>& held, int id) {
  if (params.hold_threshold && !held.empty() && held[static_cast<std::size_t>(id)] != 0) return *params.hold_threshold;
  return params.cell_weight_threshold.value_or(params.window_mass_threshold);
}

std::vector<TargetEstimate> LocalMaxima(const ParticleGrid& grid, std::span<const double> weights, const ExtractionParams& params,
                                        std::span<const Vec2> previous) {
  const std::vector<char> held = params.hold_threshold ? HeldCells(grid, previous, params.window_half_width) : std::vector<char>{};
  const bool on_cell = params.cell_weight_threshold.has_value();
  std::vector<TargetEstimate> estimates;
  for (int id = 0; id < grid.size(); ++id) {
    const double w = weights[static_cast<std::size_t>(id)];
    if (!(w > 0.0)) continue;
    const double threshold = ThresholdAt(params, held, id);
    if (on_cell && w < threshold) continue;
    const Window window = WindowAround(grid, id, params.window_half_width);
    // A window maximum's window holds at most cells · w_p, and rounding is monotone, so
    // fl(cells · w_p) < threshold rules the particle out exactly, without summing.
    if (!on_cell && static_cast<double>(window.cells()) * w < threshold) continue;
    if (!IsWindowMaximum(grid, weights, id, window)) continue;
    TargetEstimate e = WindowEstimate(grid, weights, window);
    if (!on_cell && e.mass < threshold) continue;
    if (params.position == PeakPosition::kLogQuadratic) e.position = LogQuadraticPosition(grid, weights, id, e.position);
    const double n = params.targets_per_peak == TargetsPerPeak::kRoundedMass
                         ? std::max(1.0, std::round(WindowEstimate(grid, weights, WindowAround(grid, id, 1)).mass))
                         : 1.0;
    for (double k = 0.0; k < n; k += 1.0) estimates.push_back({e.position, e.mass / n});
  }
  return estimates;
}

void CheckThreshold(const std::optional<double>& threshold, const char* name) {
  if (threshold && (!std::isfinite(*threshold) || !(*threshold > 0.0))) {
    throw std::invalid_argument(std::string("ExtractionParams: ") + name + " must be finite and > 0");
  }
}

}  // namespace

std::string_view ExtractionMethodName(ExtractionMethod method) {
  return method == ExtractionMethod::kLocalMaxima ? "local_maxima" : "rounded_mass";
}

std::vector<TargetEstimate> ExtractTargets(const ParticleGrid& grid, std::span<const double> weights,
                                           const ExtractionParams& params, std::span<const Vec2> previous) {
  if (weights.size() != static_cast<std::size_t>(grid.size())) {
    throw std::invalid_argument("ExtractTargets: weights must hold one weight per particle");
  }
  if (!std::isfinite(params.suppression_radius) || params.suppression_radius < 0.0) {
    throw std::invalid_argument("ExtractionParams: suppression_radius must be finite and >= 0");
  }
  if (params.window_half_width < 0) throw std::invalid_argument("ExtractionParams: window_half_width must be >= 0");
  CheckThreshold(params.window_mass_threshold, "window_mass_threshold");
  CheckThreshold(params.cell_weight_threshold, "cell_weight_threshold");
  CheckThreshold(params.hold_threshold, "hold_threshold");
  return params.method == ExtractionMethod::kLocalMaxima ? LocalMaxima(grid, weights, params, previous)
                                                         : RoundedMass(grid, weights, params);
}

std::vector<Vec2> ExtractTargetPositions(const ParticleGrid& grid, std::span<const double> weights,
                                         const ExtractionParams& params, std::span<const Vec2> previous) {
  std::vector<Vec2> positions;
  for (const TargetEstimate& e : ExtractTargets(grid, weights, params, previous)) positions.push_back(e.position);
  return positions;
}

}  // namespace cuvtrack::phd
