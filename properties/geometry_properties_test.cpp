/// @file
/// The geometry claims of the paper (Sec. 2.3, 3.1, 3.2; Def. 1–4; Prop. 1) as RapidCheck
/// properties against the independent oracles of properties/oracles.h. 300 cases each by
/// default (testing/rapidcheck_defaults.cpp explains RC_PARAMS and how a failure replays).

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <limits>
#include <numbers>
#include <random>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "core/geometry/car.h"
#include "core/geometry/convex_polygon.h"
#include "core/geometry/cuv_cell.h"
#include "core/geometry/diagram.h"
#include "core/geometry/environment.h"
#include "core/geometry/uv_cell.h"
#include "core/geometry/voronoi.h"
#include "core/geometry/test/cuv_regression_teams.h"
#include "core/oracle/scan_diagram.h"
#include "properties/generators.h"
#include "properties/oracles.h"

namespace cuvtrack::properties {
namespace {

using geometry::CuvCell;
using geometry::Environment;

// ---- Small helpers ----

std::string Show(const Vec2& v) {
  std::ostringstream os;
  os << std::setprecision(17) << '[' << v.x() << ", " << v.y() << ']';
  return os.str();
}

std::string Show(const Polygon& polygon) {
  std::string out = "[";
  for (std::size_t k = 0; k < polygon.size(); ++k) out += (k ? ", " : "") + Show(polygon[k]);
  return out + "]";
}

/// A relative distance such as 3.2e-07, for failure messages.
std::string Relative(double distance, double diameter) {
  std::ostringstream os;
  os << std::setprecision(3) << std::scientific << distance / diameter << " diam";
  return os.str();
}

std::string Show(const std::vector<int>& ids) {
  std::string out = "{";
  for (std::size_t k = 0; k < ids.size(); ++k) out += (k ? ", " : "") + std::to_string(ids[k]);
  return out + "}";
}

/// Fails the case with a message built only on failure.
template <typename Describe>
void Require(bool ok, const Describe& describe) {
  if (!ok) RC_FAIL(describe());
}

/// A generator of uniform points for the many samples a case needs: seeded from one pick,
/// so samples stay cheap and do not take part in shrinking.
class Sampler {
 public:
  Sampler() : engine_(*rc::gen::arbitrary<std::uint64_t>()) {}

  double Uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(engine_); }

  /// Uniform in the box.
  Vec2 InBox(const Box& box) {
    const double x = Uniform(box.min.x(), box.max.x());  // x first: draws in a fixed order
    return {x, Uniform(box.min.y(), box.max.y())};
  }

  /// Uniform in a convex polygon, by rejection from its bounding box (its first vertex if the
  /// polygon is too thin to hit).
  Vec2 InPolygon(const Polygon& polygon) {
    const Box box = BoundingBox(polygon);
    for (int attempt = 0; attempt < 10000; ++attempt) {
      const Vec2 p = InBox(box);
      if (InsideConvex(polygon, p)) return p;
    }
    return polygon.front();
  }

  /// A point at most `radius` from c.
  Vec2 Near(const Vec2& c, double radius) {
    const double r = radius * std::sqrt(Uniform(0, 1));
    const double phi = Uniform(0, 2 * std::numbers::pi);
    return c + r * Vec2(std::cos(phi), std::sin(phi));
  }

