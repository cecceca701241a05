#include "core/control/robot_decision.h"

#include <cmath>
#include <numbers>

#include "core/geometry/convex_polygon.h"

namespace cuvtrack::control {

using geometry::Polygon;
using geometry::Vec2;

std::optional<Vec2> GaussianMixtureCentroid(const Polygon& polygon, std::span<const Vec2> means, double sigma,
                                            double cutoff_sigmas) {
  if (polygon.size() < 3) return std::nullopt;
  const double cutoff = cutoff_sigmas * sigma;
  double mass = 0.0;
  Vec2 moment = Vec2::Zero();
  for (const Vec2& m : means) {
    const bool inside = geometry::Contains(polygon, m);
    if (inside && geometry::Depth(polygon, m) >= cutoff) {
      mass += 1.0;
      moment += m;
      continue;
    }
    if (!inside && (geometry::ClosestPoint(polygon, m) - m).norm() >= cutoff) continue;
    const Polygon box = {m + Vec2(-cutoff, -cutoff), m + Vec2(cutoff, -cutoff), m + Vec2(cutoff, cutoff), m + Vec2(-cutoff, cutoff)};
    const Polygon piece = geometry::Intersect(polygon, box);
    if (piece.size() < 3) continue;
    const auto gaussian = [&](const Vec2& x) {
      return std::exp(-(x - m).squaredNorm() / (2.0 * sigma * sigma)) / (2.0 * std::numbers::pi * sigma * sigma);
    };
    const geometry::DensityMoments piece_moments = geometry::IntegrateDensity(piece, gaussian, 1);
    mass += piece_moments.mass;
    moment += piece_moments.moment;
  }
  if (!(mass > 0.0)) return std::nullopt;
  return Vec2(moment / mass);
}

Vec2 ChooseTarget(const Polygon& owned_cell, const std::optional<Vec2>& goal, const std::optional<Vec2>& weighted_centroid) {
  if (goal) return *goal;
  if (weighted_centroid) return *weighted_centroid;
  return geometry::Centroid(owned_cell);
}

MotionCommand DecideMotion(CellMethod method, const Vec2& estimate, const Polygon& voronoi_cell,
                           const std::optional<Polygon>& car, const Vec2& target, const MotionParams& params) {
  if (method == CellMethod::kBaseline) return PlanBaselineMotion(estimate, target, params);
  if (car) return PlanCoverageMotion(estimate, car, target, params);
  return PlanRecoveryMotion(estimate, voronoi_cell, params);
}

}  // namespace cuvtrack::control
