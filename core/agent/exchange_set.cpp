#include "core/agent/exchange_set.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <stdexcept>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "core/geometry/angles.h"
#include "core/geometry/convex_polygon.h"

namespace cuvtrack::agent {

bool RegionMeetsCell(const geometry::Polygon& region, const geometry::Polygon& cell) {
  return !region.empty() && !cell.empty() && geometry::Intersects(region, cell);
}

namespace {

/// (cos θ_k, sin θ_k) for θ_k = 2πk / sides, k = 0 .. sides − 1, and cos(π / sides): the
/// regular polygons' directions, computed once per thread for the last `sides` asked for
/// (regions and expansions are built for every walk message, with one or two side counts).
struct RegularDirections {
  int sides = 0;
  double half_step_cosine = 0.0;
  std::vector<geometry::Vec2> unit;
};

const RegularDirections& DirectionsFor(int sides) {
  thread_local RegularDirections cached;
  if (cached.sides != sides) {
    cached.sides = sides;
    cached.half_step_cosine = std::cos(std::numbers::pi / sides);
    cached.unit.clear();
    for (int k = 0; k < sides; ++k) {
      const double angle = 2.0 * std::numbers::pi * k / sides;
      cached.unit.emplace_back(std::cos(angle), std::sin(angle));
    }
  }
  return cached;
}

}  // namespace

geometry::Polygon DiscPolygon(const geometry::Vec2& center, double radius, int sides) {
  if (!(radius >= 0.0) || !std::isfinite(radius)) throw std::invalid_argument("DiscPolygon: radius must be >= 0");
  if (sides < 3) throw std::invalid_argument("DiscPolygon: sides must be >= 3");
  // A regular n-gon with apothem r has circumradius r / cos(π/n).
  const RegularDirections& directions = DirectionsFor(sides);
  const double circumradius = radius / directions.half_step_cosine;
  geometry::Polygon polygon;
  polygon.reserve(static_cast<std::size_t>(sides));
  for (const geometry::Vec2& u : directions.unit)
    polygon.emplace_back(center.x() + circumradius * u.x(), center.y() + circumradius * u.y());
  return polygon;
}

geometry::Polygon ExpandPolygon(const geometry::Polygon& polygon, double distance, int sides) {
  if (!(distance >= 0.0) || !std::isfinite(distance)) throw std::invalid_argument("ExpandPolygon: distance must be >= 0");
  if (distance == 0.0) return polygon;
  if (sides < 3) throw std::invalid_argument("ExpandPolygon: sides must be >= 3");
  // DiscPolygon around every vertex, with its offsets computed once (the same expressions, so
  // the same points as DiscPolygon(v, distance, sides)).
  const double step = 2.0 * std::numbers::pi / sides;
  const RegularDirections& directions = DirectionsFor(sides);
  const double circumradius = distance / directions.half_step_cosine;
  // Scratch kept per thread: every walk visit expands a cell, and these two were a third of
  // its allocations.
  thread_local std::vector<geometry::Vec2> offsets;
  thread_local std::vector<double> normal_angles;
  offsets.clear();
  normal_angles.clear();
  for (const geometry::Vec2& u : directions.unit) offsets.emplace_back(circumradius * u.x(), circumradius * u.y());
  // Only the offsets whose direction lies in the vertex's normal cone (between the outward
  // normals of its two edges) can be vertices of the hull; the others lie inside it by a margin
  // of the order of `distance`. Keeping the cone widened by two steps either side keeps every
  // hull vertex, so the hull is the hull of all the points, from a fraction of them.
  const std::size_t n = polygon.size();
  const bool convex = n >= 3 && geometry::IsConvexCcw(polygon);
  std::vector<geometry::Vec2> points;
  points.reserve(convex ? 4 * n + offsets.size() : n * offsets.size());
  // The outward normal's angle of edge (i, i + 1), for the cones: each edge is shared by two.
  if (convex) {
    for (std::size_t i = 0; i < n; ++i) {
      const geometry::Vec2 edge = polygon[(i + 1) % n] - polygon[i];
      normal_angles.push_back(std::atan2(-edge.x(), edge.y()));
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const geometry::Vec2& v = polygon[i];
    double from = 0.0;
    double span = 2.0 * std::numbers::pi;
    if (convex) {
      const double normal_in = normal_angles[(i + n - 1) % n];  // outward normals of the two edges
      const double normal_out = normal_angles[i];
      double cone = geometry::RemainderTwoPi(normal_out - normal_in);  // std::remainder(·, 2π)
      if (cone < 0.0) cone += 2.0 * std::numbers::pi;
      from = normal_in - 2.0 * step;
      span = std::min(cone + 4.0 * step, 2.0 * std::numbers::pi);
    }
    // Offsets k·step for k from ⌈from/step⌉ to ⌊(from + span)/step⌋, taken modulo `sides`.
    const bool every = span >= 2.0 * std::numbers::pi;
    const int first = every ? 0 : static_cast<int>(std::ceil(from / step));
    const int last = every ? sides - 1 : static_cast<int>(std::floor((from + span) / step));
    for (int m = first; m <= last; ++m) {
      const geometry::Vec2& o = offsets[static_cast<std::size_t>(((m % sides) + sides) % sides)];
      points.emplace_back(v.x() + o.x(), v.y() + o.y());
    }
  }
  return geometry::ConvexHull(std::move(points));
}

namespace {

/// ‖x − [a, b]‖² ≤ h², without a division or a root.
bool WithinOfSegment(const geometry::Vec2& x, const geometry::Vec2& a, const geometry::Vec2& b, double h) {
  const geometry::Vec2 d = b - a;
  const geometry::Vec2 r = x - a;
  const double along = r.dot(d);
  const double length2 = d.squaredNorm();
  if (along <= 0.0 || length2 == 0.0) return r.squaredNorm() <= h * h;
  if (along >= length2) return (x - b).squaredNorm() <= h * h;
  const double across = geometry::Cross(d, r);
  return across * across <= h * h * length2;
}

/// x lies at most `slack` outside every edge line of `polygon` (counter-clockwise normals).
bool InsideEveryEdgeLine(const geometry::Polygon& polygon, const geometry::Vec2& x, double slack) {
  const std::size_t n = polygon.size();
  for (std::size_t k = 0; k < n; ++k) {
    const geometry::Vec2 d = polygon[(k + 1) % n] - polygon[k];
    const double left = geometry::Cross(d, x - polygon[k]);  // ‖d‖ × the signed distance inside
    if (left < 0.0 && left * left > slack * slack * d.squaredNorm()) return false;
  }
  return true;
}

/// The bounding box of `polygon` grown by `g`: a point outside it is more than g from every
/// point of the polygon (by one coordinate alone).
Eigen::AlignedBox2d BoxGrownBy(std::span<const geometry::Vec2> polygon, double g) {
  Eigen::AlignedBox2d box;
  for (const geometry::Vec2& v : polygon) box.extend(v);
  return Eigen::AlignedBox2d(box.min() - geometry::Vec2(g, g), box.max() + geometry::Vec2(g, g));
}

/// A point p of `cell` that no edge line of `cell` has more than `slack` outside (a convex
/// combination of vertices that are) lies within h of a vertex of `polygon`, or a vertex of
/// `cell` inside every edge line lies within h of an edge of `polygon`. A vertex outside the
/// other polygon's box grown by h + 10⁻⁶ (h + scale) (scale ≥ every |coordinate|) is skipped:
/// it is that far from each of its edges, and the rounding of WithinOfSegment (relative 10⁻¹⁵
/// of the squared lengths) is far below that margin, so it finds no hit there either.
bool NearPointOfCell(std::span<const geometry::Vec2> polygon, const geometry::Polygon& cell, double h, double slack, double scale) {
  const double reach = h + 1e-6 * (h + scale);
  const std::size_t m = cell.size();
  const Eigen::AlignedBox2d near_cell = BoxGrownBy(cell, reach);
  for (const geometry::Vec2& v : polygon) {
    if (!near_cell.contains(v)) continue;
    for (std::size_t k = 0; k < m; ++k) {
      const geometry::Vec2& a = cell[k];
      const geometry::Vec2& b = cell[(k + 1) % m];
      if (WithinOfSegment(v, a, b, h) && InsideEveryEdgeLine(cell, a, slack) && InsideEveryEdgeLine(cell, b, slack)) return true;
    }
  }
  const std::size_t n = polygon.size();
  const Eigen::AlignedBox2d near_polygon = BoxGrownBy(polygon, reach);
  for (const geometry::Vec2& w : cell) {
    if (!near_polygon.contains(w)) continue;
    for (std::size_t k = 0; k < n; ++k) {
      if (WithinOfSegment(w, polygon[k], polygon[(k + 1) % n], h) && InsideEveryEdgeLine(cell, w, slack)) return true;
    }
  }
  return false;
}

/// An edge of `cell` has every point of `points` more than `gap` beyond its line.
bool EdgeSeparatesBy(const geometry::Polygon& cell, std::span<const geometry::Vec2> points, double gap) {
  const std::size_t n = cell.size();
  for (std::size_t k = 0; k < n; ++k) {
    const geometry::Vec2& u = cell[k];
    const geometry::Vec2& v = cell[(k + 1) % n];
    if (u == v) continue;
    const geometry::Vec2 d = (v - u).normalized();
    const geometry::Vec2 normal(d.y(), -d.x());
    const double limit = normal.dot(u) + gap;
    bool beyond = true;
    for (const geometry::Vec2& x : points) {
      if (normal.dot(x) <= limit) {
        beyond = false;
        break;
      }
    }
    if (beyond) return true;
  }
  return false;
}

double LargestCoordinate(std::span<const geometry::Vec2> a, std::span<const geometry::Vec2> b) {
  double m = 0.0;
  for (const geometry::Vec2& v : a) m = std::max({m, std::abs(v.x()), std::abs(v.y())});
  for (const geometry::Vec2& v : b) m = std::max({m, std::abs(v.x()), std::abs(v.y())});
  return m;
}

}  // namespace

namespace {

// The bounds of ExpandedPolygonMeetsIfClear for a convex region that holds the disc of radius
// `apothem` around every one of `points` and lies within `circumradius` of them.
std::optional<bool> MeetsIfClear(std::span<const geometry::Vec2> points, double apothem, double circumradius, const geometry::Polygon& cell) {
  if (points.empty() || cell.empty()) return false;  // the region is empty with `points`
  const double scale = 1.0 + LargestCoordinate(points, cell);
  if (!std::isfinite(scale) || cell.size() < 3 || !(apothem >= 1e-6 * scale) || !std::isfinite(circumradius)) return std::nullopt;
  const double slack = 1e-9 * scale;
  // Most tests of a walk or a customer meet: the hit bound first.
  if (NearPointOfCell(points, cell, apothem * (1.0 - 1e-6) - slack, slack, scale)) return true;
  if (EdgeSeparatesBy(cell, points, circumradius * (1.0 + 1e-9) + slack)) return false;
  return std::nullopt;
}

}  // namespace

std::optional<bool> ExpandedPolygonMeetsIfClear(const geometry::Polygon& polygon, double distance, int sides,
                                                const geometry::Polygon& cell) {
  if (sides < 3 || !std::isfinite(distance)) return std::nullopt;
  return MeetsIfClear(polygon, distance, distance / std::cos(std::numbers::pi / sides), cell);
}

std::optional<bool> DiscPolygonMeetsIfClear(const geometry::Vec2& center, double radius, int sides, const geometry::Polygon& cell) {
  if (sides < 3 || !std::isfinite(radius)) return std::nullopt;
  // The centre as a one-point span: no one-vertex polygon to allocate.
  return MeetsIfClear(std::span<const geometry::Vec2>(&center, 1), radius, radius / std::cos(std::numbers::pi / sides), cell);
}

bool CellsOverlap(const geometry::Polygon& a, const geometry::Polygon& b, double environment_diameter) {
  if (a.empty() || b.empty()) return false;
  const double tolerance = 1e-9 * environment_diameter;
  // Boxes first: most pairs of a large team are far apart.
  Eigen::AlignedBox2d box_a;
  Eigen::AlignedBox2d box_b;
  for (const geometry::Vec2& v : a) box_a.extend(v);
  for (const geometry::Vec2& v : b) box_b.extend(v);
  if (box_a.exteriorDistance(box_b) > tolerance) return false;
  return geometry::Intersects(a, b, tolerance);
}

}  // namespace cuvtrack::agent
