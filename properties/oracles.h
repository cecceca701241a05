#pragma once
/// @file
/// Oracles for the geometry properties, written independently of core/geometry: they use its
/// value types only, never its functions. Each one samples or bisects a definition of the
/// paper directly (Def. 1 for U_i, nearest sites for Voronoi cells) with plain convex-polygon
/// primitives of their own.

#include <cstddef>
#include <span>
#include <vector>

#include "core/geometry/types.h"

namespace cuvtrack::properties {

using geometry::Polygon;
using geometry::RobotEstimate;
using geometry::Vec2;

// ---- Convex polygon primitives (CCW input; a few points or none are allowed) ----

/// Shoelace signed area; positive for CCW.
[[nodiscard]] double ShoelaceArea(const Polygon& polygon);

/// d(x, ∂P), negative inside P (crossing number), for a simple polygon given by its vertices.
/// Segment distances and crossings keep it exact for near-duplicate vertices, whose edge lines
/// are meaningless. +∞ for an empty polygon; for 1–2 vertices the distance to the point set.
[[nodiscard]] double SignedBoundaryDistance(const Polygon& polygon, const Vec2& x);

/// True when x lies within `tolerance` of the closed polygon.
[[nodiscard]] bool InsideConvex(const Polygon& polygon, const Vec2& x, double tolerance = 0.0);

/// Euclidean distance from x to the closed polygon (0 inside).
[[nodiscard]] double DistanceToConvex(const Polygon& polygon, const Vec2& x);

/// sup_{a ∈ A} d(a, B) for convex A and B: attained at a vertex of A.
[[nodiscard]] double DirectedHausdorffConvex(const Polygon& a, const Polygon& b);

/// max of both directed distances.
[[nodiscard]] double HausdorffConvex(const Polygon& a, const Polygon& b);

/// min_{a ∈ A, b ∈ B} ‖a − b‖ for closed convex polygons; 0 when they meet.
[[nodiscard]] double ConvexDistance(const Polygon& a, const Polygon& b);

/// Convex hull (monotone chain), CCW, collinear points removed.
[[nodiscard]] Polygon HullOfPoints(std::vector<Vec2> points);

/// A ∩ B for convex A and B (Sutherland–Hodgman: A clipped by every edge line of B). A
/// near-degenerate edge of B can only cut more, so areas measured with it are lower bounds.
[[nodiscard]] Polygon ClipConvex(const Polygon& a, const Polygon& b);

// ---- Def. 1, written again ----

/// Every UV constraint of robot i holds at x (E not checked).
[[nodiscard]] bool SatisfiesUv(std::span<const RobotEstimate> robots, std::size_t i, const Vec2& x);

/// x ∈ U_i = E ∩ {x : every UV constraint of i holds}.
[[nodiscard]] bool InUvCell(const Polygon& environment, std::span<const RobotEstimate> robots, std::size_t i,
                            const Vec2& x);

// ---- ∂U_i by bisection along rays from q̂_i ----

/// One ray's answer. Along a ray from q̂_i every ‖x − q̂_i‖ − ‖x − q̂_j‖ is non-decreasing
/// (its derivative is 1 − cos ∠(u, x − q̂_j) ≥ 0), so {t : q̂_i + t u ∈ U_i} is an interval
/// [0, t*] and bisection finds t* to the last bit.
struct RayHit {
  double angle = 0.0;
  Vec2 inside;    ///< q̂_i + t u with every constraint holding at it (computed), t within one
                  ///< relative rounding step of t*.
  int label = 0;  ///< What stops the ray: robot index j ≥ 0 (the most violated constraint just
                  ///< past t*) or wall w as −1 − w.
};

/// Boundary samples of U_i: rays at `uniform_rays` equal angles, at the directions of every
/// vertex of E, every robot and every `extra_targets` point, and wherever two consecutive rays
/// are stopped by different things, an angular bisection down to 1e-13 rad that converges to
/// the corner between them. Since conv(U_i) is the hull of U_i's corners (docs/design.md §3), the
/// hull of these points approximates conv(U_i) from inside up to rounding, missing only
/// features narrower than the ray spacing that no target direction hits.
struct UvBoundary {
  std::vector<RayHit> hits;
  std::vector<std::size_t> active_robots;  ///< Robot indices seen stopping some ray, ascending.
  Polygon hull;                            ///< Hull of q̂_i and every hit (inside conv(U_i)).
};

/// Samples ∂U_i as described at UvBoundary. Precondition: q̂_i ∈ E.
[[nodiscard]] UvBoundary SampleUvBoundary(const Polygon& environment, std::span<const RobotEstimate> robots,
                                          std::size_t i, std::span<const Vec2> extra_targets = {},
                                          int uniform_rays = 720);

// ---- Voronoi by nearest sites ----

/// Index of the estimate nearest to x (brute force; the lowest index among exact ties).
[[nodiscard]] std::size_t NearestSite(std::span<const RobotEstimate> robots, const Vec2& x);

/// Distance from x to the nearest estimate other than robots[k]; +∞ when alone.
[[nodiscard]] double SecondNearestDistance(std::span<const RobotEstimate> robots, std::size_t k, const Vec2& x);

// ---- Sampling ----

/// Axis-aligned bounding box corners {min, max} of a non-empty point set.
struct Box {
  Vec2 min;
  Vec2 max;
};
[[nodiscard]] Box BoundingBox(const Polygon& points);

}  // namespace cuvtrack::properties