 private:
  std::mt19937_64 engine_;
};

Box Grown(Box box, double margin) {
  box.min -= Vec2(margin, margin);
  box.max += Vec2(margin, margin);
  return box;
}

std::vector<int> IdsOf(const std::vector<RobotEstimate>& robots, const std::vector<std::size_t>& indices) {
  std::vector<int> ids;
  for (std::size_t k : indices) ids.push_back(robots[k].id);
  std::sort(ids.begin(), ids.end());
  return ids;
}

bool IsSubset(const std::vector<int>& sub, const std::vector<int>& super) {
  return std::includes(super.begin(), super.end(), sub.begin(), sub.end());
}

std::vector<int> Minus(const std::vector<int>& a, const std::vector<int>& b) {
  std::vector<int> out;
  std::set_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

/// Two distinct robot indices of a team of n ≥ 2 (the cells a case checks).
rc::Gen<std::vector<std::size_t>> GenTwoIndices(std::size_t n) {
  return rc::gen::exec([n] {
    const std::size_t first = *GenIndex(n);
    return std::vector<std::size_t>{first, (first + 1 + *GenIndex(n - 1)) % n};
  });
}

/// The robot of a near-touching pair: smallest |ρ_i + ρ_j − ‖q̂_i − q̂_j‖| over all pairs.
std::size_t MostNearlyTouching(const std::vector<RobotEstimate>& robots) {
  std::size_t best = 0;
  double best_gap = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < robots.size(); ++i)
    for (std::size_t j = 0; j < robots.size(); ++j) {
      if (i == j) continue;
      const double gap = std::abs((robots[i].position - robots[j].position).norm() - robots[i].rho - robots[j].rho);
      if (gap < best_gap) {
        best_gap = gap;
        best = i;
      }
    }
  return best;
}

// ---- Checks shared by several properties ----

/// C_i ⊇ U_i: every oracle boundary point (the inside end of each bisection, corners included)
/// and every sampled point satisfying Def. 1 lies in C_i up to 1e-12 · diam(E); so do the
/// vertices of V_i (V_i ⊆ U_i) and C_i lies in E.
void CheckContainsUvCell(const Scenario& s, const Environment& environment, std::size_t i, const Polygon& cell,
                         const UvBoundary& boundary, int samples) {
  const double diameter = environment.diameter();
  const double tolerance = 1e-12 * diameter;
  const auto require_in_cell = [&](const Vec2& x, const auto& what) {
    Require(InsideConvex(cell, x, tolerance), [&] {
      return what() + " lies " + Relative(SignedBoundaryDistance(cell, x), diameter) +
             " outside C_i = " + Show(cell);
    });
    Require(geometry::Contains(cell, x, tolerance),
            [&] { return "geometry::Contains rejects " + what() + " from C_i = " + Show(cell); });
  };
  for (const RayHit& hit : boundary.hits) {
    require_in_cell(hit.inside, [&] {
      return "U_i boundary point " + Show(hit.inside) + " (ray angle " + std::to_string(hit.angle) + ", stopped by " +
             (hit.label >= 0 ? "robot id " + std::to_string(s.robots[hit.label].id) : std::string("a wall")) + ")";
    });
  }
  const Polygon voronoi = geometry::ComputeVoronoiCell(environment, s.robots, i).polygon;
  for (const Vec2& v : voronoi) require_in_cell(v, [&] { return "Voronoi vertex " + Show(v); });
  for (const Vec2& v : cell)
    Require(InsideConvex(environment.polygon(), v, tolerance), [&] { return "C_i vertex " + Show(v) + " outside E"; });

  Sampler sampler;
  const Box near_cell = Grown(BoundingBox(boundary.hull), 0.05 * diameter);
  for (int k = 0; k < samples; ++k) {
    const Vec2 x = k % 2 == 0 ? sampler.InBox(near_cell) : sampler.InPolygon(environment.polygon());
    if (InUvCell(environment.polygon(), s.robots, i, x))
      require_in_cell(x, [&] { return "sampled point " + Show(x) + " satisfying Def. 1"; });
  }
}

/// Largest distance between two boundary samples stopped by robot index `label`.
double BoundaryStretch(const UvBoundary& boundary, int label) {
  double stretch = 0.0;
  std::vector<Vec2> points;
  for (const RayHit& hit : boundary.hits)
    if (hit.label == label) points.push_back(hit.inside);
  for (std::size_t a = 0; a < points.size(); ++a)
    for (std::size_t b = a + 1; b < points.size(); ++b) stretch = std::max(stretch, (points[a] - points[b]).norm());
  return stretch;
}

/// Tightness: Hausdorff distance between C_i and the oracle's hull of ∂U_i samples, both ways,
/// within 1e-6 · diam(E). The oracle shoots rays at every vertex of C_i as well, so a vertex
/// of C_i that really is a corner of U_i is met by its own ray; a spurious vertex is not, and
/// a corner missing from C_i shows up as a switch between two rays. Also every robot seen
/// stopping a ray is reported as a CUV neighbour.
void CheckTight(const Scenario& s, const Environment& environment, std::size_t i, const CuvCell& cell,
                const UvBoundary& boundary) {
  const double tolerance = 1e-6 * environment.diameter();
  double outside = 0.0;
  Vec2 worst = s.robots[i].position;
  for (const RayHit& hit : boundary.hits) {
    const double d = DistanceToConvex(cell.polygon, hit.inside);
    if (d > outside) {
      outside = d;
      worst = hit.inside;
    }
  }
  Require(outside <= tolerance, [&] {
    return "conv(U_i) reaches " + Relative(outside, environment.diameter()) + " beyond C_i at " +
           Show(worst) + "; C_i = " + Show(cell.polygon);
  });
  for (const Vec2& v : cell.polygon) {
    const double d = DistanceToConvex(boundary.hull, v);
    Require(d <= tolerance, [&] {
      return "C_i vertex " + Show(v) + " lies " + Relative(d, environment.diameter()) +
             " outside conv(U_i) (oracle hull " + Show(boundary.hull) + ")";
    });
  }
  // Balls touching up to rounding make a bite of zero width: whether it is "on ∂U_i" is then
  // decided by the last bit, differently here and in the implementation. Def. 3 asks for a UV
  // edge on ∂U_i; like a Voronoi edge it must have positive length, and a stretch of boundary
  // shorter than a few times the cell's resolution (tolerance_fraction · diam(E), within which
  // corners are merged and accepted) cannot be told from a point, so robots seen only along a
  // shorter stretch are not required.
  std::vector<std::size_t> clear_cut;
  for (std::size_t j : boundary.active_robots) {
    const double gap = (s.robots[j].position - s.robots[i].position).norm() - s.robots[i].rho - s.robots[j].rho;
    if (gap > 1e-12 * environment.diameter() &&
        BoundaryStretch(boundary, static_cast<int>(j)) >
            20.0 * geometry::CuvOptions{}.tolerance_fraction * environment.diameter())
      clear_cut.push_back(j);
  }
  const std::vector<int> seen = IdsOf(s.robots, clear_cut);
  Require(IsSubset(seen, cell.cuv_neighbors), [&] {
    return "robots " + Show(seen) + " stop rays on ∂U_i but cuv_neighbors = " + Show(cell.cuv_neighbors);
  });
}

/// Properties 2 and 3 together for one robot.
void CheckCellExact(const Scenario& s, std::size_t i, int samples) {
  const Environment environment(s.environment);
  const CuvCell cell = geometry::ComputeCuvCell(environment, s.robots, i);
  const UvBoundary boundary = SampleUvBoundary(environment.polygon(), s.robots, i, cell.polygon);
  CheckContainsUvCell(s, environment, i, cell.polygon, boundary, samples);
  CheckTight(s, environment, i, cell, boundary);
}

// ---- Property 1: Voronoi cells partition E ----

RC_GTEST_PROP(GeometryProperties, VoronoiCellsPartitionEnvironment, ()) {
  const Scenario s = *GenScenario();
  const Environment environment(s.environment);
  const double diameter = environment.diameter();
  const double area = ShoelaceArea(environment.polygon());
  std::vector<geometry::VoronoiCell> cells;
  for (std::size_t i = 0; i < s.robots.size(); ++i) cells.push_back(geometry::ComputeVoronoiCell(environment, s.robots, i));

  double total = 0.0;
  for (const auto& cell : cells) total += ShoelaceArea(cell.polygon);
  RC_ASSERT(std::abs(total - area) <= 1e-9 * area);

  double overlap = 0.0;
  for (std::size_t i = 0; i < cells.size(); ++i)
    for (std::size_t j = i + 1; j < cells.size(); ++j) {
      const Polygon both = ClipConvex(cells[i].polygon, cells[j].polygon);
      if (both.size() >= 3) overlap += std::abs(ShoelaceArea(both));
    }
  RC_ASSERT(overlap <= 1e-9 * area);

  // Nearest-site sampling, uniform and next to every Voronoi vertex.
  Sampler sampler;
  std::vector<Vec2> points;
  for (int k = 0; k < 1000; ++k) points.push_back(sampler.InPolygon(environment.polygon()));
  for (const auto& cell : cells)
    for (const Vec2& v : cell.polygon) points.push_back(sampler.Near(v, 1e-6 * diameter));
  for (const Vec2& x : points) {
    if (!InsideConvex(environment.polygon(), x)) continue;
    const std::size_t k = NearestSite(s.robots, x);
    const double lead = SecondNearestDistance(s.robots, k, x) - (x - s.robots[k].position).norm();
    if (lead <= 1e-9 * diameter) continue;  // a tie up to rounding: either cell may own x
    const auto where = [&] { return Show(x) + " (nearest to robot id " + std::to_string(s.robots[k].id) + ")"; };
    Require(InsideConvex(cells[k].polygon, x, 1e-9 * diameter), [&] { return where() + " lies outside its cell"; });
    Require(geometry::Contains(cells[k].polygon, x, 1e-9 * diameter), [&] {
      return "geometry::Contains rejects " + where() + " from its own Voronoi cell " + Show(cells[k].polygon);
    });
    for (std::size_t j = 0; j < cells.size(); ++j)  // ‖x − q̂_j‖ − ‖x − q̂_k‖ is 2-Lipschitz
      Require(j == k || SignedBoundaryDistance(cells[j].polygon, x) >= lead / 2 - 1e-9 * diameter, [&] {
        return where() + " lies closer than half its lead to the cell of robot id " + std::to_string(s.robots[j].id);
      });
  }

  // Neighbour sets are symmetric and neighbours' cells touch.
  for (std::size_t i = 0; i < cells.size(); ++i)
    for (std::size_t j = 0; j < cells.size(); ++j) {
      if (!std::binary_search(cells[i].neighbors.begin(), cells[i].neighbors.end(), s.robots[j].id)) continue;
      RC_ASSERT(std::binary_search(cells[j].neighbors.begin(), cells[j].neighbors.end(), s.robots[i].id));
      RC_ASSERT(ConvexDistance(cells[i].polygon, cells[j].polygon) <= 1e-9 * diameter);
    }
}

// ---- Property 2: C_i ⊇ U_i ----

RC_GTEST_PROP(GeometryProperties, CuvCellContainsUvCell, ()) {
  const Scenario s = *GenScenario();
  const Environment environment(s.environment);
  for (std::size_t i : *GenTwoIndices(s.robots.size())) {
    const CuvCell cell = geometry::ComputeCuvCell(environment, s.robots, i);
    const UvBoundary boundary = SampleUvBoundary(environment.polygon(), s.robots, i, cell.polygon);
    CheckContainsUvCell(s, environment, i, cell.polygon, boundary, 4000);
  }
}

// ---- The containment oracle, checked against the definition it stands for ----

/// Def. 1 says U_i is the union over placements p_j ∈ B(q̂_j, ρ_j) of i's Voronoi cell. For a
/// point x one placement decides: i at the point of its ball nearest x, every other robot at
/// the point of its ball farthest from x (any other placement only brings the others closer or
/// i farther). So x ∈ U_i exactly when x is nearest to i in that placement; and for any
/// placement at all, x nearest to i implies x ∈ U_i. Both the oracle's SatisfiesUv (which
/// the containment properties trust) and the core's IsInUvCell must agree with the placements,
/// wherever the margin exceeds rounding (1e-9 · diam(E)).
RC_GTEST_PROP(GeometryProperties, UvPredicatesMatchTheUnionOfVoronoiCells, ()) {
  const Scenario s = *GenScenario();
  const Environment environment(s.environment);
  const double margin = 1e-9 * environment.diameter();
  const std::size_t i = *GenIndex(s.robots.size());
  const RobotEstimate& self = s.robots[i];
  double spread = 0.0;
  for (const RobotEstimate& r : s.robots) spread = std::max(spread, (r.position - self.position).norm() + r.rho);
  Sampler sampler;
  int decided_in = 0;
  int decided_out = 0;
  for (int k = 0; k < 600; ++k) {
    const Vec2 x = k % 2 == 0 ? sampler.Near(self.position, 0.3 * spread) : sampler.InPolygon(environment.polygon());
    // The deciding placement, written out as points.
    std::vector<Vec2> placement;
    for (std::size_t j = 0; j < s.robots.size(); ++j) {
      const RobotEstimate& r = s.robots[j];
      const Vec2 away = x - r.position;
      const double d = away.norm();
      if (j == i) {
        placement.push_back(d <= r.rho ? x : Vec2(r.position + (r.rho / d) * away));
      } else {
        placement.push_back(d == 0.0 ? Vec2(r.position + Vec2(r.rho, 0.0)) : Vec2(r.position - (r.rho / d) * away));
      }
    }
    double slack = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < s.robots.size(); ++j)
      if (j != i) slack = std::min(slack, (x - placement[j]).norm() - (x - placement[i]).norm());
    if (std::abs(slack) > margin) {
      const bool in_union = slack > 0.0;
      (in_union ? decided_in : decided_out) += 1;
      RC_ASSERT(SatisfiesUv(s.robots, i, x) == in_union);
      const bool in_environment = environment.Contains(x);
      RC_ASSERT(geometry::IsInUvCell(environment, x, i, s.robots) == (in_union && in_environment));
    }
    // Any placement: a point nearest to i there lies in U_i.
    std::vector<RobotEstimate> placed = s.robots;
    for (RobotEstimate& r : placed) r.position = sampler.Near(r.position, r.rho);
    if (SecondNearestDistance(placed, i, x) - (x - placed[i].position).norm() > margin) RC_ASSERT(SatisfiesUv(s.robots, i, x));
  }
  RC_CLASSIFY(decided_in > 0 && decided_out > 0, "points decided both ways");
}

