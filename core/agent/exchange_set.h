#pragma once
/// @file
/// Exchange sets (Def. 5): E(S) = {i : S ∩ C_i ≠ ∅}, the brute-force oracle, the regions S the
/// protocols use (CUV cells, expanded cells, sensor discs), and the team geometry from which
/// each agent's local knowledge is taken.

#include <cstdint>
#include <span>
#include <vector>

#include "core/geometry/environment.h"
#include "core/geometry/types.h"

namespace cuvtrack::agent {

/// The one predicate every exchange-set computation uses: the closed convex polygons meet.
/// Sharing it is what makes "the protocol's set equals the brute-force set" a test of the
/// protocol rather than of rounding.
[[nodiscard]] bool RegionMeetsCell(const geometry::Polygon& region, const geometry::Polygon& cell);

/// Brute force: ids[k] for every k with RegionMeetsCell(region, cells[k]), ascending.
/// Throws std::invalid_argument when the spans differ in length.
[[nodiscard]] std::vector<std::int32_t> BruteForceExchangeSet(std::span<const int> ids,
                                                              std::span<const geometry::Polygon> cells,
                                                              const geometry::Polygon& region);

/// A convex polygon with `sides` ≥ 3 vertices circumscribing the disc B(center, radius), so
/// it contains the disc (conservative for "what might my sensor see"). Throws on radius < 0 or
/// sides < 3.
[[nodiscard]] geometry::Polygon DiscPolygon(const geometry::Vec2& center, double radius, int sides = 24);

/// A convex polygon containing the Minkowski sum P ⊕ B(0, distance) (each vertex replaced by
/// a circumscribed `sides`-gon, then the hull). Throws on distance < 0.
[[nodiscard]] geometry::Polygon ExpandPolygon(const geometry::Polygon& polygon, double distance, int sides = 16);

/// What the team looks like, computed centrally once: each robot's agent is then given only
/// its own row (its cell and its neighbour lists), which is what it would learn locally.
struct TeamGeometry {
  std::vector<int> ids;                               ///< Robot ids in input order.
  std::vector<geometry::Polygon> cuv;                 ///< Exact C_i against the whole team.
  std::vector<std::vector<std::int32_t>> voronoi_neighbors;  ///< The paper's N(i) (Prop. 1).
  std::vector<std::vector<std::int32_t>> overlap_neighbors;  ///< {j ≠ i : C_i ∩ C_j ≠ ∅}.
};

/// TeamGeometry from cells computed elsewhere (e.g. geometry::ComputeDiagram), with the
/// overlap lists of ComputeTeamGeometry (tolerance 1e-9 · diameter). The lists are parallel
/// to `ids`. Throws std::invalid_argument when their lengths differ.
[[nodiscard]] TeamGeometry MakeTeamGeometry(std::vector<int> ids, std::vector<geometry::Polygon> cuv,
                                            std::vector<std::vector<std::int32_t>> voronoi_neighbors,
                                            double environment_diameter);

/// Computes TeamGeometry. Overlap uses a tolerance of 1e-9 · diam(E) so that touching cells
/// count as neighbours (extra edges only cost messages; a missing one could lose a robot).
/// Throws std::invalid_argument on an invalid team (geometry::ValidateRobots).
[[nodiscard]] TeamGeometry ComputeTeamGeometry(const geometry::Environment& environment,
                                               std::span<const geometry::RobotEstimate> robots);

}  // namespace cuvtrack::agent
