#include "core/geometry/convex_polygon.h"

#include "core/geometry/internal/flat_vertices.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>

namespace cuvtrack::geometry {
namespace {

const Vec2& Next(const Polygon& p, std::size_t k) { return p[(k + 1) % p.size()]; }

/// Distance from x to the segment [a, b].
double SegmentDistance(const Vec2& x, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((x - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (a + t * d - x).norm();
}

/// Outward unit normal of edge (a, b) of a CCW polygon.
Vec2 OutwardNormal(const Vec2& a, const Vec2& b) {
  const Vec2 d = (b - a).normalized();
  return Vec2(d.y(), -d.x());
}

}  // namespace

double SignedArea(const Polygon& polygon) {
  double twice = 0.0;
  for (std::size_t k = 0; k < polygon.size(); ++k) twice += Cross(polygon[k], Next(polygon, k));
  return 0.5 * twice;
}

double Area(const Polygon& polygon) { return std::abs(SignedArea(polygon)); }

Vec2 Centroid(const Polygon& polygon) {
  assert(!polygon.empty());
  // Relative to the first vertex, so that far-from-origin polygons lose no precision.
  const Vec2 origin = polygon.front();
  Vec2 moment = Vec2::Zero();
  double twice_area = 0.0;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Vec2 a = polygon[k] - origin;
    const Vec2 b = Next(polygon, k) - origin;
    const double w = Cross(a, b);
    twice_area += w;
    moment += w * (a + b);
  }
  if (twice_area == 0.0) {
    Vec2 mean = Vec2::Zero();
    for (const Vec2& v : polygon) mean += v;
    return mean / static_cast<double>(polygon.size());
  }
  return origin + moment / (3.0 * twice_area);
}

double Diameter(const Polygon& polygon) {
  double best = 0.0;
  for (std::size_t a = 0; a < polygon.size(); ++a)
    for (std::size_t b = a + 1; b < polygon.size(); ++b) best = std::max(best, (polygon[a] - polygon[b]).norm());
  return best;
}

bool Contains(const Polygon& polygon, const Vec2& x, double tolerance) {
  if (polygon.size() < 3) {
    for (std::size_t k = 0; k < polygon.size(); ++k)
      if (SegmentDistance(x, polygon[k], Next(polygon, k)) <= tolerance) return true;
    return false;
  }
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Vec2& a = polygon[k];
    const Vec2& b = Next(polygon, k);
    const Vec2 d = b - a;
    const double len = d.norm();
    if (len == 0.0) continue;
    // Signed distance of x to the left of edge a→b, negative outside.
    if (Cross(d, x - a) / len < -tolerance) return false;
  }
  return true;
}

namespace {

/// Moves x onto the line through `on` with normal n: exactly for axis-aligned lines (walls),
/// by orthogonal projection (within an ulp) otherwise.
Vec2 SnapToLine(Vec2 x, const Vec2& normal, const Vec2& on) {
  if (normal.y() == 0.0) {
    x.x() = on.x();
  } else if (normal.x() == 0.0) {
    x.y() = on.y();
  } else {
    x -= (normal.dot(x - on) / normal.squaredNorm()) * normal;
  }
  return x;
}

/// One Sutherland–Hodgman pass keeping n·x ≤ offset, into `out` (its previous content
/// dropped). With `snap_anchor` (a point on the cut line), crossing points are put on the line
/// (SnapToLine) so that clipped cells share the clipping polygon's edges exactly. Exact repeats
/// (a vertex on the line) are dropped as they come.
void ClipInto(const Polygon& polygon, const Vec2& normal, double offset, const Vec2* snap_anchor, Polygon& out) {
  out.clear();
  const auto push = [&out](const Vec2& v) {
    if (out.empty() || v != out.back()) out.push_back(v);
  };
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Vec2& a = polygon[k];
    const Vec2& b = Next(polygon, k);
    const double fa = normal.dot(a) - offset;
    const double fb = normal.dot(b) - offset;
    if (fa <= 0.0) push(a);
    if ((fa < 0.0 && fb > 0.0) || (fa > 0.0 && fb < 0.0)) {
      Vec2 x = a + (fa / (fa - fb)) * (b - a);
      if (snap_anchor != nullptr) x = SnapToLine(x, normal, *snap_anchor);
      push(x);
    }
  }
  while (out.size() > 1 && out.front() == out.back()) out.pop_back();
}

/// True when ClipInto would return `polygon` itself: every vertex on the kept side (a NaN
/// is not), and no exact repeat to drop. Successive clips skip such a pass.
bool ClipKeepsAll(const Polygon& polygon, const Vec2& normal, double offset) {
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    if (!(normal.dot(polygon[k]) - offset <= 0.0) || (polygon.size() > 1 && polygon[k] == Next(polygon, k))) return false;
  }
  return true;
}

