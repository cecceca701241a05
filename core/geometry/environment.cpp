#include "core/geometry/environment.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/geometry/convex_polygon.h"

namespace cuvtrack::geometry {
namespace {

void CheckVerticesUsable(const std::vector<Vec2>& vertices) {
  if (vertices.size() < 3)
    throw std::invalid_argument("needs at least 3 vertices, got " + std::to_string(vertices.size()));
  for (std::size_t k = 0; k < vertices.size(); ++k) {
    if (!vertices[k].allFinite()) throw std::invalid_argument("vertex " + std::to_string(k) + " is not finite");
    for (std::size_t m = 0; m < k; ++m)
      if (vertices[m] == vertices[k])
        throw std::invalid_argument("vertices " + std::to_string(m) + " and " + std::to_string(k) + " coincide");
  }
}

/// Removes vertices whose neighbours are collinear with them (within a relative tolerance).
Polygon DropCollinear(const Polygon& polygon, double scale) {
  Polygon out;
  const std::size_t n = polygon.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2& prev = polygon[(k + n - 1) % n];
    const Vec2& next = polygon[(k + 1) % n];
    if (std::abs(Cross(polygon[k] - prev, next - polygon[k])) > 1e-12 * scale * scale) out.push_back(polygon[k]);
  }
  return out;
}

// The cells are right, to the bound `cuv cells --certify` states, only within this range of
// sizes: their constructions take high powers of lengths, which overflow or underflow a
// double far before the area does. Measured for issue 29: with diameters from about 4e38 up,
// or 1e-39 down, CUV cells came out smaller than their own Voronoi cells. 10^±30 keeps eight
// orders of margin; the scale property (CellsScaleWithTheTeam in
// properties/geometry_properties_test.cpp) checks the cells across the whole range.
void CheckDiameterInRange(double diameter) {
  if (!(diameter <= kMaxEnvironmentDiameter)) throw std::invalid_argument("is too large: its diameter must be at most 1e30");
  if (!(diameter >= kMinEnvironmentDiameter)) throw std::invalid_argument("is too small: its diameter must be at least 1e-30");
}

}  // namespace

Environment::Environment(std::vector<Vec2> vertices) {
  CheckVerticesUsable(vertices);
  const double scale = Diameter(vertices);
  CheckDiameterInRange(scale);
  const double area = SignedArea(vertices);
  if (std::abs(area) <= 1e-12 * scale * scale) throw std::invalid_argument("has zero area");
  if (area < 0.0) std::reverse(vertices.begin(), vertices.end());
  polygon_ = DropCollinear(vertices, scale);
  if (!IsConvexCcw(polygon_)) throw std::invalid_argument("is not convex");
  diameter_ = Diameter(polygon_);
  for (std::size_t k = 0; k < polygon_.size(); ++k) {
    const Vec2 along = polygon_[(k + 1) % polygon_.size()] - polygon_[k];
    walls_.push_back({polygon_[k], along, along.norm()});
  }
}

bool Environment::Contains(const Vec2& x) const {
  // geometry::Contains(polygon_, x, 1e-12 · diameter) with the walls' lengths formed once (E
  // has at least three vertices): the signed distance of x to the left of each wall.
  const double tolerance = 1e-12 * diameter_;
  for (const Wall& w : walls_) {
    if (w.length == 0.0) continue;
    if (Cross(w.along, x - w.start) / w.length < -tolerance) return false;
  }
  return true;
}

}  // namespace cuvtrack::geometry
