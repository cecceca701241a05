#include "core/metrics/coverage.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <vector>

#include "core/geometry/convex_polygon.h"

namespace cuvtrack::metrics {
namespace {

using geometry::Cross;
using geometry::Vec2;

constexpr double kTwoPi = 2.0 * std::numbers::pi;

using Interval = std::pair<double, double>;

void ValidateRadius(double radius) {
  if (!std::isfinite(radius) || radius < 0.0) throw std::invalid_argument("coverage: radius must be finite and >= 0");
}

void ValidatePoints(std::span<const Vec2> points, const char* name) {
  for (const Vec2& p : points) {
    if (!p.allFinite()) throw std::invalid_argument(std::string("coverage: ") + name + " must be finite");
  }
}

// Sorts and merges intervals in place; returns the total length of their union.
double MergeIntervals(std::vector<Interval>& intervals) {
  std::sort(intervals.begin(), intervals.end());
  std::vector<Interval> merged;
  for (const Interval& interval : intervals) {
    if (!merged.empty() && interval.first <= merged.back().second) {
      merged.back().second = std::max(merged.back().second, interval.second);
    } else {
      merged.push_back(interval);
    }
  }
  intervals = std::move(merged);
  double length = 0.0;
  for (const auto& [lo, hi] : intervals) length += hi - lo;
  return length;
}

// Adds the angles within `half_width` of `centre` to `excluded`, as sub-intervals of [0, 2π).
// Returns false when they cover the whole circle.
bool ExcludeAngles(double centre, double half_width, std::vector<Interval>& excluded) {
  if (half_width >= std::numbers::pi) return false;
  double lo = centre - half_width;
  const double shift = kTwoPi * std::floor(lo / kTwoPi);
  lo -= shift;
  const double hi = centre + half_width - shift;
  if (hi > kTwoPi) {
    excluded.emplace_back(lo, kTwoPi);
    excluded.emplace_back(0.0, hi - kTwoPi);
  } else {
    excluded.emplace_back(lo, hi);
  }
  return true;
}

// ½ ∫_{θ₀}^{θ₁} (x dy − y dx) along μ + r(cos θ, sin θ).
double ArcTerm(const Vec2& mu, double r, double theta0, double theta1) {
  return 0.5 * (r * mu.x() * (std::sin(theta1) - std::sin(theta0)) - r * mu.y() * (std::cos(theta1) - std::cos(theta0)) +
                r * r * (theta1 - theta0));
}

// The boundary term of circle k: its arcs outside the other discs and inside E.
double CircleTerm(const geometry::Polygon& environment, const std::vector<Vec2>& means, std::size_t k, double r) {
  const Vec2& mu = means[k];
  std::vector<Interval> excluded;
  for (std::size_t j = 0; j < means.size(); ++j) {
    if (j == k) continue;
    const Vec2 offset = means[j] - mu;
    const double distance = offset.norm();
    if (distance >= 2.0 * r) continue;
    (void)ExcludeAngles(std::atan2(offset.y(), offset.x()), std::acos(distance / (2.0 * r)), excluded);
  }
  for (std::size_t e = 0; e < environment.size(); ++e) {
    const Vec2& a = environment[e];
    const Vec2 d = environment[(e + 1) % environment.size()] - a;
    const Vec2 normal = Vec2(d.y(), -d.x()).normalized();  // Outward for a CCW polygon.
    const double s = normal.dot(a - mu) / r;              // Outside where n·u > s.
    if (s >= 1.0) continue;
    if (s <= -1.0) return 0.0;
    if (!ExcludeAngles(std::atan2(normal.y(), normal.x()), std::acos(s), excluded)) return 0.0;
  }
  MergeIntervals(excluded);
  double term = 0.0;
  double free_from = 0.0;
  for (const auto& [lo, hi] : excluded) {
    if (lo > free_from) term += ArcTerm(mu, r, free_from, lo);
    free_from = std::max(free_from, hi);
  }
  if (free_from < kTwoPi) term += ArcTerm(mu, r, free_from, kTwoPi);
  return term;
}

// The boundary term of edge a → b: its part inside the union of the discs.
double EdgeTerm(const Vec2& a, const Vec2& b, const std::vector<Vec2>& means, double r) {
  const Vec2 d = b - a;
  const double length2 = d.squaredNorm();
  std::vector<Interval> covered;
  for (const Vec2& mu : means) {
    // Foot of the perpendicular t* and the chord's half-width in t, cancellation-free.
    const Vec2 f = mu - a;
    const double cross = Cross(d, f);
    const double chord2 = r * r - cross * cross / length2;
    if (chord2 <= 0.0) continue;
    const double foot = f.dot(d) / length2;
    const double half = std::sqrt(chord2 / length2);
    const double lo = std::max(0.0, foot - half);
    const double hi = std::min(1.0, foot + half);
    if (lo < hi) covered.emplace_back(lo, hi);
  }
  return 0.5 * MergeIntervals(covered) * Cross(a, d);
}

}  // namespace

double DenseInformationArea(const geometry::Polygon& environment, std::span<const Vec2> means, double radius) {
  if (!geometry::IsConvexCcw(environment)) {
    throw std::invalid_argument("DenseInformationArea: environment must be a finite convex counter-clockwise polygon");
  }
  ValidatePoints(means, "means");
  ValidateRadius(radius);
  if (radius == 0.0 || means.empty()) return 0.0;
  // Green's theorem is translation-invariant; working relative to a vertex of E keeps the
  // x dy − y dx terms small for environments far from the origin.
  const Vec2 origin = environment.front();
  geometry::Polygon shifted;
  shifted.reserve(environment.size());
  for (const Vec2& v : environment) shifted.push_back(v - origin);
  std::vector<Vec2> centres;
  centres.reserve(means.size());
  for (const Vec2& mu : means) centres.push_back(mu - origin);
  // Repeated discs would exclude each other's whole circle.
  std::sort(centres.begin(), centres.end(), [](const Vec2& p, const Vec2& q) {
    return p.x() != q.x() ? p.x() < q.x() : p.y() < q.y();
  });
  centres.erase(std::unique(centres.begin(), centres.end()), centres.end());

  double area = 0.0;
  for (std::size_t k = 0; k < centres.size(); ++k) area += CircleTerm(shifted, centres, k, radius);
  for (std::size_t e = 0; e < shifted.size(); ++e) {
    area += EdgeTerm(shifted[e], shifted[(e + 1) % shifted.size()], centres, radius);
  }
  return std::max(0.0, area);
}

double DenseInformationProportion(const geometry::Polygon& environment, std::span<const Vec2> means, double radius) {
  const double covered = DenseInformationArea(environment, means, radius);
  return std::clamp(covered / geometry::Area(environment), 0.0, 1.0);
}

double OptimizedRobotProportion(std::span<const Vec2> estimates, std::span<const Vec2> means, double radius) {
  ValidatePoints(estimates, "estimates");
  ValidatePoints(means, "means");
  ValidateRadius(radius);
  if (estimates.empty()) return 0.0;
  const auto in_dense_region = [&](const Vec2& q) {
    return std::any_of(means.begin(), means.end(), [&](const Vec2& mu) { return (q - mu).norm() <= radius; });
  };
  const auto optimized = std::count_if(estimates.begin(), estimates.end(), in_dense_region);
  return static_cast<double>(optimized) / static_cast<double>(estimates.size());
}

}  // namespace cuvtrack::metrics
