#pragma once
/// @file
/// Operations on convex polygons (counter-clockwise, closing vertex not repeated).

#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "core/geometry/types.h"

namespace cuvtrack::geometry {

/// z-component of the cross product, a × b = a.x b.y − a.y b.x.
[[nodiscard]] inline double Cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

/// Signed area ½ Σ p_k × p_{k+1}; positive for counter-clockwise polygons.
[[nodiscard]] double SignedArea(const Polygon& polygon);

/// |SignedArea|.
[[nodiscard]] double Area(const Polygon& polygon);

/// Area centroid (1/6A) Σ (p_k + p_{k+1})(p_k × p_{k+1}); the vertex mean for zero area.
/// Precondition: polygon not empty.
[[nodiscard]] Vec2 Centroid(const Polygon& polygon);

/// Largest distance between two vertices.
[[nodiscard]] double Diameter(const Polygon& polygon);

/// True when x lies in the closed polygon grown by `tolerance` (distance to every edge line).
[[nodiscard]] bool Contains(const Polygon& polygon, const Vec2& x, double tolerance = 0.0);

/// {x ∈ P : n·x ≤ offset}, by one Sutherland–Hodgman pass. Output is convex and CCW.
[[nodiscard]] Polygon ClipByHalfPlane(const Polygon& polygon, const Vec2& normal, double offset);

/// Convex hull of a point set (Andrew's monotone chain), CCW, collinear points dropped.
/// Fewer than three distinct non-collinear points give the degenerate hull (0–2 points).
[[nodiscard]] Polygon ConvexHull(std::vector<Vec2> points);

/// P ∩ Q for convex P and Q (clip P by every edge half-plane of Q). New vertices are snapped
/// onto Q's edge lines, so clipping to an axis-aligned environment gives exact wall coordinates.
[[nodiscard]] Polygon Intersect(const Polygon& p, const Polygon& q);

/// True when the closed convex polygons P and Q share a point (separating-axis test);
/// `tolerance` > 0 also counts polygons less than that far apart.
[[nodiscard]] bool Intersects(const Polygon& p, const Polygon& q, double tolerance = 0.0);

/// argmin_{y ∈ P} ‖y − x‖ (Alg. 2, line 6). Precondition: polygon not empty.
[[nodiscard]] Vec2 ClosestPoint(const Polygon& polygon, const Vec2& x);

/// min_{x ∈ P, y ∈ Q} ‖x − y‖; zero when they intersect. Preconditions: both non-empty.
[[nodiscard]] double Distance(const Polygon& p, const Polygon& q);

/// Directed Hausdorff distance sup_{x ∈ A} d(x, B) for convex A and B; attained at a vertex.
[[nodiscard]] double DirectedHausdorff(const Polygon& a, const Polygon& b);

/// Inward erosion {x ∈ P : d(x, line of every edge) ≥ d}: the intersection of P's edge
/// half-planes each moved inward by d. Exact for convex P. May be empty.
[[nodiscard]] Polygon Erode(const Polygon& polygon, double d);

/// min over P's edges of the signed distance from x to the edge's line, positive inside: for x
/// in a convex P the distance to ∂P. −∞ for fewer than three vertices.
[[nodiscard]] double Depth(const Polygon& polygon, const Vec2& x);

/// The centre of a largest disc inside a convex P and its radius (the Chebyshev centre): the
/// depth d* = max_x min_edges d(x, edge line) by bisection on Erode(P, d) ≠ ∅ to a relative
/// 10⁻⁹ of P's diameter, the point the centroid of Erode(P, d*). {Centroid(P), 0} for a P
/// without area.
struct DeepestPointResult {
  Vec2 point = Vec2::Zero();  ///< A point of depth ≥ d* − 10⁻⁹ diam(P).
  double depth = 0.0;         ///< d*, from below.
};
[[nodiscard]] DeepestPointResult DeepestPoint(const Polygon& polygon);

/// Points of P dilated outward by at least `margin` (Minkowski sum with a square of half-side
/// margin), used to make approximate hulls conservative.
[[nodiscard]] Polygon DilateBySquare(const Polygon& polygon, double margin);

/// Σ w_k x_k / Σ w_k over the points x_k inside P; nullopt when that weight is zero.
[[nodiscard]] std::optional<Vec2> WeightedCentroid(const Polygon& polygon, std::span<const Vec2> points,
                                                   std::span<const double> weights);

/// ∫_P φ and ∫_P x φ.
struct DensityMoments {
  double mass = 0.0;            ///< ∫_P φ(x) dx.
  Vec2 moment = Vec2::Zero();   ///< ∫_P x φ(x) dx.
};

/// DensityMoments of φ over P by the quadrature of WeightedCentroid (zero for fewer than three
/// vertices).
[[nodiscard]] DensityMoments IntegrateDensity(const Polygon& polygon, const std::function<double(const Vec2&)>& density,
                                              int subdivisions = 2);

/// ∫_P x φ(x) dx / ∫_P φ(x) dx by a degree-5 seven-point rule on a fan triangulation, each
/// triangle split into 4^subdivisions; nullopt when ∫_P φ = 0 or P is empty.
[[nodiscard]] std::optional<Vec2> WeightedCentroid(const Polygon& polygon,
                                                   const std::function<double(const Vec2&)>& density,
                                                   int subdivisions = 2);

/// Drops, until none is left, every vertex that lies within `tolerance` of the chord of its
/// neighbours or turns the wrong way (rounding). Removes near-duplicate vertices, whose edge
/// direction is meaningless and would make containment tests wrong far away along that edge's
/// line. P moves inward by at most `tolerance` (only where it was that flat) and never shrinks
/// elsewhere; a result with fewer than three vertices is returned empty.
[[nodiscard]] Polygon RemoveNearlyCollinear(Polygon polygon, double tolerance);

/// True when P has ≥ 3 vertices, all finite, is strictly convex and counter-clockwise.
[[nodiscard]] bool IsConvexCcw(const Polygon& polygon);

}  // namespace cuvtrack::geometry
