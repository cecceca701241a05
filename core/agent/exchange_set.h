#pragma once
/// @file
/// Exchange sets (Def. 5): E(S) = {i : S ∩ C_i ≠ ∅}, the predicates that decide membership and
/// overlap, and the regions S the protocols use (CUV cells, expanded cells, sensor discs). The
/// brute-force E(S) and the centralized team geometry are oracles, in core/oracle/team_geometry.h.

#include <optional>

#include "core/geometry/types.h"

namespace cuvtrack::agent {

/// The one predicate every exchange-set computation uses: the closed convex polygons meet.
/// Sharing it is what makes "the protocol's set equals the brute-force set" a test of the
/// protocol rather than of rounding.
[[nodiscard]] bool RegionMeetsCell(const geometry::Polygon& region, const geometry::Polygon& cell);

/// The overlap-graph edge of the exact FindExgSet walk: C_a and C_b meet within 10⁻⁹ · diam(E),
/// so that touching cells count as neighbours (an extra edge only costs messages, a missing one
/// could lose a robot). The oracle's team geometry and each robot's own neighbour list use it.
[[nodiscard]] bool CellsOverlap(const geometry::Polygon& a, const geometry::Polygon& b, double environment_diameter);

/// A convex polygon with `sides` ≥ 3 vertices circumscribing the disc B(center, radius), so
/// it contains the disc (conservative for "what might my sensor see"). Throws on radius < 0 or
/// sides < 3.
[[nodiscard]] geometry::Polygon DiscPolygon(const geometry::Vec2& center, double radius, int sides = 24);

/// A convex polygon containing the Minkowski sum P ⊕ B(0, distance) (each vertex replaced by
/// a circumscribed `sides`-gon, then the hull). Throws on distance < 0.
[[nodiscard]] geometry::Polygon ExpandPolygon(const geometry::Polygon& polygon, double distance, int sides = 16);

/// RegionMeetsCell(ExpandPolygon(polygon, distance, sides), cell) when two bounds settle it
/// without building the expansion C̃ (nullopt otherwise), so it is that predicate's value, bit
/// for bit. With s = 10⁻⁹ (1 + max |coordinate|), far above the rounding of either test:
///  - miss: an edge of `cell` has every vertex of `polygon` more than ρ + s beyond its line,
///    ρ = distance / cos(π / sides) the circumradius of the vertex gons: every vertex of C̃ is
///    a vertex of `polygon` plus an offset of length ρ, so that edge separates C̃ too;
///  - hit: a vertex of one lies within h = distance (1 − 10⁻⁶) − s of an edge of the other,
///    the vertices of `cell` involved (the edge's ends, or the vertex) within s inside every
///    edge line of `cell`: C̃ contains the disc of radius `distance` around every vertex of
///    `polygon` and is convex, so it holds the disc of radius ≥ distance − h around a point p
///    of `cell` (a convex combination of those vertices), which no edge of either separates.
[[nodiscard]] std::optional<bool> ExpandedPolygonMeetsIfClear(const geometry::Polygon& polygon, double distance, int sides,
                                                              const geometry::Polygon& cell);

/// RegionMeetsCell(DiscPolygon(center, radius, sides), cell) where the same bounds settle it
/// (the disc polygon holds B(center, radius) and lies within radius / cos(π / sides) of it),
/// nullopt otherwise.
[[nodiscard]] std::optional<bool> DiscPolygonMeetsIfClear(const geometry::Vec2& center, double radius, int sides,
                                                          const geometry::Polygon& cell);

}  // namespace cuvtrack::agent
