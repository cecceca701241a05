#pragma once
/// @file
/// A convex polygon that remembers which constraint produced each edge, so clipping can
/// report the neighbours that bound a cell.

#include <vector>

#include "core/geometry/types.h"

namespace cuvtrack::geometry::internal {

/// Label of an edge that is still part of the environment boundary.
inline constexpr int kWallLabel = -1;

/// Vertex k and the label of the edge from vertex k to vertex k+1.
struct LabelledVertex {
  Vec2 point;
  int edge_label;
};

using LabelledPolygon = std::vector<LabelledVertex>;

/// Every edge of `polygon` labelled as a wall.
[[nodiscard]] LabelledPolygon LabelAsWalls(const Polygon& polygon);

/// {x ∈ P : n·x ≤ offset}; edges created along the cut line get `label`.
[[nodiscard]] LabelledPolygon ClipLabelled(const LabelledPolygon& polygon, const Vec2& normal, double offset,
                                           int label);

/// polygon ← ClipLabelled(polygon, normal, offset, label), bit for bit, without a copy when
/// every vertex is kept (then the clip changes nothing); `spare` is a second buffer (any content).
void ClipLabelledInPlace(LabelledPolygon& polygon, const Vec2& normal, double offset, int label, LabelledPolygon& spare);

/// RemoveNearlyCollinear for labelled polygons: a dropped vertex merges its two edges into one
/// that keeps the label of the longer.
[[nodiscard]] LabelledPolygon RemoveNearlyCollinear(LabelledPolygon polygon, double tolerance);

/// The vertices only.
[[nodiscard]] Polygon Points(const LabelledPolygon& polygon);

}  // namespace cuvtrack::geometry::internal