// ---- Property 3: C_i = conv(U_i) within 1e-6 · diam(E), both ways ----

RC_GTEST_PROP(GeometryProperties, CuvCellIsTight, ()) {
  const Scenario s = *GenScenario();
  const Environment environment(s.environment);
  for (std::size_t i : *GenTwoIndices(s.robots.size())) {
    const CuvCell cell = geometry::ComputeCuvCell(environment, s.robots, i);
    const UvBoundary boundary = SampleUvBoundary(environment.polygon(), s.robots, i, cell.polygon);
    CheckTight(s, environment, i, cell, boundary);
  }
}

// ---- Property 4: coverage under uncertainty ----

/// Wherever the robots truly are inside their balls, every point of E lies in the CUV cell of
/// its truly nearest robot: ‖x − q̂_k‖ − ρ_k ≤ ‖x − q_k‖ ≤ ‖x − q_j‖ ≤ ‖x − q̂_j‖ + ρ_j.
RC_GTEST_PROP(GeometryProperties, TrueNearestRobotsCuvCellCoversEveryPoint, ()) {
  const Scenario s = *GenScenario();
  const std::vector<Vec2> truth = *GenTruePositions(s.robots);
  const Environment environment(s.environment);
  const double tolerance = 1e-12 * environment.diameter();
  const std::vector<geometry::RobotCells> diagram = geometry::ComputeDiagram(environment, s.robots, 0.0);

  std::vector<RobotEstimate> true_sites = s.robots;
  for (std::size_t k = 0; k < truth.size(); ++k) true_sites[k].position = truth[k];
  Sampler sampler;
  std::vector<Vec2> points;
  for (int k = 0; k < 2000; ++k) points.push_back(sampler.InPolygon(environment.polygon()));
  for (const auto& cells : diagram)
    for (const Vec2& v : cells.cuv) points.push_back(sampler.Near(v, 1e-3 * environment.diameter()));
  for (const Vec2& x : points) {
    if (!InsideConvex(environment.polygon(), x)) continue;
    const std::size_t k = NearestSite(true_sites, x);
    Require(InsideConvex(diagram[k].cuv, x, tolerance), [&] {
      return Show(x) + " is nearest to robot id " + std::to_string(s.robots[k].id) + " truly at " + Show(truth[k]) +
             " but lies " + Relative(SignedBoundaryDistance(diagram[k].cuv, x), environment.diameter()) +
             " outside its CUV cell " + Show(diagram[k].cuv);
    });
  }
}

