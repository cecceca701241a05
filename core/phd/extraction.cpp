#include "core/phd/extraction.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "core/phd/exact_sum.h"

namespace cuvtrack::phd {
namespace {

// Particle ids ordered by weight descending, ties by ascending id.
std::vector<int> ByWeight(std::span<const double> weights) {
  std::vector<int> ids(weights.size());
  std::iota(ids.begin(), ids.end(), 0);
  std::sort(ids.begin(), ids.end(), [&](int a, int b) {
    const double wa = weights[static_cast<std::size_t>(a)];
    const double wb = weights[static_cast<std::size_t>(b)];
    return wa != wb ? wa > wb : a < b;
  });
  return ids;
}

// Absorbs the unsuppressed neighbourhood of `peak` into one estimate and suppresses it.
TargetEstimate Absorb(const ParticleGrid& grid, std::span<const double> weights, int peak, double radius,
                      std::vector<bool>& suppressed) {
  ExactSum mass;
  ExactSum sum_x;
  ExactSum sum_y;
  for (const int id : grid.IdsInDisc(grid.Position(peak), radius)) {
    if (suppressed[static_cast<std::size_t>(id)]) continue;
    suppressed[static_cast<std::size_t>(id)] = true;
    const double w = weights[static_cast<std::size_t>(id)];
    if (!(w > 0.0)) continue;
    const Vec2 x = grid.Position(id);
    mass.Add(w);
    sum_x.Add(w * x.x());
    sum_y.Add(w * x.y());
  }
  const double m = mass.Round();
  return {Vec2(sum_x.Round() / m, sum_y.Round() / m), m};
}

}  // namespace

std::vector<TargetEstimate> ExtractTargets(const ParticleGrid& grid, std::span<const double> weights,
                                           const ExtractionParams& params) {
  if (weights.size() != static_cast<std::size_t>(grid.size())) {
    throw std::invalid_argument("ExtractTargets: weights must hold one weight per particle");
  }
  if (!std::isfinite(params.suppression_radius) || params.suppression_radius < 0.0) {
    throw std::invalid_argument("ExtractionParams: suppression_radius must be finite and >= 0");
  }
  const double expected = ExactTotal(weights);
  const auto count = static_cast<std::size_t>(std::max(0.0, std::round(expected)));
  std::vector<TargetEstimate> estimates;
  std::vector<bool> suppressed(weights.size(), false);
  for (const int id : ByWeight(weights)) {
    if (estimates.size() >= count) break;
    if (suppressed[static_cast<std::size_t>(id)]) continue;
    if (!(weights[static_cast<std::size_t>(id)] > 0.0)) break;
    estimates.push_back(Absorb(grid, weights, id, params.suppression_radius, suppressed));
  }
  return estimates;
}

std::vector<Vec2> ExtractTargetPositions(const ParticleGrid& grid, std::span<const double> weights,
                                         const ExtractionParams& params) {
  std::vector<Vec2> positions;
  for (const TargetEstimate& e : ExtractTargets(grid, weights, params)) positions.push_back(e.position);
  return positions;
}

}  // namespace cuvtrack::phd