/// `polygon` ← ClipInto(polygon, …), `spare` holding the other buffer; a no-op pass is skipped.
void ClipInPlace(Polygon& polygon, const Vec2& normal, double offset, const Vec2* snap_anchor, Polygon& spare) {
  if (ClipKeepsAll(polygon, normal, offset)) return;
  ClipInto(polygon, normal, offset, snap_anchor, spare);
  polygon.swap(spare);
}

}  // namespace

Polygon ClipByHalfPlane(const Polygon& polygon, const Vec2& normal, double offset) {
  Polygon out;
  out.reserve(polygon.size() + 1);
  ClipInto(polygon, normal, offset, nullptr, out);
  return out;
}

Polygon ConvexHull(std::vector<Vec2> points) {
  std::sort(points.begin(), points.end(),
            [](const Vec2& a, const Vec2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  Polygon hull(2 * points.size());
  std::size_t k = 0;
  const auto turn = [&](const Vec2& o, const Vec2& a, const Vec2& b) { return Cross(a - o, b - o); };
  for (const Vec2& p : points) {  // lower chain
    while (k >= 2 && turn(hull[k - 2], hull[k - 1], p) <= 0.0) --k;
    hull[k++] = p;
  }
  const std::size_t lower = k + 1;
  for (auto it = points.rbegin() + 1; it != points.rend(); ++it) {  // upper chain
    while (k >= lower && turn(hull[k - 2], hull[k - 1], *it) <= 0.0) --k;
    hull[k++] = *it;
  }
  hull.resize(k - 1);
  return hull;
}

Polygon Intersect(const Polygon& p, const Polygon& q) {
  Polygon out = p;
  Polygon spare;
  spare.reserve(p.size() + q.size());
  for (std::size_t k = 0; k < q.size() && !out.empty(); ++k) {
    // The unnormalised normal keeps axis-aligned edges exact.
    const Vec2 d = Next(q, k) - q[k];
    const Vec2 n(d.y(), -d.x());
    ClipInPlace(out, n, n.dot(q[k]), &q[k], spare);
  }
  return out;
}

namespace {

/// True when some edge normal of `a` separates a from b by more than `tolerance`.
bool HasSeparatingEdge(const Polygon& a, const Polygon& b, double tolerance) {
  for (std::size_t k = 0; k < a.size(); ++k) {
    const Vec2& u = a[k];
    const Vec2& v = Next(a, k);
    if (u == v) continue;
    const Vec2 n = OutwardNormal(u, v);
    const double limit = n.dot(u) + tolerance;
    bool all_beyond = true;
    for (const Vec2& x : b) {
      if (n.dot(x) <= limit) {
        all_beyond = false;
        break;
      }
    }
    if (all_beyond) return true;
  }
  return false;
}

}  // namespace

bool Intersects(const Polygon& p, const Polygon& q, double tolerance) {
  if (p.empty() || q.empty()) return false;
  if (p.size() < 3 || q.size() < 3) return Distance(p, q) <= tolerance;
  return !HasSeparatingEdge(p, q, tolerance) && !HasSeparatingEdge(q, p, tolerance);
}

Vec2 ClosestPoint(const Polygon& polygon, const Vec2& x) {
  assert(!polygon.empty());
  if (polygon.size() >= 3 && Contains(polygon, x)) return x;
  Vec2 best = polygon.front();
  double best_d = (best - x).squaredNorm();
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Vec2& a = polygon[k];
    const Vec2 d = Next(polygon, k) - a;
    const double len2 = d.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((x - a).dot(d) / len2, 0.0, 1.0) : 0.0;
    const Vec2 y = a + t * d;
    const double dist = (y - x).squaredNorm();
    if (dist < best_d) {
      best_d = dist;
      best = y;
    }
  }
  return best;
}

double Distance(const Polygon& p, const Polygon& q) {
  assert(!p.empty() && !q.empty());
  if (p.size() >= 3 && q.size() >= 3 && Intersects(p, q)) return 0.0;
  // Disjoint convex sets: the distance is attained between a vertex of one and the other.
  double best = std::numeric_limits<double>::infinity();
  for (const Vec2& v : p) best = std::min(best, (ClosestPoint(q, v) - v).norm());
  for (const Vec2& v : q) best = std::min(best, (ClosestPoint(p, v) - v).norm());
  return best;
}

double DirectedHausdorff(const Polygon& a, const Polygon& b) {
  double worst = 0.0;
  for (const Vec2& v : a) worst = std::max(worst, (ClosestPoint(b, v) - v).norm());
  return worst;
}

Polygon Erode(const Polygon& polygon, double d) {
  Polygon out = polygon;
  Polygon next;
  for (std::size_t k = 0; k < polygon.size() && !out.empty(); ++k) {
    const Vec2& a = polygon[k];
    const Vec2& b = Next(polygon, k);
    if (a == b) continue;
    const Vec2 n = OutwardNormal(a, b);
    ClipInPlace(out, n, n.dot(a) - d, nullptr, next);
  }
  return out.size() >= 3 ? out : Polygon{};
}

Polygon DilateBySquare(const Polygon& polygon, double margin) {
  std::vector<Vec2> points;
  points.reserve(4 * polygon.size());
  for (const Vec2& v : polygon) {
    points.emplace_back(v.x() - margin, v.y() - margin);
    points.emplace_back(v.x() + margin, v.y() - margin);
    points.emplace_back(v.x() + margin, v.y() + margin);
    points.emplace_back(v.x() - margin, v.y() + margin);
  }
  return ConvexHull(std::move(points));
}

std::optional<Vec2> WeightedCentroid(const Polygon& polygon, std::span<const Vec2> points,
                                     std::span<const double> weights) {
  assert(points.size() == weights.size());
  double total = 0.0;
  Vec2 moment = Vec2::Zero();
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (!Contains(polygon, points[k])) continue;
    total += weights[k];
    moment += weights[k] * points[k];
  }
  if (total == 0.0) return std::nullopt;
  return moment / total;
}

