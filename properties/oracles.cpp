#include "properties/oracles.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace cuvtrack::properties {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double Cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

double Norm(const Vec2& v) { return std::sqrt(v.x() * v.x() + v.y() * v.y()); }

double PointSegmentDistance(const Vec2& x, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.dot(ab);
  const double t = len2 > 0.0 ? std::clamp((x - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return Norm(x - (a + t * ab));
}

/// The side of x from the line through a and b: +1 left, −1 right, 0 when the cross product is
/// within rounding of its terms (then x is on the line as far as doubles can tell).
int SideOf(const Vec2& a, const Vec2& b, const Vec2& x) {
  const double cross = Cross2(b - a, x - a);
  const double noise = 1e-13 * Norm(b - a) * Norm(x - a);
  return cross > noise ? 1 : cross < -noise ? -1 : 0;
}

double SegmentSegmentDistance(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  // Only a proper crossing, with each end strictly on its side, is distance 0. Collinear
  // segments end to end (the CAR edges of two robots along one wall) have cross products of
  // rounding noise and random signs; the endpoint distances are right for them.
  if (SideOf(a, b, c) * SideOf(a, b, d) < 0 && SideOf(c, d, a) * SideOf(c, d, b) < 0) return 0.0;
  return std::min({PointSegmentDistance(a, c, d), PointSegmentDistance(b, c, d), PointSegmentDistance(c, a, b),
                   PointSegmentDistance(d, a, b)});
}

/// Where the ray q + t u leaves E: the smallest exit parameter and the wall it crosses.
struct WallExit {
  double t = kInf;
  int wall = -1;
};

WallExit ExitEnvironment(const Polygon& environment, const Vec2& q, const Vec2& u) {
  WallExit exit;
  const std::size_t m = environment.size();
  for (std::size_t k = 0; k < m; ++k) {
    const Vec2& a = environment[k];
    const Vec2& b = environment[(k + 1) % m];
    const Vec2 outward(b.y() - a.y(), a.x() - b.x());  // CCW: the edge's right-hand normal
    const double approach = outward.dot(u);
    if (approach <= 0.0) continue;
    const double t = std::max(0.0, outward.dot(a - q) / approach);
    if (t < exit.t) exit = {t, static_cast<int>(k)};
  }
  return exit;
}

/// The robot whose constraint is most violated at x (the one that stops a ray there).
int MostViolated(std::span<const RobotEstimate> robots, std::size_t i, const Vec2& x) {
  double best = -kInf;
  int best_index = -1;
  const double to_self = Norm(x - robots[i].position);
  for (std::size_t j = 0; j < robots.size(); ++j) {
    if (j == i) continue;
    const double margin = to_self - Norm(x - robots[j].position) - (robots[i].rho + robots[j].rho);
    if (margin > best) {
      best = margin;
      best_index = static_cast<int>(j);
    }
  }
  return best_index;
}

RayHit CastRay(const Polygon& environment, std::span<const RobotEstimate> robots, std::size_t i, double angle) {
  const Vec2& q = robots[i].position;
  const Vec2 u(std::cos(angle), std::sin(angle));
  const WallExit exit = ExitEnvironment(environment, q, u);
  const Vec2 wall_point = q + exit.t * u;
  if (SatisfiesUv(robots, i, wall_point)) return {angle, wall_point, -1 - exit.wall};
  double lo = 0.0;
  double hi = exit.t;
  while (hi - lo > 1e-15 * exit.t) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (SatisfiesUv(robots, i, q + mid * u) ? lo : hi) = mid;
  }
  return {angle, q + lo * u, MostViolated(robots, i, q + hi * u)};
}

/// Bisects the angle between two rays stopped by different things until they are 1e-13 rad
/// apart, keeping every ray cast; both sides of each switch converge to the corner.
void RefineSwitch(const Polygon& environment, std::span<const RobotEstimate> robots, std::size_t i, const RayHit& a,
                  const RayHit& b, int depth, std::vector<RayHit>& out) {
  if (a.label == b.label || b.angle - a.angle <= 1e-13 || depth > 64) return;
  const RayHit mid = CastRay(environment, robots, i, 0.5 * (a.angle + b.angle));
  out.push_back(mid);
  RefineSwitch(environment, robots, i, a, mid, depth + 1, out);
  RefineSwitch(environment, robots, i, mid, b, depth + 1, out);
}

}  // namespace

double ShoelaceArea(const Polygon& polygon) {
  double twice = 0.0;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    twice += Cross2(polygon[k], polygon[(k + 1) % polygon.size()]);
  }
  return 0.5 * twice;
}

double SignedBoundaryDistance(const Polygon& polygon, const Vec2& x) {
  if (polygon.empty()) return kInf;
  double distance = kInf;
  bool inside = false;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Vec2& a = polygon[k];
    const Vec2& b = polygon[(k + 1) % polygon.size()];
    distance = std::min(distance, PointSegmentDistance(x, a, b));
    if ((a.y() > x.y()) != (b.y() > x.y()) &&
        x.x() < a.x() + (x.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y()))
      inside = !inside;
  }
  return polygon.size() >= 3 && inside ? -distance : distance;
}

bool InsideConvex(const Polygon& polygon, const Vec2& x, double tolerance) {
  return SignedBoundaryDistance(polygon, x) <= tolerance;
}

double DistanceToConvex(const Polygon& polygon, const Vec2& x) {
  return std::max(0.0, SignedBoundaryDistance(polygon, x));
}

double DirectedHausdorffConvex(const Polygon& a, const Polygon& b) {
  double worst = 0.0;
  for (const Vec2& v : a) worst = std::max(worst, DistanceToConvex(b, v));
  return worst;
}

