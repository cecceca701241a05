#pragma once
/// @file
/// Centralized oracle: the whole team's geometry computed in one place, and the brute-force
/// exchange set E(S) = {i : S ∩ C_i ≠ ∅} (Def. 5) over every cell. These exist for the
/// property suites, `--check-oracle` and the benchmarks, and as the reference FindExgSet
/// (Alg. 3) is verified against; no production path may call them (a robot learns its own
/// row locally, see core/agent/exchange_set.h for the predicates it shares with this oracle).

#include <cstdint>
#include <span>
#include <vector>

#include "core/geometry/environment.h"
#include "core/geometry/types.h"

namespace cuvtrack::oracle {

/// Brute force: ids[k] for every k with agent::RegionMeetsCell(region, cells[k]), ascending,
/// i.e. E(S) = {i : S ∩ C_i ≠ ∅} by testing every cell.
/// Throws std::invalid_argument when the spans differ in length.
[[nodiscard]] std::vector<std::int32_t> BruteForceExchangeSet(std::span<const int> ids,
                                                              std::span<const geometry::Polygon> cells,
                                                              const geometry::Polygon& region);

/// What the team looks like, computed centrally once: each robot's agent is then given only
/// its own row (its cell and its neighbour lists), which is what it would learn locally.
struct TeamGeometry {
  std::vector<int> ids;                               ///< Robot ids in input order.
  std::vector<geometry::Polygon> cuv;                 ///< Exact C_i against the whole team.
  std::vector<std::vector<std::int32_t>> voronoi_neighbors;  ///< The paper's N(i) (Prop. 1).
  std::vector<std::vector<std::int32_t>> overlap_neighbors;  ///< {j ≠ i : C_i ∩ C_j ≠ ∅}.
};

/// TeamGeometry from cells computed elsewhere (e.g. geometry::ComputeDiagram), with the
/// overlap lists of ComputeTeamGeometry (agent::CellsOverlap, tolerance 10⁻⁹ · diameter). The
/// lists are parallel to `ids`. Throws std::invalid_argument when their lengths differ.
[[nodiscard]] TeamGeometry MakeTeamGeometry(std::vector<int> ids, std::vector<geometry::Polygon> cuv,
                                            std::vector<std::vector<std::int32_t>> voronoi_neighbors,
                                            double environment_diameter);

/// Computes TeamGeometry: the cells and Voronoi neighbours of geometry::ComputeDiagram (the
/// whole-team cells, found through a point index, O(n log n) for a spread team). Overlap uses a tolerance of 10⁻⁹ · diam(E) so that touching cells
/// count as neighbours (extra edges only cost messages; a missing one could lose a robot).
/// Throws std::invalid_argument on an invalid team (geometry::ValidateRobots).
[[nodiscard]] TeamGeometry ComputeTeamGeometry(const geometry::Environment& environment,
                                               std::span<const geometry::RobotEstimate> robots);

}  // namespace cuvtrack::oracle
