#include "core/geometry/cuv_cell.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "core/geometry/convex_polygon.h"
#include "core/geometry/internal/quadratic.h"
#include "core/geometry/voronoi.h"

namespace cuvtrack::geometry {
namespace {

/// One UV constraint of robot i, in coordinates centred on q̂_i:
/// g(x) = ‖x‖ − ‖x − p‖ − a ≤ 0, with p = q̂_j − q̂_i and a = ρ_i + ρ_j.
/// Its boundary (the branch around q̂_j) satisfies the linear relation p·x − a·r = h in (x, r),
/// r = ‖x‖, h = (‖p‖² − a²)/2; the squared system has no extraneous roots because
/// ‖x‖ + ‖x − p‖ = a < ‖p‖ is impossible.
struct Constraint {
  int id;
  Vec2 p;
  double a;
  double h;
};

double Residual(const Constraint& c, const Vec2& x) { return x.norm() - (x - c.p).norm() - c.a; }

/// ∇g = x/‖x‖ − (x − p)/‖x − p‖ (zero where undefined).
Vec2 Gradient(const Constraint& c, const Vec2& x) {
  const double r = x.norm();
  const double s = (x - c.p).norm();
  Vec2 g = Vec2::Zero();
  if (r > 0.0) g += x / r;
  if (s > 0.0) g -= (x - c.p) / s;
  return g;
}

/// A point where one or two constraints are active, and which ones (indices into the
/// constraint list; -1 for none). Wall points remember their segment so they can be polished.
struct Candidate {
  Vec2 x;
  int first = -1;
  int second = -1;
  Vec2 wall_start = Vec2::Zero();
  Vec2 wall_direction = Vec2::Zero();
  double t = 0.0;
};

/// Newton steps on the unsquared equations g_j = 0 (along the wall) — a few flops that remove
/// the cancellation of the squared forms when a ≈ 0 or a ≈ ‖p‖.
Vec2 PolishOnSegment(const Constraint& c, const Vec2& s, const Vec2& d, double t) {
  for (int iteration = 0; iteration < 2; ++iteration) {
    const Vec2 x = s + t * d;
    const double slope = Gradient(c, x).dot(d);
    if (slope == 0.0) break;
    const double next = t - Residual(c, x) / slope;
    if (!std::isfinite(next) || std::abs(Residual(c, s + next * d)) >= std::abs(Residual(c, x))) break;
    t = next;
  }
  return s + std::clamp(t, 0.0, 1.0) * d;
}

Vec2 PolishPair(const Constraint& cj, const Constraint& ck, Vec2 x) {
  for (int iteration = 0; iteration < 2; ++iteration) {
    const Vec2 gj = Gradient(cj, x);
    const Vec2 gk = Gradient(ck, x);
    const double det = Cross(gj, gk);
    if (det == 0.0) break;
    const double fj = Residual(cj, x);
    const double fk = Residual(ck, x);
    const Vec2 step((fj * gk.y() - fk * gj.y()) / det, (gj.x() * fk - gk.x() * fj) / det);
    const Vec2 next = x - step;
    const auto size = [&](const Vec2& y) { return std::max(std::abs(Residual(cj, y)), std::abs(Residual(ck, y))); };
    if (!next.allFinite() || size(next) >= size(x)) break;
    x = next;
  }
  return x;
}

/// Intersections of the segment s + t·d, t ∈ [0, 1], with the branch of c.
void WallBranchPoints(const Constraint& c, int index, const Vec2& s, const Vec2& d, std::vector<Candidate>& out) {
  const double alpha = c.p.dot(s) - c.h;
  const double beta = c.p.dot(d);
  constexpr double kSlack = 1e-9;
  const auto keep = [&](double t) {
    if (t < -kSlack || t > 1.0 + kSlack) return;
    const double clamped = std::clamp(t, 0.0, 1.0);
    out.push_back({s + clamped * d, index, -1, s, d, clamped});
  };
  if (c.a == 0.0) {  // the bisector line: alpha + beta t = 0
    if (beta != 0.0) keep(-alpha / beta);
    return;
  }
  // (alpha + beta t)² = a² ‖s + t d‖², on the side alpha + beta t ≥ 0.
  const double a2 = c.a * c.a;
  const internal::QuadraticRoots roots = internal::SolveQuadratic(
      a2 * d.squaredNorm() - beta * beta, 2.0 * (a2 * s.dot(d) - alpha * beta), a2 * s.squaredNorm() - alpha * alpha);
  for (std::size_t k = 0; k < roots.count; ++k)
    if (alpha + beta * roots.t[k] >= -kSlack * (std::abs(alpha) + std::abs(beta))) keep(roots.t[k]);
}

/// Points on both branches: x = u + v·r from the two linear relations, then ‖x‖ = r.
void BranchBranchPoints(const Constraint& cj, int j, const Constraint& ck, int k, std::vector<Candidate>& out) {
  const double det = Cross(cj.p, ck.p);
  const auto push = [&](const Vec2& x) {
    if (x.allFinite()) out.push_back({x, j, k});
  };
  if (std::abs(det) > 1e-12 * cj.p.norm() * ck.p.norm()) {
    const auto solve = [&](double bj, double bk) {
      return Vec2((bj * ck.p.y() - bk * cj.p.y()) / det, (cj.p.x() * bk - ck.p.x() * bj) / det);
    };
    const Vec2 u = solve(cj.h, ck.h);
    const Vec2 v = solve(cj.a, ck.a);
    const internal::QuadraticRoots roots = internal::SolveQuadratic(v.squaredNorm() - 1.0, 2.0 * u.dot(v), u.squaredNorm());
    for (std::size_t k = 0; k < roots.count; ++k)
      if (roots.t[k] >= 0.0) push(u + v * roots.t[k]);
    return;
  }
  // Collinear foci, p_k = λ p_j: λ(h_j + a_j r) = h_k + a_k r fixes r; then a line meets a circle.
  const double lambda = ck.p.dot(cj.p) / cj.p.squaredNorm();
  const double denominator = lambda * cj.a - ck.a;
  if (denominator == 0.0) return;  // parallel relations: nested or identical branches meet nowhere
  const double r = (ck.h - lambda * cj.h) / denominator;
  if (!(r >= 0.0)) return;
  const double pj = cj.p.norm();
  const Vec2 n = cj.p / pj;
  const double along = (cj.h + cj.a * r) / pj;
  const double across2 = r * r - along * along;
  if (across2 < -1e-12 * r * r) return;
  const double across = std::sqrt(std::max(0.0, across2));
  const Vec2 perpendicular(-n.y(), n.x());
  push(along * n + across * perpendicular);
  if (across > 0.0) push(along * n - across * perpendicular);
}

/// The candidate moved onto its constraint(s) exactly, as far as rounding allows.
Vec2 Polish(const std::vector<Constraint>& constraints, const Candidate& candidate) {
  if (candidate.first < 0) return candidate.x;  // a corner of E
  const Constraint& first = constraints[static_cast<std::size_t>(candidate.first)];
  if (candidate.second < 0) return PolishOnSegment(first, candidate.wall_start, candidate.wall_direction, candidate.t);
  return PolishPair(first, constraints[static_cast<std::size_t>(candidate.second)], candidate.x);
}

/// x satisfies every constraint up to `tolerance`. `order` lists the constraints nearest
/// first: their bites are the largest, so violations are found after few square roots.
bool Satisfies(const std::vector<Constraint>& constraints, const std::vector<std::size_t>& order, const Vec2& x,
               double tolerance) {
  const double r = x.norm();
  for (std::size_t k : order) {
    const Constraint& c = constraints[k];
    if (r - (x - c.p).norm() - c.a > tolerance) return false;
  }
  return true;
}

std::vector<RobotEstimate> SortedById(std::span<const RobotEstimate> robots) {
  std::vector<RobotEstimate> out(robots.begin(), robots.end());
  std::sort(out.begin(), out.end(), [](const RobotEstimate& l, const RobotEstimate& r) { return l.id < r.id; });
  return out;
}

double FarthestVertex(const Polygon& polygon, const Vec2& from) {
  double best = 0.0;
  for (const Vec2& v : polygon) best = std::max(best, (v - from).norm());
  return best;
}

}  // namespace

CuvCell ComputeCuvCellAgainst(const Environment& environment, const RobotEstimate& self,
                              std::span<const RobotEstimate> others, const CuvOptions& options) {
  CuvCell cell;
  const double tolerance = options.tolerance_fraction * environment.diameter();
  // Canonical order: the same team gives bit-identical cells however it was gathered.
  std::vector<Constraint> constraints;
  for (const RobotEstimate& other : SortedById(others)) {
    if (other.id == self.id) continue;
    const Vec2 p = other.position - self.position;
    const double a = self.rho + other.rho;
    if (p.norm() <= a) {
      cell.ball_overlaps.push_back(other.id);  // H_ij = ℝ²: the constraint is vacuous
      continue;
    }
    constraints.push_back({other.id, p, a, 0.5 * (p.squaredNorm() - a * a)});
  }

  Polygon walls = environment.polygon();
  for (Vec2& v : walls) v -= self.position;

  std::vector<Candidate> candidates;
  for (std::size_t k = 0; k < walls.size(); ++k) {
    const Vec2& s = walls[k];
    const Vec2 d = walls[(k + 1) % walls.size()] - s;
    candidates.push_back({s, -1, -1});
    for (std::size_t j = 0; j < constraints.size(); ++j)
      WallBranchPoints(constraints[j], static_cast<int>(j), s, d, candidates);
  }
  for (std::size_t j = 0; j < constraints.size(); ++j)
    for (std::size_t k = j + 1; k < constraints.size(); ++k)
      BranchBranchPoints(constraints[j], static_cast<int>(j), constraints[k], static_cast<int>(k), candidates);

  // Most candidates lie far outside U_i: reject them on the raw root, polish only survivors.
  const double screening = std::max(1e-6 * environment.diameter(), 1e3 * tolerance);
  std::vector<std::size_t> nearest_first(constraints.size());
  for (std::size_t k = 0; k < nearest_first.size(); ++k) nearest_first[k] = k;
  std::sort(nearest_first.begin(), nearest_first.end(), [&](std::size_t l, std::size_t r) {
    return constraints[l].p.squaredNorm() - constraints[l].a * constraints[l].a <
           constraints[r].p.squaredNorm() - constraints[r].a * constraints[r].a;
  });
  std::vector<Vec2> corners;
  std::set<int> active;
  for (Candidate& candidate : candidates) {
    if (!Contains(walls, candidate.x, screening) || !Satisfies(constraints, nearest_first, candidate.x, screening))
      continue;
    candidate.x = Polish(constraints, candidate);
    if (!Contains(walls, candidate.x, tolerance) || !Satisfies(constraints, nearest_first, candidate.x, tolerance))
      continue;
    corners.push_back(candidate.x);
    if (candidate.first >= 0) active.insert(constraints[static_cast<std::size_t>(candidate.first)].id);
    if (candidate.second >= 0) active.insert(constraints[static_cast<std::size_t>(candidate.second)].id);
  }
  // q̂_i is always interior to U_i, so the hull is never degenerate.
  corners.push_back(Vec2::Zero());

  Polygon hull = DilateBySquare(ConvexHull(std::move(corners)), tolerance);
  for (Vec2& v : hull) v += self.position;
  // Clip in world coordinates so that the cell's wall vertices lie exactly on E's walls; the
  // final hull drops collinear or rounding-reflex vertices, which only ever enlarges the cell.
  cell.polygon = ConvexHull(Intersect(hull, environment.polygon()));
  cell.cuv_neighbors.assign(active.begin(), active.end());
  return cell;
}

CuvCell ComputeCuvCell(const Environment& environment, std::span<const RobotEstimate> robots, std::size_t index,
                       const CuvOptions& options) {
  return ComputeCuvCellAgainst(environment, robots[index], robots, options);
}

CuvCell ComputePaperCuvCell(const Environment& environment, std::span<const RobotEstimate> robots, std::size_t index,
                            const CuvOptions& options) {
  const VoronoiCell voronoi = ComputeVoronoiCell(environment, robots, index);
  std::vector<RobotEstimate> neighbors;
  for (const RobotEstimate& r : robots)
    if (std::binary_search(voronoi.neighbors.begin(), voronoi.neighbors.end(), r.id)) neighbors.push_back(r);
  return ComputeCuvCellAgainst(environment, robots[index], neighbors, options);
}

LocalCuvCell ComputeLocalCuvCell(const Environment& environment, const RobotEstimate& self,
                                 const NeighborhoodQuery& query, double initial_radius, const CuvOptions& options) {
  LocalCuvCell local;
  std::vector<RobotEstimate> known = SortedById(query(initial_radius));
  local.rounds = 1;
  const double slack = 4.0 * options.tolerance_fraction * environment.diameter();
  while (true) {
    local.cell = ComputeCuvCellAgainst(environment, self, known, options);
    local.discovery_radius = 2.0 * FarthestVertex(local.cell.polygon, self.position) + slack;
    std::vector<RobotEstimate> found = SortedById(query(local.discovery_radius));
    ++local.rounds;
    std::vector<RobotEstimate> merged;
    std::set_union(known.begin(), known.end(), found.begin(), found.end(), std::back_inserter(merged),
                   [](const RobotEstimate& l, const RobotEstimate& r) { return l.id < r.id; });
    if (merged.size() == known.size()) return local;
    known = std::move(merged);
  }
}

}  // namespace cuvtrack::geometry
