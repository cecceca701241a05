#include "core/geometry/cuv_cell.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <iterator>
#include <limits>
#include <optional>
#include <utility>

#include <Eigen/Geometry>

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
  Vec2 q;      ///< q̂_j itself, and ρ_j: differences of two constraints are formed from these,
  double rho;  ///< without the cancellation of p_j − p_k and a_j − a_k.
  double p2;   ///< ‖p‖².
  double size; ///< ‖p‖ + a: the scale of g's rounding error (see ResidualFrom).
};

/// g(x) from r = ‖x‖ and s = ‖x − p‖, written as (‖x‖² − ‖x − p‖²)/(r + s) − a =
/// (2 p·x − ‖p‖²)/(r + s) − a. The difference r − s of two distances loses ε·max(r, s) to
/// rounding, far more than g itself when x is far from two nearby foci (a nearly touching
/// pair's needle across E has |∇g| ≈ 1e-9 there, so that noise moved its wall crossing by
/// micrometres, finding 34); the quotient loses only about ε·(‖p‖ + a).
double ResidualFrom(const Constraint& c, const Vec2& x, double r, double s) {
  return (2.0 * c.p.dot(x) - c.p2) / (r + s) - c.a;
}

/// g(x) and ∇g(x) = x/‖x‖ − (x − p)/‖x − p‖ (zero where undefined), from one r and s.
struct Linearised {
  double g;
  Vec2 gradient;
};

