#include "core/geometry/internal/labelled_polygon.h"

namespace cuvtrack::geometry::internal {

LabelledPolygon LabelAsWalls(const Polygon& polygon) {
  LabelledPolygon out;
  out.reserve(polygon.size());
  for (const Vec2& v : polygon) out.push_back({v, kWallLabel});
  return out;
}

LabelledPolygon ClipLabelled(const LabelledPolygon& polygon, const Vec2& normal, double offset, int label) {
  LabelledPolygon out;
  out.reserve(polygon.size() + 1);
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
  return out.size() >= 3 ? out : LabelledPolygon{};
}

LabelledPolygon RemoveNearlyCollinear(LabelledPolygon polygon, double tolerance) {
  bool changed = true;
  while (changed && polygon.size() >= 3) {
    changed = false;
    std::size_t k = 0;
    while (k < polygon.size() && polygon.size() >= 3) {
      const std::size_t n = polygon.size();
      LabelledVertex& before = polygon[(k + n - 1) % n];
      const Vec2& a = before.point;
      const Vec2& v = polygon[k].point;
      const Vec2& b = polygon[(k + 1) % n].point;
      const Vec2 chord = b - a;
      const double length = chord.norm();
      const double height = length > 0.0 ? -(chord.x() * (v - a).y() - chord.y() * (v - a).x()) / length : (v - a).norm();
      if (height < tolerance) {
        if ((b - v).norm() > (v - a).norm()) before.edge_label = polygon[k].edge_label;
        polygon.erase(polygon.begin() + static_cast<std::ptrdiff_t>(k));
        changed = true;
      } else {
        ++k;
      }
    }
  }
  return polygon.size() >= 3 ? polygon : LabelledPolygon{};
}

Polygon Points(const LabelledPolygon& polygon) {
  Polygon out;
  out.reserve(polygon.size());
  for (const LabelledVertex& v : polygon) out.push_back(v.point);
  return out;
}

}  // namespace cuvtrack::geometry::internal
