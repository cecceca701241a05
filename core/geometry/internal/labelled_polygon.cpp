#include "core/geometry/internal/labelled_polygon.h"

#include "core/geometry/internal/flat_vertices.h"

#include <algorithm>

namespace cuvtrack::geometry::internal {

LabelledPolygon LabelAsWalls(const Polygon& polygon) {
  LabelledPolygon out;
  out.reserve(polygon.size());
  for (const Vec2& v : polygon) out.push_back({v, kWallLabel});
  return out;
}

namespace {

/// The pass of ClipLabelled into `out` (cleared first); false when fewer than three vertices
/// are left (the result is then the empty polygon).
bool ClipLabelledInto(const LabelledPolygon& polygon, const Vec2& normal, double offset, int label, LabelledPolygon& out) {
  out.clear();
  const std::size_t n = polygon.size();
  for (std::size_t k = 0; k < n; ++k) {
    const LabelledVertex& a = polygon[k];
    const LabelledVertex& b = polygon[(k + 1) % n];
    const double fa = normal.dot(a.point) - offset;
    const double fb = normal.dot(b.point) - offset;
    const auto crossing = [&] { return Vec2(a.point + (fa / (fa - fb)) * (b.point - a.point)); };
    if (fa <= 0.0 && fb <= 0.0) {
      out.push_back(a);
    } else if (fa <= 0.0) {  // leaving: from the exit point on, the cut line bounds the cell
      if (fa < 0.0) {
        out.push_back(a);
        out.push_back({crossing(), label});
      } else {
        out.push_back({a.point, label});
      }
    } else if (fb < 0.0) {  // entering: the rest of this edge survives with its label
      out.push_back({crossing(), a.edge_label});
    }
  }
  return out.size() >= 3;
}

}  // namespace

LabelledPolygon ClipLabelled(const LabelledPolygon& polygon, const Vec2& normal, double offset, int label) {
  LabelledPolygon out;
  out.reserve(polygon.size() + 1);
  return ClipLabelledInto(polygon, normal, offset, label, out) ? out : LabelledPolygon{};
}

void ClipLabelledInPlace(LabelledPolygon& polygon, const Vec2& normal, double offset, int label, LabelledPolygon& spare) {
  // Every vertex kept (fa ≤ 0, so no NaN): each edge copies its first vertex, nothing else.
  const bool keeps_all = std::all_of(polygon.begin(), polygon.end(),
                                     [&](const LabelledVertex& v) { return normal.dot(v.point) - offset <= 0.0; });
  if (keeps_all && polygon.size() >= 3) return;
  if (ClipLabelledInto(polygon, normal, offset, label, spare)) {
    polygon.swap(spare);
  } else {
    polygon.clear();
  }
}

LabelledPolygon RemoveNearlyCollinear(LabelledPolygon polygon, double tolerance) {
  DropFlatVertices(
      polygon, tolerance, [](const LabelledVertex& v) -> const Vec2& { return v.point; },
      [&polygon](LabelledVertex& before, const LabelledVertex& dropped) {
        // The merged edge keeps the label of the longer of the two it replaces.
        const std::size_t k = static_cast<std::size_t>(&dropped - polygon.data());
        const Vec2& after = polygon[(k + 1) % polygon.size()].point;
        if ((after - dropped.point).norm() > (dropped.point - before.point).norm()) before.edge_label = dropped.edge_label;
      });
  return polygon;
}

Polygon Points(const LabelledPolygon& polygon) {
  Polygon out;
  out.reserve(polygon.size());
  for (const LabelledVertex& v : polygon) out.push_back(v.point);
  return out;
}

}  // namespace cuvtrack::geometry::internal