namespace {

/// Dunavant's seven-point rule, exact for polynomials of degree 5 on a triangle:
/// barycentric coordinates (a, b, b) with permutations, weights summing to 1.
struct TrianglePoint {
  double l1, l2, l3, weight;
};
constexpr double kA1 = 0.059715871789770, kB1 = 0.470142064105115, kW1 = 0.132394152788506;
constexpr double kA2 = 0.797426985353087, kB2 = 0.101286507323456, kW2 = 0.125939180544827;
constexpr std::array<TrianglePoint, 7> kDunavant5 = {{
    {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0, 0.225},
    {kA1, kB1, kB1, kW1}, {kB1, kA1, kB1, kW1}, {kB1, kB1, kA1, kW1},
    {kA2, kB2, kB2, kW2}, {kB2, kA2, kB2, kW2}, {kB2, kB2, kA2, kW2},
}};

void IntegrateTriangle(const Vec2& a, const Vec2& b, const Vec2& c, int depth,
                       const std::function<double(const Vec2&)>& density, double& mass, Vec2& moment) {
  if (depth > 0) {
    const Vec2 ab = 0.5 * (a + b), bc = 0.5 * (b + c), ca = 0.5 * (c + a);
    IntegrateTriangle(a, ab, ca, depth - 1, density, mass, moment);
    IntegrateTriangle(ab, b, bc, depth - 1, density, mass, moment);
    IntegrateTriangle(ca, bc, c, depth - 1, density, mass, moment);
    IntegrateTriangle(ab, bc, ca, depth - 1, density, mass, moment);
    return;
  }
  const double area = 0.5 * std::abs(Cross(b - a, c - a));
  for (const TrianglePoint& q : kDunavant5) {
    const Vec2 x = q.l1 * a + q.l2 * b + q.l3 * c;
    const double w = q.weight * area * density(x);
    mass += w;
    moment += w * x;
  }
}

}  // namespace