// ---- Property 5: CAR separation ----

/// M_i ⊆ V_i at depth b_i + b_buffer from ∂V_i (and no deeper point of V_i is missing), so
/// dist(M_i, M_j) ≥ b_i + b_j + 2 b_buffer and robots whose estimates lie in their CARs have
/// disjoint balls. Robots whose ball overlaps another have no CAR.
RC_GTEST_PROP(GeometryProperties, CarsSeparateTheBalls, ()) {
  const Scenario s = *GenScenario();
  const Environment environment(s.environment);
  const double diameter = environment.diameter();
  const double tolerance = 1e-9 * diameter;
  const double spacing = std::sqrt(ShoelaceArea(environment.polygon()) / static_cast<double>(s.robots.size()));
  const double b_buffer = *rc::gen::element(0.0, 1.0) * *GenUniform(0.0, 0.3) * spacing;
  const std::vector<geometry::RobotCells> diagram = geometry::ComputeDiagram(environment, s.robots, b_buffer);

  Sampler sampler;
  std::vector<Vec2> placed(s.robots.size());
  for (std::size_t i = 0; i < diagram.size(); ++i) {
    const auto& cells = diagram[i];
    if (!cells.ball_overlaps.empty()) RC_ASSERT(!cells.car.has_value());
    if (!cells.car) continue;
    const Polygon& car = *cells.car;
    const double depth = s.robots[i].rho + b_buffer;
    for (const Vec2& v : car) {
      RC_ASSERT(DistanceToConvex(cells.voronoi, v) <= tolerance);
      RC_ASSERT(SignedBoundaryDistance(cells.voronoi, v) <= -depth + tolerance);
    }
    for (int k = 0; k < 200; ++k) {  // every point of V_i at depth ≥ b_i + b_buffer is in M_i
      const Vec2 x = sampler.InPolygon(cells.voronoi);
      if (SignedBoundaryDistance(cells.voronoi, x) <= -depth - tolerance) RC_ASSERT(InsideConvex(car, x, tolerance));
    }
    // Some estimate inside the CAR: a vertex or a random convex combination of three.
    const auto pick = [&] { return car[static_cast<std::size_t>(sampler.Uniform(0, 1) * car.size()) % car.size()]; };
    const double w1 = sampler.Uniform(0, 1);
    const double w2 = sampler.Uniform(0, 1 - w1);
    placed[i] = sampler.Uniform(0, 1) < 0.3 ? pick() : Vec2(w1 * pick() + w2 * pick() + (1 - w1 - w2) * pick());
  }
  for (std::size_t i = 0; i < diagram.size(); ++i)
    for (std::size_t j = i + 1; j < diagram.size(); ++j) {
      if (!diagram[i].car || !diagram[j].car) continue;
      const double needed = s.robots[i].rho + s.robots[j].rho + 2 * b_buffer;
      RC_ASSERT(ConvexDistance(*diagram[i].car, *diagram[j].car) >= needed - tolerance);
      RC_ASSERT((placed[i] - placed[j]).norm() >= s.robots[i].rho + s.robots[j].rho - tolerance);
    }
}

