#pragma once
/// @file
/// RapidCheck generators of environments and robot teams for the geometry properties: random
/// teams and the adversarial configurations of docs/design.md §3 (collinear robots, grid-aligned
/// positions, robots near walls, near-touching balls, ρ = 0, mixed ρ, clusters).

#include <cstddef>
#include <ostream>
#include <string>
#include <vector>

#include <rapidcheck.h>

#include "core/geometry/types.h"

namespace cuvtrack::properties {

using geometry::Polygon;
using geometry::RobotEstimate;
using geometry::Vec2;

/// Where the robots are put.
enum class Placement {
  kAny,        ///< One of the others, drawn per case.
  kUniform,    ///< Uniform in E.
  kCollinear,  ///< On one chord of E (axis-aligned, hence exactly collinear, or oblique), plus
               ///< occasionally one or two off-line robots.
  kGrid,       ///< Distinct points of an exact lattice inside an integer rectangle.
  kNearWalls,  ///< Within 1e-9 … 1e-2 · diam(E) of a wall, some next to corners.
  kClustered,  ///< Tight clusters plus a few lone robots (large, far-reaching cells).
};

/// How the uncertainty radii are chosen; nn_i is robot i's nearest-neighbour distance.
enum class RhoMode {
  kAny,           ///< One of the others, drawn per case.
  kZero,          ///< ρ = 0 for all: U_i is the Voronoi cell.
  kProportional,  ///< ρ_i = f_i · nn_i / 2, f_i ∈ [0, 0.95]: no two balls overlap.
  kEqual,         ///< One radius for all, below half the smallest spacing.
  kMixed,         ///< Per robot 0, 1e-9 · nn_i, or large (f_i ∈ [0.5, 0.99]).
  kOverlapping,   ///< f_i ∈ [0, 1.8]: some balls overlap (vacuous constraints, null CARs).
  kNearTouching,  ///< Proportional, then 1–4 pairs set to |ρ_i + ρ_j − ‖q̂_i − q̂_j‖| ∈ [1e-9, 1e-3]
                  ///< (mostly apart, some overlapping, rarely exactly touching).
};

/// One generated case: a convex environment (CCW) and a valid team (positions inside E and
/// pairwise distinct, ρ ≥ 0, ids unique but not equal to indices).
struct Scenario {
  std::string family;  ///< "placement/rho", for tags and failure reports.
  Polygon environment;
  std::vector<RobotEstimate> robots;
};

/// Prints the case as a `cuv cells` input file (17 significant digits), so that a failing case
/// can be pasted into a file and replayed.
void showValue(const Scenario& scenario, std::ostream& os);

/// Uniform in [lo, hi), independent of the RapidCheck size; shrinks towards lo.
[[nodiscard]] rc::Gen<double> GenUniform(double lo, double hi);

/// Uniform index in [0, n), independent of the size. Precondition: n > 0.
[[nodiscard]] rc::Gen<std::size_t> GenIndex(std::size_t n);

/// n distinct robot ids, sparse (gaps of 1–3, sometimes up to 1000) and in random order, never
/// equal to their indices throughout: generated teams list robots out of id order, so code
/// that uses the input order where the protocols demand ascending ids is exercised.
[[nodiscard]] rc::Gen<std::vector<int>> GenSparseIds(std::size_t n);

/// A rectangle or a random convex polygon (3–12 vertices on an ellipse), CCW.
[[nodiscard]] rc::Gen<Polygon> GenEnvironment();

/// Teams of min_robots … max_robots robots (the upper end grows with the RapidCheck size;
/// rarely fewer, but never fewer than two, when generated points coincide).
/// Preconditions: 2 ≤ min_robots ≤ max_robots.
[[nodiscard]] rc::Gen<Scenario> GenScenario(Placement placement = Placement::kAny, RhoMode rho = RhoMode::kAny,
                                            int max_robots = 60, int min_robots = 2);

/// True positions for property 4: one point of each ball B(q̂_j, ρ_j), uniform in the disc or,
/// half of the time, on its boundary circle (the extreme placements).
[[nodiscard]] rc::Gen<std::vector<Vec2>> GenTruePositions(const std::vector<RobotEstimate>& robots);

/// Diameter (largest vertex distance) of a polygon, computed here for the generators and the
/// properties' tolerances.
[[nodiscard]] double PolygonDiameter(const Polygon& polygon);

}  // namespace cuvtrack::properties
