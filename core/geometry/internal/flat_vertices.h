#pragma once
/// @file
/// The vertex cleanup shared by plain and labelled convex polygons.

#include <cstddef>
#include <vector>

#include "core/geometry/types.h"

namespace cuvtrack::geometry::internal {

/// Erases, until none is left, every vertex within `tolerance` of the chord of its neighbours,
/// a duplicate, or one that turns the wrong way (CCW polygons). `point(v)` gives a vertex's
/// position; `on_drop(before, dropped)` runs just before `dropped` is erased, with `before` the
/// vertex preceding it. Leaves the polygon empty when fewer than three vertices remain.
template <class Vertex, class PointOf, class OnDrop>
void DropFlatVertices(std::vector<Vertex>& polygon, double tolerance, PointOf point, OnDrop on_drop) {
  bool changed = true;
  while (changed && polygon.size() >= 3) {
    changed = false;
    std::size_t k = 0;
    while (k < polygon.size() && polygon.size() >= 3) {
      const std::size_t n = polygon.size();
      Vertex& before = polygon[(k + n - 1) % n];
      const Vec2& a = point(before);
      const Vec2& v = point(polygon[k]);
      const Vec2& b = point(polygon[(k + 1) % n]);
      const Vec2 chord = b - a;
      const double length = chord.norm();
      // How far v bulges outward (to the right of a→b for a CCW polygon).
      const double height =
          length > 0.0 ? -(chord.x() * (v - a).y() - chord.y() * (v - a).x()) / length : (v - a).norm();
      if (height < tolerance) {
        on_drop(before, polygon[k]);
        polygon.erase(polygon.begin() + static_cast<std::ptrdiff_t>(k));
        changed = true;
      } else {
        ++k;
      }
    }
  }
  if (polygon.size() < 3) polygon.clear();
}

}  // namespace cuvtrack::geometry::internal