// ---- Property 6: Prop. 1 of the paper (CUV neighbours = Voronoi neighbours) is false ----

/// Whatever the team, the paper's cell (Voronoi neighbours only) contains the exact cell; it
/// equals it unless some CUV neighbour is not a Voronoi neighbour (Prop. 1 fails), and then
/// the exact cell is still conv(U_i) while a paper cell measurably larger is not.
RC_GTEST_PROP(GeometryProperties, ExactCellHandlesProp1Counterexamples, ()) {
  const Scenario s = *GenScenario();
  const std::size_t i = *GenIndex(s.robots.size());
  const Environment environment(s.environment);
  const double diameter = environment.diameter();
  const CuvCell exact = geometry::ComputeCuvCell(environment, s.robots, i);
  const CuvCell paper = geometry::ComputePaperCuvCell(environment, s.robots, i);
  const std::vector<int> voronoi = geometry::ComputeVoronoiCell(environment, s.robots, i).neighbors;

  RC_ASSERT(DirectedHausdorffConvex(exact.polygon, paper.polygon) <= 1e-8 * diameter);
  const std::vector<int> hidden = Minus(exact.cuv_neighbors, voronoi);
  RC_TAG(hidden.empty() ? "Prop. 1 holds here" : "CUV neighbour that is not a Voronoi neighbour");
  if (hidden.empty()) {
    RC_ASSERT(HausdorffConvex(exact.polygon, paper.polygon) <= 1e-8 * diameter);
    return;
  }
  const UvBoundary boundary = SampleUvBoundary(environment.polygon(), s.robots, i, exact.polygon);
  CheckContainsUvCell(s, environment, i, exact.polygon, boundary, 1000);
  CheckContainsUvCell(s, environment, i, paper.polygon, boundary, 1000);
  CheckTight(s, environment, i, exact, boundary);
  const double extra_area = ShoelaceArea(paper.polygon) - ShoelaceArea(exact.polygon);
  if (extra_area > 1e-6 * ShoelaceArea(environment.polygon())) {
    RC_TAG("paper cell measurably larger");
    RC_ASSERT(DirectedHausdorffConvex(paper.polygon, boundary.hull) > 1e-8 * diameter);
  }
}

/// Teams for the search: 3–4 robots, radii up to 0.95 of half the spacing.
rc::Gen<Scenario> GenSmallTeam() { return GenScenario(Placement::kAny, RhoMode::kProportional, 4, 3); }

/// A RapidCheck search for a counterexample to Prop. 1 among teams of 3–4 robots: a case
/// where the paper's cell exceeds the exact one by more than 1 % of its area. Finding one is
/// the expected outcome, and the case is printed (unshrunk: shrinking only drifts towards
/// the 1 % threshold); Prop1MinimalCounterexample below is the fixed, hand-made one.
TEST(GeometryProperties, Prop1IsFalsifiable) {
  rc::detail::TestParams params = rc::detail::configuration().testParams;
  params.disableShrinking = true;
  params.maxSuccess = std::max(params.maxSuccess, 300);  // a search, whatever RC_PARAMS asks
  rc::detail::TestMetadata metadata;
  metadata.id = metadata.description = "Prop. 1 (searching for a counterexample)";
  const rc::detail::TestResult result = rc::detail::checkTestable(
      [] {
        const Scenario s = *GenSmallTeam();
        RC_PRE(s.robots.size() >= 3);
        const std::size_t i = *GenIndex(s.robots.size());
        const Environment environment(s.environment);
        const CuvCell exact = geometry::ComputeCuvCell(environment, s.robots, i);
        const CuvCell paper = geometry::ComputePaperCuvCell(environment, s.robots, i);
        RC_LOG() << "robot index " << i << ": Voronoi neighbours "
                 << Show(geometry::ComputeVoronoiCell(environment, s.robots, i).neighbors) << ", CUV neighbours "
                 << Show(exact.cuv_neighbors) << ", area(paper) = " << ShoelaceArea(paper.polygon)
                 << ", area(exact) = " << ShoelaceArea(exact.polygon) << '\n';
        RC_ASSERT(ShoelaceArea(paper.polygon) <= 1.01 * ShoelaceArea(exact.polygon));
      },
      metadata, params);
  ASSERT_TRUE(result.is<rc::detail::FailureResult>()) << "no counterexample to Prop. 1 found";
  std::cout << "Prop. 1 is false; a counterexample (expected):\n";
  rc::detail::printResultMessage(result, std::cout);
  std::cout << '\n';
}