Linearised Linearise(const Constraint& c, const Vec2& x) {
  const double r = x.norm();
  const double s = (x - c.p).norm();
  Vec2 gradient = Vec2::Zero();
  if (r > 0.0) gradient += x / r;
  if (s > 0.0) gradient -= (x - c.p) / s;
  return {ResidualFrom(c, x, r, s), gradient};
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

/// Wall parameters within this of [0, 1] are kept (then clamped onto the wall).
constexpr double kWallSlack = 1e-9;

/// Roots of the squared wall equation this far outside [0, 1] are still polished: near a
/// (nearly) double root the quadratic loses half the digits of t (about 1e-8 relative), so a
/// crossing just inside a corner of E can come out just beyond it (finding 24).
constexpr double kWallPolishReach = 1e-6;

/// Newton steps on the unsquared equations g_j = 0 (along the wall's line) — a few flops that
/// remove the cancellation of the squared forms when a ≈ 0 or a ≈ ‖p‖. Returns the polished
/// parameter, not clamped.
double PolishOnSegment(const Constraint& c, const Vec2& s, const Vec2& d, double t) {
  Linearised at = Linearise(c, s + t * d);
  for (int iteration = 0; iteration < 2; ++iteration) {
    const double slope = at.gradient.dot(d);
    if (slope == 0.0) break;
    const double next = t - at.g / slope;
    if (!std::isfinite(next)) break;
    const Linearised there = Linearise(c, s + next * d);
    if (std::abs(there.g) >= std::abs(at.g)) break;
    t = next;
    at = there;
  }
  return t;
}

/// Newton steps on the pair g_j = g_k = 0; each point's residuals and gradients are formed
/// once and carried to the next step.
Vec2 PolishPair(const Constraint& cj, const Constraint& ck, Vec2 x) {
  Linearised lj = Linearise(cj, x);
  Linearised lk = Linearise(ck, x);
  for (int iteration = 0; iteration < 4; ++iteration) {
    const Vec2& gj = lj.gradient;
    const Vec2& gk = lk.gradient;
    const double det = Cross(gj, gk);
    if (det == 0.0) break;
    const double fj = lj.g;
    const double fk = lk.g;
    const Vec2 step((fj * gk.y() - fk * gj.y()) / det, (gj.x() * fk - gk.x() * fj) / det);
    const Vec2 next = x - step;
    if (!next.allFinite()) break;
    const Linearised nj = Linearise(cj, next);
    const Linearised nk = Linearise(ck, next);
    if (std::max(std::abs(nj.g), std::abs(nk.g)) >= std::max(std::abs(fj), std::abs(fk))) break;
    x = next;
    lj = nj;
    lk = nk;
  }
  return x;
}

/// a²‖v‖² − (p·v + k)² for the branch of c, in the one of two equal forms that loses less to
/// rounding: as written, or, with a² = ‖p‖² − 2h and ‖p‖²‖v‖² − (p·v)² = (p × v)², as
/// (p × v)² − 2h‖v‖² − 2k (p·v) − k². Each form's terms bound its rounding error. The first
/// cancels when a ≈ ‖p‖ (a nearly touching pair: h → 0), the second when a ≈ 0.
double SquaredBranchGap(const Constraint& c, const Vec2& v, double k) {
  const double along = c.p.dot(v);
  const double across = Cross(c.p, v);
  const double v2 = v.squaredNorm();
  const double direct_first = c.a * c.a * v2;
  const double direct_second = (along + k) * (along + k);
  const double identity_size = across * across + 2.0 * std::abs(c.h) * v2 + 2.0 * std::abs(k * along) + k * k;
  if (direct_first + direct_second <= identity_size) return direct_first - direct_second;
  return across * across - 2.0 * c.h * v2 - 2.0 * k * along - k * k;
}

/// Intersections of the segment s + t·d, t ∈ [0, 1], with the branch of c.
///
/// Solved about q̂_j, where the branch lies (every branch point is nearer q̂_j than q̂_i): with
/// y = x − p, the branch is a‖y‖ = p·y + h on the side p·y + h ≥ 0. The wall is written from
/// the foot f of q̂_j on its line, y = f + τ·d with f·d = 0, so the squared relation is
/// A τ² + B τ + C = 0 with A = a²‖d‖² − (p·d)², B = −2γ (p·d), C = a²‖f‖² − γ², γ = p·f + h;
/// A and C come from SquaredBranchGap. Written about q̂_i from a wall vertex, the terms of A
/// and C grow to ‖p‖⁴ and a nearly touching pair's needle lost its crossings to cancellation.
void WallBranchPoints(const Constraint& c, int index, const Vec2& s, const Vec2& d, std::vector<Candidate>& out) {
  const double d2 = d.squaredNorm();
  if (d2 == 0.0) return;
  const Vec2 start = s - c.p;
  const double t_foot = -start.dot(d) / d2;
  const Vec2 f = start + t_foot * d;
  const double gamma = c.p.dot(f) + c.h;
  const double beta = c.p.dot(d);
  const auto keep = [&](double tau) {
    const double t = t_foot + tau;
    if (t < -kWallPolishReach || t > 1.0 + kWallPolishReach) return;
    out.push_back({s + std::clamp(t, 0.0, 1.0) * d, index, -1, s, d, t});
  };
  if (c.a == 0.0) {  // the bisector line: gamma + beta τ = 0
    if (beta != 0.0) keep(-gamma / beta);
    return;
  }
  const internal::QuadraticRoots roots =
      internal::SolveQuadratic(SquaredBranchGap(c, d, 0.0), -2.0 * gamma * beta, SquaredBranchGap(c, f, c.h));
  for (std::size_t k = 0; k < roots.count; ++k)
    if (gamma + beta * roots.t[k] >= -kWallSlack * (std::abs(gamma) + std::abs(beta))) keep(roots.t[k]);
}

/// Squared sine of the angle between the two unit plane normals below which the second plane
/// is replaced by the difference of the two (a few significant digits are then left).
constexpr double kNearlyParallelRows = 1e-6;

/// Points on both branches. In (x₁, x₂, r) the two relations p·x − a·r = h are two planes;
/// their intersection is a line X₀ + τ·n (n = row_j × row_k, X₀ the minimum-norm point), and
/// the cone x₁² + x₂² = r² cuts it in a quadratic in τ. Unlike solving for x in terms of r,
/// this stays well-conditioned when the foci are (nearly) collinear with q̂_i.
void BranchBranchPoints(const Constraint& cj, int j, const Constraint& ck, int k, std::vector<Candidate>& out) {
  using Vec3 = Eigen::Vector3d;
  const Vec3 raw_j(cj.p.x(), cj.p.y(), -cj.a);
  Vec3 raw_k(ck.p.x(), ck.p.y(), -ck.a);
  double h_k = ck.h;
  // Foci nearly in the same direction from q̂_i with nearly equal a (e.g. two robots packed
  // together far away): the two planes are nearly parallel and the line through them is lost
  // to cancellation (finding 23). Relation j minus relation k, (q̂_j − q̂_k)·x − (ρ_j − ρ_k) r =
  // h_j − h_k, describes the same line with a well-conditioned second plane, its coefficients
  // formed from the inputs' differences directly.
  if (raw_j.normalized().cross(raw_k.normalized()).squaredNorm() < kNearlyParallelRows) {
    const Vec2 dq = cj.q - ck.q;
    const double da = cj.rho - ck.rho;
    raw_k = Vec3(dq.x(), dq.y(), -da);
    h_k = 0.5 * (dq.dot(cj.p + ck.p) - da * (cj.a + ck.a));
    if (raw_k.squaredNorm() == 0.0) return;
  }
  const Vec3 row_j = raw_j / raw_j.norm();
  const Vec3 row_k = raw_k / raw_k.norm();
  const double b_j = cj.h / raw_j.norm();
  const double b_k = h_k / raw_k.norm();
  const Vec3 n = row_j.cross(row_k);
  const double n2 = n.squaredNorm();  // = 1 − (row_j·row_k)² for unit rows
  if (n2 < 1e-24) return;             // (nearly) the same relation: nested or identical branches
  const double c = row_j.dot(row_k);
  const Vec3 x0 = ((b_j - c * b_k) / n2) * row_j + ((b_k - c * b_j) / n2) * row_k;
  const auto lorentz = [](const Vec3& u, const Vec3& v) { return u.x() * v.x() + u.y() * v.y() - u.z() * v.z(); };
  const internal::QuadraticRoots roots = internal::SolveQuadratic(lorentz(n, n), 2.0 * lorentz(x0, n), lorentz(x0, x0));
  for (std::size_t m = 0; m < roots.count; ++m) {
    const Vec3 point = x0 + roots.t[m] * n;
    if (point.z() >= 0.0 && point.allFinite()) out.push_back({Vec2(point.x(), point.y()), j, k});
  }
}

/// The candidate moved onto its constraint(s) exactly, as far as rounding allows.
/// nullopt for a wall crossing that polishing moves off the wall segment.
std::optional<Vec2> Polish(const std::vector<Constraint>& constraints, const Candidate& candidate) {
  if (candidate.first < 0) return candidate.x;  // a corner of E
  const Constraint& first = constraints[static_cast<std::size_t>(candidate.first)];
  if (candidate.second < 0) {
    const double t = PolishOnSegment(first, candidate.wall_start, candidate.wall_direction, candidate.t);
    if (t < -kWallSlack || t > 1.0 + kWallSlack) return std::nullopt;
    return candidate.wall_start + std::clamp(t, 0.0, 1.0) * candidate.wall_direction;
  }
  return PolishPair(first, constraints[static_cast<std::size_t>(candidate.second)], candidate.x);
}

/// Rounding in g (ResidualFrom) relative to ‖p‖ + a: a violation this small is noise, not distance.
constexpr double kResidualRounding = 1e-14;

/// One wall of E about q̂_i: from `a` along `d`, its length and outward unit normal, formed once
/// per cell (every candidate is tested against every wall).
struct Wall {
  Vec2 a;
  Vec2 d;
  double length;
  Vec2 outward;
};

/// E's walls in coordinates centred on q̂_i (E is CCW: inside is left of each wall).
void WallsAbout(const Environment& environment, const Vec2& self, std::vector<Wall>& walls) {
  walls.clear();
  const Polygon& e = environment.polygon();
  for (std::size_t k = 0; k < e.size(); ++k) {
    const Vec2 a = e[k] - self;
    const Vec2 d = (e[(k + 1) % e.size()] - self) - a;
    const double length = d.norm();
    walls.push_back({a, d, length, length == 0.0 ? Vec2::Zero() : Vec2(d.y() / length, -d.x() / length)});
  }
}

/// Contains(E − q̂_i, x, tolerance) from the walls' precomputed lengths (E has ≥ 3 vertices).
bool InsideWalls(const std::vector<Wall>& walls, const Vec2& x, double tolerance) {
  for (const Wall& w : walls) {
    if (w.length == 0.0) continue;
    if (Cross(w.d, x - w.a) / w.length < -tolerance) return false;
  }
  return true;
}

/// x satisfies every constraint up to a distance `tolerance`: a violation g(x) > 0 is judged by
/// its first-order distance g/‖∇g‖ to the branch, since ‖∇g‖ → 0 in the thin bite of nearly
/// touching balls and a residual test would keep points far outside U_i. `order` lists the
/// constraints nearest first: their bites are the largest, so violations show up early.
/// Constraint `skip` is not checked. A g within the rounding of ResidualFrom counts as zero.
bool Satisfies(const std::vector<Constraint>& constraints, const std::vector<std::size_t>& order, const Vec2& x,
               double tolerance, std::size_t skip = static_cast<std::size_t>(-1)) {
  const double r = x.norm();
  for (std::size_t k : order) {
    if (k == skip) continue;
    const Constraint& c = constraints[k];
    const double s = (x - c.p).norm();
    const double g = ResidualFrom(c, x, r, s);
    if (g <= kResidualRounding * c.size) continue;  // zero as far as rounding can tell
    if (g > 2.0 * tolerance || s == 0.0) return false;  // ‖∇g‖ ≤ 2
    Vec2 gradient = -(x - c.p) / s;
    if (r > 0.0) gradient += x / r;
    if (g > tolerance * gradient.norm()) return false;
  }
  return true;
}

/// n·y ≤ b: one constraint linearised at a candidate x, in y = (point − x).
struct HalfPlane {
  Vec2 n;
  double b;
};

/// Some y with ‖y‖ ≤ radius meets every half-plane (up to rounding). The nearest point of a
/// polygon to the origin is the origin, the foot of the perpendicular on an edge's line, or a
/// vertex where two lines meet, so those are tried. O(m³) for m half-planes; m is a handful.
bool DiscMeetsHalfPlanes(const std::vector<HalfPlane>& planes, double radius) {
  const auto feasible = [&](const Vec2& y) {
    if (!y.allFinite() || y.norm() > radius) return false;
    for (const HalfPlane& h : planes)
      if (h.n.dot(y) > h.b + 1e-9 * radius * h.n.norm()) return false;
    return true;
  };
  if (feasible(Vec2::Zero())) return true;
  for (const HalfPlane& h : planes) {
    const double n2 = h.n.squaredNorm();
    if (n2 > 0.0 && feasible((h.b / n2) * h.n)) return true;
  }
  for (std::size_t k = 0; k < planes.size(); ++k)
    for (std::size_t l = k + 1; l < planes.size(); ++l) {
      const HalfPlane& u = planes[k];
      const HalfPlane& v = planes[l];
      const double det = Cross(u.n, v.n);
      if (det == 0.0) continue;
      if (feasible(Vec2((u.b * v.n.y() - v.b * u.n.y()) / det, (u.n.x() * v.b - v.n.x() * u.b) / det))) return true;
    }
  return false;
}

/// Whether a candidate that passed Satisfies lies within `tolerance` of U_i, to first order:
/// some point within the tolerance meets every wall and every constraint linearised at x,
/// g_k(x) + ∇g_k·y ≤ 0 (those whose boundary is beyond the tolerance cannot bind). Satisfies
/// judges each constraint alone, by its perpendicular distance; but where a branch meets a wall
/// or another branch at a small angle θ, a point within the tolerance of each can be
/// tolerance / sin θ from their meeting point, the corner of U_i (finding 25), and chains of
/// such points a few tolerances away. The candidate's own constraints are among those kept.
bool NearUvCell(const std::vector<Constraint>& constraints, const std::vector<Wall>& walls, const Vec2& x, double tolerance) {
  thread_local std::vector<HalfPlane> planes;
  planes.clear();
  const double r = x.norm();
  for (const Constraint& c : constraints) {
    const double s = (x - c.p).norm();
    if (s == 0.0 || r == 0.0) continue;  // x at a focus: Satisfies has judged it
    const double g = ResidualFrom(c, x, r, s);
    const Vec2 gradient = x / r - (x - c.p) / s;
    if (g < -tolerance * gradient.norm()) continue;
    planes.push_back({gradient, g <= kResidualRounding * c.size ? std::max(-g, 0.0) : -g});
  }
  for (const Wall& w : walls) {
    if (w.length == 0.0) continue;
    const double out = w.outward.dot(x - w.a);
    if (out < -tolerance) continue;
    planes.push_back({w.outward, out <= kResidualRounding * (w.a.norm() + x.norm()) ? std::max(-out, 0.0) : -out});
  }
  return DiscMeetsHalfPlanes(planes, tolerance);
}

/// Def. 3: constraint j is a CUV neighbour when its UV edge bounds U_i along an arc of positive
/// length, not only at a point where several branches meet. The corners of U_i on branch j,
/// ordered by angle about q̂_i (a branch is a graph over that angle and spans less than π), cut
/// it into arcs; an arc lies on ∂U_i exactly when its middle point is in U_i. The middle point
/// is where the ray through the chord midpoint meets the branch: t = h / (u·p − a).
bool BoundsAnArc(const std::vector<Constraint>& constraints, const std::vector<std::size_t>& order, std::size_t j,
                 const std::vector<Candidate>& accepted, const std::vector<Wall>& walls, double tolerance, double min_arc) {
  const Constraint& c = constraints[j];
  const int index = static_cast<int>(j);
  thread_local std::vector<std::pair<double, Vec2>> on_branch;
  on_branch.clear();
  for (const Candidate& candidate : accepted)
    if (candidate.first == index || candidate.second == index)
      on_branch.emplace_back(std::atan2(Cross(c.p, candidate.x), c.p.dot(candidate.x)), candidate.x);
  std::sort(on_branch.begin(), on_branch.end(), [](const auto& l, const auto& r) { return l.first < r.first; });
  for (std::size_t k = 0; k + 1 < on_branch.size(); ++k) {
    const Vec2& from = on_branch[k].second;
    const Vec2& to = on_branch[k + 1].second;
    if ((to - from).norm() <= min_arc) continue;
    const Vec2 middle = 0.5 * (from + to);
    if (middle.norm() == 0.0) continue;
    const Vec2 u = middle.normalized();
    const double facing = u.dot(c.p) - c.a;
    if (facing <= 0.0) continue;
    const Vec2 on_arc = (c.h / facing) * u;
    // on_arc is on branch j by construction; near-touching balls make its own residual noise.
    if (InsideWalls(walls, on_arc, tolerance) && Satisfies(constraints, order, on_arc, tolerance, j)) return true;
  }
  return false;
}

std::vector<RobotEstimate> SortedById(std::span<const RobotEstimate> robots) {
  std::vector<RobotEstimate> out(robots.begin(), robots.end());
  std::sort(out.begin(), out.end(), [](const RobotEstimate& l, const RobotEstimate& r) { return l.id < r.id; });
  return out;
}

/// The margin of the discovery radius 2R + slack over rounding: 4 · tolerance.
double DiscoverySlack(const Environment& environment, const CuvOptions& options) {
  return 4.0 * options.tolerance_fraction * environment.diameter();
}

double FarthestVertex(const Polygon& polygon, const Vec2& from) {
  double best = 0.0;
  for (const Vec2& v : polygon) best = std::max(best, (v - from).norm());
  return best;
}

/// The working vectors of one cell computation, kept per thread between calls (cleared,
/// capacity kept): a robot builds a cell or two every epoch, and fresh vectors each time were a
/// fifteenth of a density step (the candidates) and a tenth of a cell (the rest).
struct CellScratch {
  std::vector<RobotEstimate> sorted;
  std::vector<Constraint> constraints;
  std::vector<Wall> walls;
  std::vector<Candidate> candidates;
  std::vector<std::size_t> nearest_first;
  std::vector<Candidate> accepted;
  std::vector<Vec2> corners;
};

CellScratch& ThreadScratch() {
  thread_local CellScratch scratch;
  return scratch;
}

/// The UV constraints of `self` against `others` in canonical order (ascending id: the same team
/// gives bit-identical cells however it was gathered); robots whose ball overlaps self's go to
/// `overlaps` instead (H_ij = ℝ²: the constraint is vacuous).
void Constrain(const RobotEstimate& self, std::span<const RobotEstimate> others, CellScratch& scratch,
               std::vector<int>& overlaps) {
  scratch.sorted.assign(others.begin(), others.end());
  std::sort(scratch.sorted.begin(), scratch.sorted.end(),
            [](const RobotEstimate& l, const RobotEstimate& r) { return l.id < r.id; });
  scratch.constraints.clear();
  for (const RobotEstimate& other : scratch.sorted) {
    if (other.id == self.id) continue;
    const Vec2 p = other.position - self.position;
    const double a = self.rho + other.rho;
    if (p.norm() <= a) {
      overlaps.push_back(other.id);
      continue;
    }
    scratch.constraints.push_back(
        {other.id, p, a, 0.5 * (p.squaredNorm() - a * a), other.position, other.rho, p.squaredNorm(), p.norm() + a});
  }
}

/// Every candidate corner: E's corners and wall crossings (wall by wall), then the branch
/// pairs' crossings, in that order.
void GatherCandidates(CellScratch& scratch) {
  const std::vector<Constraint>& constraints = scratch.constraints;
  std::vector<Candidate>& candidates = scratch.candidates;
  candidates.clear();
  for (const Wall& wall : scratch.walls) {
    candidates.push_back({wall.a, -1, -1});
    for (std::size_t j = 0; j < constraints.size(); ++j)
      WallBranchPoints(constraints[j], static_cast<int>(j), wall.a, wall.d, candidates);
  }
  for (std::size_t j = 0; j < constraints.size(); ++j)
    for (std::size_t k = j + 1; k < constraints.size(); ++k)
      BranchBranchPoints(constraints[j], static_cast<int>(j), constraints[k], static_cast<int>(k), candidates);
}

/// The candidates that are corners of U_i (within the tolerance), polished, in candidate order;
/// also orders the constraints nearest first (scratch.nearest_first) for Satisfies.
void AcceptCorners(const Environment& environment, double tolerance, CellScratch& scratch) {
  const std::vector<Constraint>& constraints = scratch.constraints;
  std::vector<std::size_t>& nearest_first = scratch.nearest_first;
  nearest_first.resize(constraints.size());
  for (std::size_t k = 0; k < nearest_first.size(); ++k) nearest_first[k] = k;
  std::sort(nearest_first.begin(), nearest_first.end(), [&](std::size_t l, std::size_t r) {
    return constraints[l].p.squaredNorm() - constraints[l].a * constraints[l].a <
           constraints[r].p.squaredNorm() - constraints[r].a * constraints[r].a;
  });
  // Most candidates lie far outside U_i: reject them on the raw root, polish only survivors.
  const double screening = std::max(1e-6 * environment.diameter(), 1e3 * tolerance);
  const std::vector<Wall>& walls = scratch.walls;
  scratch.accepted.clear();
  for (Candidate& candidate : scratch.candidates) {
    if (!InsideWalls(walls, candidate.x, screening) || !Satisfies(constraints, nearest_first, candidate.x, screening))
      continue;
    const std::optional<Vec2> polished = Polish(constraints, candidate);
    if (!polished) continue;
    candidate.x = *polished;
    if (InsideWalls(walls, candidate.x, tolerance) && Satisfies(constraints, nearest_first, candidate.x, tolerance) &&
        NearUvCell(constraints, walls, candidate.x, tolerance))
      scratch.accepted.push_back(candidate);
  }
}

/// C_i in world coordinates from the accepted corners and q̂_i (always interior to U_i, so the
/// hull is never degenerate). Dilate, drop the near-duplicate vertices the dilation leaves (the
/// margin absorbs that), then clip in world coordinates so that the wall vertices lie exactly
/// on E's walls. Walls carry no margin, so after the clip only exact repeats and
/// rounding-reflex vertices go.
Polygon HullOfCorners(const Environment& environment, const Vec2& self, double tolerance, CellScratch& scratch) {
  std::vector<Vec2>& corners = scratch.corners;
  corners.clear();
  for (const Candidate& candidate : scratch.accepted) corners.push_back(candidate.x);
  corners.push_back(Vec2::Zero());
  Polygon hull = RemoveNearlyCollinear(DilateBySquare(ConvexHull(corners), tolerance), 0.1 * tolerance);
  for (Vec2& v : hull) v += self;
  return RemoveNearlyCollinear(Intersect(hull, environment.polygon()), 1e-15 * environment.diameter());
}

}  // namespace