DensityMoments IntegrateDensity(const Polygon& polygon, const std::function<double(const Vec2&)>& density,
                                int subdivisions) {
  DensityMoments m;
  for (std::size_t k = 1; k + 1 < polygon.size(); ++k)
    IntegrateTriangle(polygon[0], polygon[k], polygon[k + 1], subdivisions, density, m.mass, m.moment);
  return m;
}

std::optional<Vec2> WeightedCentroid(const Polygon& polygon, const std::function<double(const Vec2&)>& density,
                                     int subdivisions) {
  if (polygon.size() < 3) return std::nullopt;
  const DensityMoments m = IntegrateDensity(polygon, density, subdivisions);
  if (m.mass == 0.0) return std::nullopt;
  return m.moment / m.mass;
}

double Depth(const Polygon& polygon, const Vec2& x) {
  if (polygon.size() < 3) return -std::numeric_limits<double>::infinity();
  double depth = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Vec2& a = polygon[k];
    const Vec2 edge = polygon[(k + 1) % polygon.size()] - a;
    const double length = edge.norm();
    if (length > 0.0) depth = std::min(depth, Cross(edge, x - a) / length);
  }
  return depth;
}

DeepestPointResult DeepestPoint(const Polygon& polygon) {
  if (polygon.size() < 3 || !(Area(polygon) > 0.0)) return {polygon.empty() ? Vec2::Zero() : Centroid(polygon), 0.0};
  const double diameter = Diameter(polygon);
  double lo = 0.0;  // Erode(P, lo) is non-empty
  double hi = diameter;
  while (hi - lo > 1e-9 * diameter) {
    const double mid = 0.5 * (lo + hi);
    (Erode(polygon, mid).size() >= 3 ? lo : hi) = mid;
  }
  const Polygon core = Erode(polygon, lo);
  return {core.size() >= 3 ? Centroid(core) : Centroid(polygon), lo};
}

Polygon RemoveNearlyCollinear(Polygon polygon, double tolerance) {
  internal::DropFlatVertices(
      polygon, tolerance, [](const Vec2& v) -> const Vec2& { return v; }, [](const Vec2&, const Vec2&) {});
  return polygon;
}

bool IsConvexCcw(const Polygon& polygon) {
  if (polygon.size() < 3) return false;
  for (const Vec2& v : polygon)
    if (!v.allFinite()) return false;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Vec2& a = polygon[k];
    const Vec2& b = Next(polygon, k);
    const Vec2& c = polygon[(k + 2) % polygon.size()];
    if (Cross(b - a, c - b) <= 0.0) return false;
  }
  // Turning left at every vertex could still wind twice; the area sign rules that out
  // together with a total turning check: a simple convex polygon has angle sum 2π.
  double turning = 0.0;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Vec2 u = Next(polygon, k) - polygon[k];
    const Vec2 w = polygon[(k + 2) % polygon.size()] - Next(polygon, k);
    turning += std::atan2(Cross(u, w), u.dot(w));
  }
  return std::abs(turning - 2.0 * std::numbers::pi) < 1e-6;
}

}  // namespace cuvtrack::geometry