/// The minimal counterexample (3 robots; with 2 the other robot is always a Voronoi
/// neighbour). E = [−10, 10]², q̂ = (0, 0), (2, 0), (4, 0), ρ = 0.1, 0.8, 0.1. Robot 1
/// separates V_0 from V_2 (V_0 = [−10, 1] × [−10, 10], 220 m²), yet off the axis robot 2's
/// branch cuts U_0: (3, 10) satisfies robot 1's constraint (10.440 − 10.050 ≤ 0.9) and
/// violates robot 2's (10.440 − 10.050 > 0.2). conv(U_0) = [−10, 2.5105] × [−10, 10]
/// (250.21 m²); the paper's cell, built from robot 1 alone, reaches x = 6.0591 (321.18 m²,
/// 28 % too large, 3.55 m beyond conv(U_0)).
TEST(GeometryProperties, Prop1MinimalCounterexample) {
  const Environment environment({{-10, -10}, {10, -10}, {10, 10}, {-10, 10}});
  const std::vector<RobotEstimate> robots{{0, {0, 0}, 0.1}, {1, {2, 0}, 0.8}, {2, {4, 0}, 0.1}};
  const CuvCell exact = geometry::ComputeCuvCell(environment, robots, 0);
  const CuvCell paper = geometry::ComputePaperCuvCell(environment, robots, 0);
  const geometry::VoronoiCell voronoi = geometry::ComputeVoronoiCell(environment, robots, 0);

  EXPECT_EQ(voronoi.neighbors, (std::vector<int>{1}));
  EXPECT_EQ(exact.cuv_neighbors, (std::vector<int>{1, 2}));
  EXPECT_NEAR(ShoelaceArea(exact.polygon), 250.2103, 1e-3);
  EXPECT_NEAR(ShoelaceArea(paper.polygon), 321.1817, 1e-3);

  const UvBoundary boundary = SampleUvBoundary(environment.polygon(), robots, 0, exact.polygon);
  EXPECT_LE(HausdorffConvex(exact.polygon, boundary.hull), 1e-6 * environment.diameter());
  EXPECT_NEAR(DirectedHausdorffConvex(paper.polygon, boundary.hull), 3.5486, 1e-3);
  EXPECT_LE(DirectedHausdorffConvex(boundary.hull, paper.polygon), 1e-9 * environment.diameter());
}

// ---- Property 7: locality ----

/// The local discovery rule gives the cell of the whole team, whether the range query returns
/// exactly the robots in range or more.
RC_GTEST_PROP(GeometryProperties, LocalCellEqualsGlobalCell, ()) {
  const Scenario s = *GenScenario();
  const std::size_t i = *GenIndex(s.robots.size());
  const Environment environment(s.environment);
  const double diameter = environment.diameter();
  const double initial_radius = *rc::gen::element(0.0, 1.0) * *GenUniform(0.0, 1.0) * diameter;
  std::vector<bool> always_returned(s.robots.size(), false);
  if (*rc::gen::element(false, true))
    for (std::size_t j = 0; j < s.robots.size(); ++j) always_returned[j] = *rc::gen::element(false, true);

  const RobotEstimate& self = s.robots[i];
  int queries = 0;
  const geometry::NeighborhoodQuery query = [&](double radius) {
    ++queries;
    std::vector<RobotEstimate> found;
    for (std::size_t j = 0; j < s.robots.size(); ++j)
      if (j != i && (always_returned[j] || (s.robots[j].position - self.position).norm() <= radius))
        found.push_back(s.robots[j]);
    return found;
  };
  const geometry::LocalCuvCell local = geometry::ComputeLocalCuvCell(environment, self, query, initial_radius);
  const CuvCell global = geometry::ComputeCuvCell(environment, s.robots, i);

  RC_ASSERT(local.rounds == queries);
  RC_ASSERT(local.cell.cuv_neighbors == global.cuv_neighbors);
  RC_ASSERT(local.cell.ball_overlaps == global.ball_overlaps);
  RC_ASSERT(HausdorffConvex(local.cell.polygon, global.polygon) <= 1e-12 * diameter);
  for (const RobotEstimate& r : s.robots)
    if (std::binary_search(global.cuv_neighbors.begin(), global.cuv_neighbors.end(), r.id))
      RC_ASSERT((r.position - self.position).norm() <= local.discovery_radius);
}

/// The local rule with the shaping-disc query gives the radius rule's cell bit for bit, from any
/// starting polygon, whether the region query returns exactly the robots in the discs or more.
RC_GTEST_PROP(GeometryProperties, RegionCellEqualsRadiusCell, ()) {
  const Scenario s = *GenScenario();
  const std::size_t i = *GenIndex(s.robots.size());
  const Environment environment(s.environment);
  const double initial_radius = *rc::gen::element(0.0, 1.0) * *GenUniform(0.0, 1.0) * environment.diameter();
  std::vector<bool> always_returned(s.robots.size(), false);
  if (*rc::gen::element(false, true))
    for (std::size_t j = 0; j < s.robots.size(); ++j) always_returned[j] = *rc::gen::element(false, true);

  const RobotEstimate& self = s.robots[i];
  const auto wanted = [&](std::size_t j, std::span<const geometry::Disc> discs) {
    const double distance = (s.robots[j].position - self.position).norm();
    if (always_returned[j] || distance <= self.rho + s.robots[j].rho) return true;
    return std::any_of(discs.begin(), discs.end(), [&](const geometry::Disc& d) {
      return (s.robots[j].position - d.centre).norm() <= d.radius;
    });
  };
  const auto in_disc = [&](std::size_t j, const geometry::Disc& d) { return (s.robots[j].position - d.centre).norm() <= d.radius; };
  const geometry::RegionQuery region = [&](std::span<const geometry::Disc> discs, const geometry::Disc& within) {
    std::vector<RobotEstimate> found;
    for (std::size_t j = 0; j < s.robots.size(); ++j)
      if (j != i && (wanted(j, {}) || (in_disc(j, within) && wanted(j, discs)))) found.push_back(s.robots[j]);
    return found;
  };
  const geometry::NeighborhoodQuery radius = [&](double r) {
    const geometry::Disc disc{self.position, r};
    return region({&disc, 1}, disc);
  };
  // Start from V_i (its Voronoi neighbours), from E (everyone), or from a square of the
  // initial radius about q̂_i (maybe nobody).
  Polygon start = environment.polygon();
  switch (*rc::gen::inRange(0, 3)) {
    case 0: start = geometry::ComputeVoronoiCell(environment, s.robots, i).polygon; break;
    case 1: break;
    default:
      for (const Vec2& corner : {Vec2(-1, -1), Vec2(1, -1), Vec2(1, 1), Vec2(-1, 1)})
        start.push_back(self.position + initial_radius * corner);
      start.erase(start.begin(), start.end() - 4);
  }
  const geometry::LocalCuvCell sharp = geometry::ComputeLocalCuvCellInRegion(environment, self, region, start);
  const geometry::LocalCuvCell wide = geometry::ComputeLocalCuvCell(environment, self, radius, initial_radius);
  RC_ASSERT(sharp.cell.polygon == wide.cell.polygon);
  RC_ASSERT(sharp.cell.cuv_neighbors == wide.cell.cuv_neighbors);
  RC_ASSERT(sharp.cell.ball_overlaps == wide.cell.ball_overlaps);
  RC_ASSERT(sharp.discovery_radius == wide.discovery_radius);
}