double HausdorffConvex(const Polygon& a, const Polygon& b) {
  return std::max(DirectedHausdorffConvex(a, b), DirectedHausdorffConvex(b, a));
}

double ConvexDistance(const Polygon& a, const Polygon& b) {
  if (a.empty() || b.empty()) return kInf;
  if (DistanceToConvex(b, a.front()) == 0.0 || DistanceToConvex(a, b.front()) == 0.0) return 0.0;
  double best = kInf;
  for (std::size_t k = 0; k < a.size(); ++k) {
    for (std::size_t l = 0; l < b.size(); ++l) {
      best = std::min(best, SegmentSegmentDistance(a[k], a[(k + 1) % a.size()], b[l], b[(l + 1) % b.size()]));
    }
  }
  return best;
}

Polygon HullOfPoints(std::vector<Vec2> points) {
  std::sort(points.begin(), points.end(),
            [](const Vec2& p, const Vec2& q) { return p.x() < q.x() || (p.x() == q.x() && p.y() < q.y()); });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  Polygon hull(2 * points.size());
  std::size_t k = 0;
  for (const Vec2& p : points) {  // lower chain
    while (k >= 2 && Cross2(hull[k - 1] - hull[k - 2], p - hull[k - 2]) <= 0.0) --k;
    hull[k++] = p;
  }
  const std::size_t lower = k + 1;
  for (auto it = points.rbegin() + 1; it != points.rend(); ++it) {  // upper chain
    while (k >= lower && Cross2(hull[k - 1] - hull[k - 2], *it - hull[k - 2]) <= 0.0) --k;
    hull[k++] = *it;
  }
  hull.resize(k - 1);
  return hull;
}

Polygon ClipConvex(const Polygon& a, const Polygon& b) {
  Polygon result = a;
  for (std::size_t k = 0; k < b.size() && !result.empty(); ++k) {
    const Vec2& p = b[k];
    const Vec2& q = b[(k + 1) % b.size()];
    Polygon next;
    for (std::size_t l = 0; l < result.size(); ++l) {
      const Vec2& s = result[l];
      const Vec2& e = result[(l + 1) % result.size()];
      const double ds = Cross2(q - p, s - p);
      const double de = Cross2(q - p, e - p);
      if (ds >= 0.0) next.push_back(s);
      if ((ds >= 0.0) != (de >= 0.0)) next.push_back(s + (ds / (ds - de)) * (e - s));
    }
    result = std::move(next);
  }
  return result;
}

bool SatisfiesUv(std::span<const RobotEstimate> robots, std::size_t i, const Vec2& x) {
  const double to_self = Norm(x - robots[i].position);
  for (std::size_t j = 0; j < robots.size(); ++j) {
    if (j != i && to_self - Norm(x - robots[j].position) > robots[i].rho + robots[j].rho) return false;
  }
  return true;
}

bool InUvCell(const Polygon& environment, std::span<const RobotEstimate> robots, std::size_t i, const Vec2& x) {
  return InsideConvex(environment, x) && SatisfiesUv(robots, i, x);
}

UvBoundary SampleUvBoundary(const Polygon& environment, std::span<const RobotEstimate> robots, std::size_t i,
                            std::span<const Vec2> extra_targets, int uniform_rays) {
  const Vec2& q = robots[i].position;
  std::vector<double> angles;
  for (int k = 0; k < uniform_rays; ++k) angles.push_back(-std::numbers::pi + 2.0 * std::numbers::pi * k / uniform_rays);
  const auto add_target = [&](const Vec2& target) {
    if (target != q) angles.push_back(std::atan2(target.y() - q.y(), target.x() - q.x()));
  };
  for (const Vec2& v : environment) add_target(v);
  for (const RobotEstimate& r : robots) add_target(r.position);
  for (const Vec2& v : extra_targets) add_target(v);
  std::sort(angles.begin(), angles.end());
  angles.erase(std::unique(angles.begin(), angles.end()), angles.end());

  UvBoundary boundary;
  for (double angle : angles) boundary.hits.push_back(CastRay(environment, robots, i, angle));
  const std::size_t swept = boundary.hits.size();
  for (std::size_t k = 0; k < swept; ++k) {
    const RayHit a = boundary.hits[k];
    RayHit b = boundary.hits[(k + 1) % swept];
    if (k + 1 == swept) b.angle += 2.0 * std::numbers::pi;
    RefineSwitch(environment, robots, i, a, b, 0, boundary.hits);
  }

  std::vector<Vec2> points{q};
  for (const RayHit& hit : boundary.hits) {
    points.push_back(hit.inside);
    if (hit.label >= 0) boundary.active_robots.push_back(static_cast<std::size_t>(hit.label));
  }
  std::sort(boundary.active_robots.begin(), boundary.active_robots.end());
  boundary.active_robots.erase(std::unique(boundary.active_robots.begin(), boundary.active_robots.end()),
                               boundary.active_robots.end());
  boundary.hull = HullOfPoints(std::move(points));
  return boundary;
}

std::size_t NearestSite(std::span<const RobotEstimate> robots, const Vec2& x) {
  std::size_t best = 0;
  double best_distance = kInf;
  for (std::size_t k = 0; k < robots.size(); ++k) {
    const double d = Norm(x - robots[k].position);
    if (d < best_distance) {
      best_distance = d;
      best = k;
    }
  }
  return best;
}

double SecondNearestDistance(std::span<const RobotEstimate> robots, std::size_t k, const Vec2& x) {
  double best = kInf;
  for (std::size_t j = 0; j < robots.size(); ++j) {
    if (j != k) best = std::min(best, Norm(x - robots[j].position));
  }
  return best;
}

Box BoundingBox(const Polygon& points) {
  Box box{points.front(), points.front()};
  for (const Vec2& p : points) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  return box;
}

}  // namespace cuvtrack::properties
