#include "core/agent/exchange_set.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <vector>

#include "core/geometry/convex_polygon.h"

namespace cuvtrack::agent {

bool RegionMeetsCell(const geometry::Polygon& region, const geometry::Polygon& cell) {
  return !region.empty() && !cell.empty() && geometry::Intersects(region, cell);
}

geometry::Polygon DiscPolygon(const geometry::Vec2& center, double radius, int sides) {
  if (!(radius >= 0.0) || !std::isfinite(radius)) throw std::invalid_argument("DiscPolygon: radius must be >= 0");
  if (sides < 3) throw std::invalid_argument("DiscPolygon: sides must be >= 3");
  // A regular n-gon with apothem r has circumradius r / cos(π/n).
  const double circumradius = radius / std::cos(std::numbers::pi / sides);
  geometry::Polygon polygon;
  polygon.reserve(static_cast<std::size_t>(sides));
  for (int k = 0; k < sides; ++k) {
    const double angle = 2.0 * std::numbers::pi * k / sides;
    polygon.emplace_back(center.x() + circumradius * std::cos(angle), center.y() + circumradius * std::sin(angle));
  }
  return polygon;
}

geometry::Polygon ExpandPolygon(const geometry::Polygon& polygon, double distance, int sides) {
  if (!(distance >= 0.0) || !std::isfinite(distance)) throw std::invalid_argument("ExpandPolygon: distance must be >= 0");
  if (distance == 0.0) return polygon;
  std::vector<geometry::Vec2> points;
  points.reserve(polygon.size() * static_cast<std::size_t>(sides));
  for (const geometry::Vec2& v : polygon) {
    for (const geometry::Vec2& p : DiscPolygon(v, distance, sides)) points.push_back(p);
  }
  return geometry::ConvexHull(std::move(points));
}

bool CellsOverlap(const geometry::Polygon& a, const geometry::Polygon& b, double environment_diameter) {
  return !a.empty() && !b.empty() && geometry::Intersects(a, b, 1e-9 * environment_diameter);
}

}  // namespace cuvtrack::agent