/// The point-index diagram (kd-tree, Voronoi ring search, shaping-disc local rule) is the
/// team-scan diagram bit for bit; half of the cases first empty one side of a random line, so
/// that cells reach far across an empty region.
RC_GTEST_PROP(GeometryProperties, IndexedDiagramEqualsScan, ()) {
  Scenario s = *GenScenario();
  if (*rc::gen::element(false, true)) {
    const double angle = *GenUniform(0.0, 2.0 * std::numbers::pi);
    const Vec2 normal(std::cos(angle), std::sin(angle));
    const Vec2 through = s.robots[*GenIndex(s.robots.size())].position;
    std::vector<RobotEstimate> kept;
    for (const RobotEstimate& r : s.robots)
      if (normal.dot(r.position - through) <= 0.0) kept.push_back(r);
    if (kept.size() >= 2) s.robots = std::move(kept);
  }
  const Environment environment(s.environment);
  const double b_buffer = *rc::gen::element(0.0, 0.01) * environment.diameter();
  const std::vector<geometry::RobotCells> indexed = geometry::ComputeDiagram(environment, s.robots, b_buffer);
  const std::vector<geometry::RobotCells> scan = oracle::ComputeDiagramByScan(environment, s.robots, b_buffer);
  RC_ASSERT(indexed.size() == scan.size());
  for (std::size_t k = 0; k < scan.size(); ++k) {
    RC_ASSERT(indexed[k].voronoi == scan[k].voronoi);
    RC_ASSERT(indexed[k].voronoi_neighbors == scan[k].voronoi_neighbors);
    RC_ASSERT(indexed[k].cuv == scan[k].cuv);
    RC_ASSERT(indexed[k].cuv_neighbors == scan[k].cuv_neighbors);
    RC_ASSERT(indexed[k].ball_overlaps == scan[k].ball_overlaps);
    RC_ASSERT(indexed[k].car == scan[k].car);
    RC_ASSERT(indexed[k].discovery_radius == scan[k].discovery_radius);
  }
}

/// Where the local rule starts does not change the cells: ComputeRobotCellsFrom is
/// ComputeRobotCells bit for bit from the robot's own cell (what a robot passes: last epoch's,
/// nearly the same), a neighbour's cell (not around q̂_i), E (everyone), a small square
/// anywhere in E (maybe nobody) or nothing (V_i).
RC_GTEST_PROP(GeometryProperties, RobotCellsDoNotDependOnTheDiscoveryStart, ()) {
  const Scenario s = *GenScenario();
  const std::size_t i = *GenIndex(s.robots.size());
  const Environment environment(s.environment);
  const double b_buffer = *rc::gen::element(0.0, 0.01) * environment.diameter();
  const geometry::RobotCells reference = geometry::ComputeRobotCells(environment, s.robots, i, b_buffer);
  Polygon start;
  switch (*rc::gen::inRange(0, 5)) {
    case 0: start = reference.cuv; break;
    case 1: start = geometry::ComputeRobotCells(environment, s.robots, *GenIndex(s.robots.size()), b_buffer).cuv; break;
    case 2: start = environment.polygon(); break;
    case 3: {
      const Box box = BoundingBox(environment.polygon());
      const double x = *GenUniform(box.min.x(), box.max.x());
      const double y = *GenUniform(box.min.y(), box.max.y());
      const Vec2 centre(x, y);
      const double half = *GenUniform(1e-3, 0.1) * environment.diameter();
      for (const Vec2& corner : {Vec2(-1, -1), Vec2(1, -1), Vec2(1, 1), Vec2(-1, 1)}) start.push_back(centre + half * corner);
      break;
    }
    default: break;
  }
  const geometry::RobotCells from = geometry::ComputeRobotCellsFrom(environment, s.robots, i, start, b_buffer);
  RC_ASSERT(from.voronoi == reference.voronoi);
  RC_ASSERT(from.cuv == reference.cuv);
  RC_ASSERT(from.cuv_neighbors == reference.cuv_neighbors);
  RC_ASSERT(from.ball_overlaps == reference.ball_overlaps);
  RC_ASSERT(from.car == reference.car);
  RC_ASSERT(from.discovery_radius == reference.discovery_radius);
}

// ---- Degenerate cases of docs/design.md §3 ----

/// ρ = 0: U_i is the Voronoi cell, so the CUV cell and neighbours are the Voronoi ones.
RC_GTEST_PROP(GeometryProperties, ZeroRadiiGiveVoronoiCells, ()) {
  const Scenario s = *GenScenario(Placement::kAny, RhoMode::kZero);
  const std::size_t i = *GenIndex(s.robots.size());
  const Environment environment(s.environment);
  const CuvCell cell = geometry::ComputeCuvCell(environment, s.robots, i);
  const geometry::VoronoiCell voronoi = geometry::ComputeVoronoiCell(environment, s.robots, i);
  // The documented bound, (1 + √2) · tolerance_fraction · diam(E): a corner kept within the
  // tolerance, then the square dilation.
  RC_ASSERT(HausdorffConvex(cell.polygon, voronoi.polygon) <=
            geometry::CuvOptions{}.hausdorff_fraction() * environment.diameter());
  Require(cell.cuv_neighbors == voronoi.neighbors, [&] {
    return "cuv_neighbors " + Show(cell.cuv_neighbors) + " != Voronoi neighbours " + Show(voronoi.neighbors);
  });
}