CuvCell ComputeCuvCellAgainst(const Environment& environment, const RobotEstimate& self,
                              std::span<const RobotEstimate> others, const CuvOptions& options) {
  CuvCell cell;
  CellScratch& scratch = ThreadScratch();
  const double tolerance = options.tolerance_fraction * environment.diameter();
  Constrain(self, others, scratch, cell.ball_overlaps);
  WallsAbout(environment, self.position, scratch.walls);
  GatherCandidates(scratch);
  AcceptCorners(environment, tolerance, scratch);
  const std::vector<Constraint>& constraints = scratch.constraints;
  const double min_arc = 1e-9 * environment.diameter();
  for (std::size_t j = 0; j < constraints.size(); ++j)
    if (BoundsAnArc(constraints, scratch.nearest_first, j, scratch.accepted, scratch.walls, tolerance, min_arc))
      cell.cuv_neighbors.push_back(constraints[j].id);
  cell.polygon = HullOfCorners(environment, self.position, tolerance, scratch);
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

namespace {

/// The loop of the local rule: build the cell from `known`, ask `more` (given the cell) for
/// robots, and repeat until nobody new appears. `known` holds the first query's answer.
LocalCuvCell Discover(const Environment& environment, const RobotEstimate& self, std::vector<RobotEstimate> known,
                      const std::function<std::vector<RobotEstimate>(const LocalCuvCell&)>& more,
                      const CuvOptions& options) {
  LocalCuvCell local;
  known = SortedById(known);
  local.rounds = 1;
  const double slack = DiscoverySlack(environment, options);
  while (true) {
    local.cell = ComputeCuvCellAgainst(environment, self, known, options);
    local.discovery_radius = 2.0 * FarthestVertex(local.cell.polygon, self.position) + slack;
    std::vector<RobotEstimate> found = SortedById(more(local));
    ++local.rounds;
    std::vector<RobotEstimate> merged;
    std::set_union(known.begin(), known.end(), found.begin(), found.end(), std::back_inserter(merged),
                   [](const RobotEstimate& l, const RobotEstimate& r) { return l.id < r.id; });
    if (merged.size() == known.size()) return local;
    known = std::move(merged);
  }
}

}  // namespace

LocalCuvCell ComputeLocalCuvCell(const Environment& environment, const RobotEstimate& self,
                                 const NeighborhoodQuery& query, double initial_radius, const CuvOptions& options) {
  return Discover(
      environment, self, query(initial_radius), [&](const LocalCuvCell& local) { return query(local.discovery_radius); },
      options);
}

std::vector<Disc> ShapingDiscs(const Polygon& polygon, const Vec2& self, double slack) {
  std::vector<Disc> discs;
  discs.reserve(polygon.size());
  for (const Vec2& v : polygon) discs.push_back({v, (v - self).norm() + slack});
  return discs;
}

LocalCuvCell ComputeLocalCuvCellInRegion(const Environment& environment, const RobotEstimate& self,
                                         const RegionQuery& query, const Polygon& start, const CuvOptions& options) {
  const double slack = DiscoverySlack(environment, options);
  const Disc everywhere{self.position, std::numeric_limits<double>::infinity()};
  std::vector<RobotEstimate> known = SortedById(query(ShapingDiscs(start, self.position, slack), everywhere));
  double ring = slack;
  for (const RobotEstimate& r : known) ring = std::max(ring, (r.position - self.position).norm());
  LocalCuvCell local;
  local.rounds = 1;
  while (true) {
    local.cell = ComputeCuvCellAgainst(environment, self, known, options);
    local.discovery_radius = 2.0 * FarthestVertex(local.cell.polygon, self.position) + slack;
    std::vector<RobotEstimate> merged;
    while (true) {
      const Disc within{self.position, std::min(ring, local.discovery_radius)};
      const std::vector<RobotEstimate> found =
          SortedById(query(ShapingDiscs(local.cell.polygon, self.position, slack), within));
      ++local.rounds;
      merged.clear();
      std::set_union(known.begin(), known.end(), found.begin(), found.end(), std::back_inserter(merged),
                     [](const RobotEstimate& l, const RobotEstimate& r) { return l.id < r.id; });
      if (merged.size() > known.size()) break;
      if (ring >= local.discovery_radius) return local;
      ring *= 2.0;
    }
    known = std::move(merged);
  }
}

}  // namespace cuvtrack::geometry