/// a ≈ c: the robot of the most nearly touching pair (a root pair about to merge, a corner
/// easily lost to a discriminant rounding negative).
RC_GTEST_PROP(GeometryProperties, NearTouchingBallsCellIsExact, ()) {
  const Scenario s = *GenScenario(Placement::kAny, RhoMode::kNearTouching);
  CheckCellExact(s, MostNearlyTouching(s.robots), 2000);
}

/// Collinear (exactly or up to rounding) foci: the singular 2×2 systems.
RC_GTEST_PROP(GeometryProperties, CollinearTeamsCellIsExact, ()) {
  const Scenario s = *GenScenario(Placement::kCollinear);
  CheckCellExact(s, *GenIndex(s.robots.size()), 2000);
}

/// The teams the deep searches found (core/geometry/test/cuv_regression_teams.h) against the
/// sampling oracles: finding 34's cell contains U_i and is tight; the ρ = 0 team whose cell is
/// 2.37 × the tolerance from V_i stays within the documented (1 + √2).
RC_GTEST_PROP(GeometryProperties, FindingTeamsMeetTheOracles, ()) {
  const geometry::test::RegressionTeam needle = geometry::test::NeedleIntoACorner();
  CheckCellExact(Scenario{"finding-34", needle.environment, needle.robots}, *GenIndex(needle.robots.size()), 200);
  const geometry::test::RegressionTeam parallel = geometry::test::NearlyParallelBisectors();
  const Environment environment(parallel.environment);
  for (std::size_t i = 0; i < parallel.robots.size(); ++i) {
    const CuvCell cell = geometry::ComputeCuvCell(environment, parallel.robots, i);
    const geometry::VoronoiCell voronoi = geometry::ComputeVoronoiCell(environment, parallel.robots, i);
    RC_ASSERT(HausdorffConvex(cell.polygon, voronoi.polygon) <=
              geometry::CuvOptions{}.hausdorff_fraction() * environment.diameter());
  }
}

/// Robots 1e-9 … 1e-2 · diam(E) from a wall: rays from q̂_i graze the walls.
RC_GTEST_PROP(GeometryProperties, NearWallCellIsExact, ()) {
  const Scenario s = *GenScenario(Placement::kNearWalls);
  CheckCellExact(s, *GenIndex(s.robots.size()), 2000);
}

// ---- Size: the cells are right at every accepted scale (issue 29) ----

/// The team scaled by 10^k has the cells scaled by 10^k, for every k that keeps the diameter
/// within the accepted range [kMinEnvironmentDiameter, kMaxEnvironmentDiameter]: Voronoi and
/// CUV cells within twice the documented bound (each computation is within it of the truth).
/// Beyond the range they were not (CUV cells smaller than their Voronoi cells from about 4e38
/// up), which is why the range ends where it does.
RC_GTEST_PROP(GeometryProperties, CellsScaleWithTheTeam, ()) {
  const Scenario s = *GenScenario(Placement::kAny, RhoMode::kAny, 12);
  const Environment unit(s.environment);
  const int lo = static_cast<int>(std::ceil(std::log10(geometry::kMinEnvironmentDiameter / unit.diameter())));
  const int hi = static_cast<int>(std::floor(std::log10(geometry::kMaxEnvironmentDiameter / unit.diameter())));
  // Half the cases at an end of the range (where overflow and underflow struck), half uniform
  // over it (GenUniform: rc::gen::inRange would favour the low end at small sizes).
  const int k = *rc::gen::element(false, true) ? *rc::gen::element(lo, hi)
                                               : std::min(hi, static_cast<int>(std::floor(*GenUniform(lo, hi + 1.0))));
  RC_TAG(k);
  const double factor = std::pow(10.0, k);
  Polygon scaled_environment;
  for (const Vec2& v : s.environment) scaled_environment.push_back(v * factor);
  std::vector<RobotEstimate> scaled_robots = s.robots;
  for (RobotEstimate& r : scaled_robots) {
    r.position *= factor;
    r.rho *= factor;
  }
  const Environment scaled(scaled_environment);
  const std::vector<geometry::RobotCells> expected = geometry::ComputeDiagram(unit, s.robots, 0.0);
  const std::vector<geometry::RobotCells> got = geometry::ComputeDiagram(scaled, scaled_robots, 0.0);
  const double bound = 2.0 * geometry::CuvOptions{}.hausdorff_fraction() * unit.diameter();
  const auto unscaled = [factor](const Polygon& p) {
    Polygon out;
    for (const Vec2& v : p) out.push_back(v / factor);
    return out;
  };
  RC_ASSERT(got.size() == expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    const double voronoi_gap = HausdorffConvex(unscaled(got[i].voronoi), expected[i].voronoi);
    const double cuv_gap = HausdorffConvex(unscaled(got[i].cuv), expected[i].cuv);
    Require(voronoi_gap <= bound && cuv_gap <= bound, [&] {
      return "robot " + std::to_string(got[i].id) + " at 10^" + std::to_string(k) + ": Voronoi cell off by " +
             std::to_string(voronoi_gap / unit.diameter()) + ", CUV cell by " + std::to_string(cuv_gap / unit.diameter()) +
             " x diam(E)";
    });
  }
}

}  // namespace
}  // namespace cuvtrack::properties
