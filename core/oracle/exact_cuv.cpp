#include "core/oracle/exact_cuv.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include <CGAL/Exact_predicates_exact_constructions_kernel_with_sqrt.h>
#include <CGAL/convex_hull_2.h>

namespace cuvtrack::oracle {
namespace {

using geometry::Polygon;
using geometry::RobotEstimate;
using geometry::Vec2;

using Kernel = CGAL::Exact_predicates_exact_constructions_kernel_with_sqrt;
using FT = Kernel::FT;  // exact real algebraic numbers (CORE::Expr): +, −, ×, ÷, √ and exact signs
using Point = Kernel::Point_2;

/// An exact vector of the plane (kept as two numbers: CORE builds one expression per coordinate).
struct XVec {
  FT x;
  FT y;
};

XVec operator+(const XVec& l, const XVec& r) { return {l.x + r.x, l.y + r.y}; }
XVec operator-(const XVec& l, const XVec& r) { return {l.x - r.x, l.y - r.y}; }
XVec operator*(const FT& s, const XVec& v) { return {s * v.x, s * v.y}; }
FT Dot(const XVec& l, const XVec& r) { return l.x * r.x + l.y * r.y; }
FT Cross(const XVec& l, const XVec& r) { return l.x * r.y - l.y * r.x; }
XVec Exact(const Vec2& v) { return {FT(v.x()), FT(v.y())}; }

/// Exact rationals, for every quantity that is formed without a square root. CORE keeps a
/// floating-point filter beside each expression and, when a divisor's filter is exactly 0 or a
/// square root's is negative (rounding), appends a warning to a file "Core_Diagnostics" in the
/// working directory (and exits if it cannot). Rationals have no filter; an expression made
/// from a rational starts from its correctly rounded double, so the roots and quotients taken
/// from them below never trip it.
using Q = CORE::BigRat;
struct QVec {
  Q x;
  Q y;
};
QVec operator-(const QVec& l, const QVec& r) { return {l.x - r.x, l.y - r.y}; }
QVec operator*(const Q& s, const QVec& v) { return {s * v.x, s * v.y}; }
Q Dot(const QVec& l, const QVec& r) { return l.x * r.x + l.y * r.y; }
Q Cross(const QVec& l, const QVec& r) { return l.x * r.y - l.y * r.x; }
QVec Rational(const Vec2& v) { return {Q(v.x()), Q(v.y())}; }
FT Real(const Q& q) { return FT(q); }
XVec Real(const QVec& v) { return {FT(v.x), FT(v.y)}; }
int Sign(const Q& q) { return CORE::sign(q); }
Vec2 Rounded(const XVec& v) { return {CGAL::to_double(v.x), CGAL::to_double(v.y)}; }

/// Constraint j of robot i: p = q̂_j − q̂_i, a = ρ_i + ρ_j, h = (‖p‖² − a²)/2 (> 0: not vacuous).
struct Constraint {
  int id;
  XVec p;
  FT a;
  FT h;
  QVec qp;  ///< The same three numbers as rationals.
  Q qa;
  Q qh;
};

/// g(x) ≤ 0, i.e. ‖x‖ ≤ a + ‖x − p‖; squaring both (non-negative) sides gives
/// L = ‖x‖² − ‖x − p‖² − a² = 2 p·x − ‖p‖² − a² ≤ 2 a ‖x − p‖, decided by L ≤ 0 or L² ≤ 4 a² ‖x − p‖².
bool Satisfies(const Constraint& c, const XVec& x) {
  const FT l = 2 * Dot(c.p, x) - Dot(c.p, c.p) - c.a * c.a;
  if (CGAL::sign(l) != CGAL::POSITIVE) return true;
  if (CGAL::is_zero(c.a)) return false;
  const XVec to_focus = x - c.p;
  return l * l <= 4 * c.a * c.a * Dot(to_focus, to_focus);
}

/// g(x) = 0 exactly: a ‖x‖ = p·x − h, i.e. p·x − h ≥ 0 and a² ‖x‖² = (p·x − h)².
bool OnBranch(const Constraint& c, const XVec& x) {
  const FT rhs = Dot(c.p, x) - c.h;
  if (CGAL::sign(rhs) == CGAL::NEGATIVE) return false;
  return c.a * c.a * Dot(x, x) == rhs * rhs;
}

/// Cheap float value of g at x, to avoid exact zero tests that cannot succeed.
double ApproximateResidual(const Constraint& c, const Vec2& x) {
  const Vec2 p = Rounded(c.p);
  return x.norm() - (x - p).norm() - CGAL::to_double(c.a);
}

/// A corner candidate: the point, the constraints known to vanish at it (−1: none) and the
/// wall it lies on (−1: none; a corner of E lies on two walls and carries `wall` = its index).
struct Candidate {
  XVec x;
  int first = -1;
  int second = -1;
  int wall = -1;
  bool corner_of_e = false;
};

/// Real roots t of A t² + B t + C = 0 (A, B not both zero), exactly, from rational coefficients.
std::vector<FT> QuadraticRoots(const Q& a, const Q& b, const Q& c) {
  if (Sign(a) == 0) {
    if (Sign(b) == 0) return {};
    return {Real(-c / b)};
  }
  const Q disc = b * b - 4 * a * c;
  const int s = Sign(disc);
  if (s < 0) return {};
  if (s == 0) return {Real(-b / (2 * a))};
  const FT root = CGAL::sqrt(Real(disc));
  return {(Real(-b) - root) / Real(2 * a), (Real(-b) + root) / Real(2 * a)};
}

/// Points of the wall s + t·d, t ∈ [0, 1], on the branch of c.
void WallBranch(const Constraint& c, int index, int wall, const QVec& s, const QVec& d, std::vector<Candidate>& out) {
  const Q alpha = Dot(c.qp, s) - c.qh;
  const Q beta = Dot(c.qp, d);
  std::vector<FT> roots;
  if (Sign(c.qa) == 0) {
    if (Sign(beta) != 0) roots.push_back(Real(-alpha / beta));
  } else {
    const Q a2 = c.qa * c.qa;
    roots = QuadraticRoots(a2 * Dot(d, d) - beta * beta, 2 * (a2 * Dot(s, d) - alpha * beta),
                           a2 * Dot(s, s) - alpha * alpha);
  }
  for (const FT& t : roots)
    if (CGAL::sign(t) != CGAL::NEGATIVE && t <= 1 && CGAL::sign(Real(alpha) + Real(beta) * t) != CGAL::NEGATIVE)
      out.push_back({Real(s) + t * Real(d), index, -1, wall, false});
}

/// Points on both branches: solve p_j·x = h_j + a_j r, p_k·x = h_k + a_k r for x, then r = ‖x‖.
void BranchBranch(const Constraint& cj, int j, const Constraint& ck, int k, std::vector<Candidate>& out) {
  const Q det = Cross(cj.qp, ck.qp);
  const auto push = [&](const XVec& x) { out.push_back({x, j, k, -1, false}); };
  if (Sign(det) != 0) {
    // x = x₀ + r w by Cramer's rule.
    const QVec x0{(cj.qh * ck.qp.y - ck.qh * cj.qp.y) / det, (cj.qp.x * ck.qh - ck.qp.x * cj.qh) / det};
    const QVec w{(cj.qa * ck.qp.y - ck.qa * cj.qp.y) / det, (cj.qp.x * ck.qa - ck.qp.x * cj.qa) / det};
    if (Sign(cj.qa) == 0 && Sign(ck.qa) == 0) {
      push(Real(x0));  // two bisectors: r = ‖x₀‖ always fits
      return;
    }
    for (const FT& r : QuadraticRoots(Dot(w, w) - 1, 2 * Dot(x0, w), Dot(x0, x0)))
      if (CGAL::sign(r) != CGAL::NEGATIVE) push(Real(x0) + r * Real(w));
    return;
  }
  // Foci collinear with q̂_i: p_k = λ p_j, so λ (h_j + a_j r) = h_k + a_k r fixes r, and the
  // line p_j·x = c meets the circle ‖x‖ = r at (c p ± √(r² ‖p‖² − c²) p⊥) / ‖p‖².
  const Q pp = Dot(cj.qp, cj.qp);
  const Q lambda = Dot(ck.qp, cj.qp) / pp;
  const Q slope = lambda * cj.qa - ck.qa;
  if (Sign(slope) == 0) return;  // parallel relations: no common point (the robots are distinct)
  const Q r = (ck.qh - lambda * cj.qh) / slope;
  if (Sign(r) < 0) return;
  const Q c = cj.qh + cj.qa * r;
  const Q m = r * r * pp - c * c;
  const int s = Sign(m);
  if (s < 0) return;
  const XVec base = Real((c / pp) * cj.qp);
  if (s == 0) {
    push(base);
    return;
  }
  const XVec offset = (CGAL::sqrt(Real(m)) / Real(pp)) * XVec{Real(-cj.qp.y), Real(cj.qp.x)};
  push(base + offset);
  push(base - offset);
}

/// The team seen from robot i, exactly.
struct Frame {
  std::vector<XVec> walls;   ///< E's vertices minus q̂_i, CCW.
  std::vector<QVec> qwalls;  ///< The same, as rationals.
  std::vector<Constraint> constraints;
  std::vector<int> ball_overlaps;
};

Frame MakeFrame(const geometry::Environment& environment, std::span<const RobotEstimate> robots, std::size_t index) {
  if (index >= robots.size()) throw std::invalid_argument("exact CUV oracle: robot index out of range");
  Frame frame;
  const QVec origin = Rational(robots[index].position);
  for (const Vec2& v : environment.polygon()) {
    frame.qwalls.push_back(Rational(v) - origin);
    frame.walls.push_back(Real(frame.qwalls.back()));
  }
  std::vector<std::size_t> order(robots.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t l, std::size_t r) { return robots[l].id < robots[r].id; });
  for (std::size_t k : order) {
    if (k == index) continue;
    const QVec p = Rational(robots[k].position) - origin;
    const Q a = Q(robots[index].rho) + Q(robots[k].rho);
    if (Dot(p, p) <= a * a) {
      frame.ball_overlaps.push_back(robots[k].id);
      continue;
    }
    const Q h = (Dot(p, p) - a * a) / 2;
    frame.constraints.push_back({robots[k].id, Real(p), Real(a), Real(h), p, a, h});
  }
  return frame;
}

/// x ∈ E: left of (or on) every wall, skipping wall `skip` (x is known to lie on it).
bool InWalls(const Frame& frame, const XVec& x, int skip = -1, int skip_too = -1) {
  const std::size_t n = frame.walls.size();
  for (std::size_t k = 0; k < n; ++k) {
    if (static_cast<int>(k) == skip || static_cast<int>(k) == skip_too) continue;
    const XVec& a = frame.walls[k];
    const XVec& b = frame.walls[(k + 1) % n];
    if (CGAL::sign(Cross(b - a, x - a)) == CGAL::NEGATIVE) return false;
  }
  return true;
}

/// Every constraint except `skip` and `skip_too` holds at x.
bool InConstraints(const Frame& frame, const XVec& x, int skip = -1, int skip_too = -1) {
  for (std::size_t k = 0; k < frame.constraints.size(); ++k) {
    if (static_cast<int>(k) == skip || static_cast<int>(k) == skip_too) continue;
    if (!Satisfies(frame.constraints[k], x)) return false;
  }
  return true;
}

bool Accepted(const Frame& frame, const Candidate& c) {
  const int n = static_cast<int>(frame.walls.size());
  const int previous_wall = c.corner_of_e ? (c.wall + n - 1) % n : -1;
  return InWalls(frame, c.x, c.wall, previous_wall) && InConstraints(frame, c.x, c.first, c.second);
}

/// All corners of U_i in the frame: every candidate that passes the exact membership test.
std::vector<Candidate> CornersOfU(const Frame& frame) {
  std::vector<Candidate> candidates;
  const std::size_t n = frame.walls.size();
  for (std::size_t w = 0; w < n; ++w) {
    const QVec& s = frame.qwalls[w];
    const QVec d = frame.qwalls[(w + 1) % n] - s;
    candidates.push_back({frame.walls[w], -1, -1, static_cast<int>(w), true});
    for (std::size_t j = 0; j < frame.constraints.size(); ++j)
      WallBranch(frame.constraints[j], static_cast<int>(j), static_cast<int>(w), s, d, candidates);
  }
  for (std::size_t j = 0; j < frame.constraints.size(); ++j)
    for (std::size_t k = j + 1; k < frame.constraints.size(); ++k)
      BranchBranch(frame.constraints[j], static_cast<int>(j), frame.constraints[k], static_cast<int>(k), candidates);
  std::vector<Candidate> accepted;
  for (const Candidate& c : candidates)
    if (Accepted(frame, c)) accepted.push_back(c);
  return accepted;
}

/// Indices of the constraints vanishing exactly at x.
std::vector<int> VanishingAt(const Frame& frame, const Candidate& c, double near) {
  std::vector<int> out;
  const Vec2 approx = Rounded(c.x);
  for (std::size_t k = 0; k < frame.constraints.size(); ++k) {
    const int index = static_cast<int>(k);
    if (index == c.first || index == c.second) {
      out.push_back(index);
      continue;
    }
    if (std::abs(ApproximateResidual(frame.constraints[k], approx)) <= near && OnBranch(frame.constraints[k], c.x))
      out.push_back(index);
  }
  return out;
}

/// The point of c's branch in a direction strictly between x and y (both on the branch, x before
/// y by angle): t u with t = h / (p·u − a‖u‖) = h (p·u + a‖u‖) /
/// ((p·u)² − a² ‖u‖²). A rational u (the rounded chord midpoint direction) keeps that
/// denominator rational, so it is never a floating-point zero (nearly touching balls cancel
/// p·u − a‖u‖ to 0 in doubles); u = x + y when rounding puts that direction outside the arc.
XVec BranchPointBetween(const Constraint& c, const XVec& x, const XVec& y) {
  const Vec2 rounded = Rounded(x) + Rounded(y);
  const QVec qu = Rational(rounded);
  const XVec u = Real(qu);
  if (CGAL::sign(Cross(x, u)) == CGAL::POSITIVE && CGAL::sign(Cross(u, y)) == CGAL::POSITIVE) {
    const Q pu = Dot(c.qp, qu);
    const Q denominator = pu * pu - c.qa * c.qa * Dot(qu, qu);
    if (Sign(pu) > 0 && Sign(denominator) > 0)
      return ((c.h * (Real(pu) + c.a * CGAL::sqrt(Real(Dot(qu, qu))))) / Real(denominator)) * u;
  }
  const XVec v = x + y;
  return (c.h / (Dot(c.p, v) - c.a * CGAL::sqrt(Dot(v, v)))) * v;
}

/// Sum of the chords of the arcs of branch j that lie on ∂U_i. `on_branch` holds the corners
/// of U_i on the branch. A branch is the graph r = h / (‖p‖ cos φ − a) over the angle φ from p,
/// |φ| < π/2, so its corners sort by orientation about q̂_i; between consecutive corners every
/// other constraint keeps its sign (a change would be a corner), so an arc is on ∂U_i exactly
/// when the branch point in the direction of its chord midpoint is in U_i.
FT ArcChords(const Frame& frame, int j, std::vector<XVec> on_branch) {
  const Constraint& c = frame.constraints[static_cast<std::size_t>(j)];
  std::sort(on_branch.begin(), on_branch.end(),
            [](const XVec& l, const XVec& r) { return CGAL::sign(Cross(l, r)) == CGAL::POSITIVE; });
  // Equal angles on one branch are the same point.
  on_branch.erase(std::unique(on_branch.begin(), on_branch.end(),
                              [](const XVec& l, const XVec& r) { return CGAL::is_zero(Cross(l, r)); }),
                  on_branch.end());
  FT total = 0;
  for (std::size_t k = 0; k + 1 < on_branch.size(); ++k) {
    const XVec middle = BranchPointBetween(c, on_branch[k], on_branch[k + 1]);
    if (InWalls(frame, middle) && InConstraints(frame, middle, j)) {
      const XVec chord = on_branch[k + 1] - on_branch[k];
      total = total + CGAL::sqrt(Dot(chord, chord));
    }
  }
  return total;
}

/// The exact cell with its exact corners (local coordinates) kept for the certificate.
struct ExactResult {
  ExactCuvCell cell;
  std::vector<XVec> corners;  ///< Exact corners of U_i, in the frame of q̂_i.
};

ExactResult Compute(const geometry::Environment& environment, std::span<const RobotEstimate> robots,
                    std::size_t index) {
  const Frame frame = MakeFrame(environment, robots, index);
  const double diameter = environment.diameter();
  const std::vector<Candidate> accepted = CornersOfU(frame);
  ExactResult result;
  result.cell.ball_overlaps = frame.ball_overlaps;
  const Vec2& q = robots[index].position;

  std::vector<std::vector<XVec>> per_branch(frame.constraints.size());
  std::vector<Point> points;
  for (const Candidate& c : accepted) {
    for (int j : VanishingAt(frame, c, 1e-6 * diameter)) per_branch[static_cast<std::size_t>(j)].push_back(c.x);
    points.emplace_back(c.x.x, c.x.y);
  }
  // Deduplicated corners: the same point can come from several pairs (a triple point).
  std::sort(points.begin(), points.end());
  points.erase(std::unique(points.begin(), points.end()), points.end());
  for (const Point& p : points) {
    result.corners.push_back({p.x(), p.y()});
    result.cell.corners.push_back(q + Vec2(CGAL::to_double(p.x()), CGAL::to_double(p.y())));
  }
  std::vector<Point> hull;
  CGAL::convex_hull_2(points.begin(), points.end(), std::back_inserter(hull));
  for (const Point& p : hull) result.cell.hull.push_back(q + Vec2(CGAL::to_double(p.x()), CGAL::to_double(p.y())));

  for (std::size_t j = 0; j < frame.constraints.size(); ++j) {
    if (per_branch[j].size() < 2) continue;
    const FT chords = ArcChords(frame, static_cast<int>(j), per_branch[j]);
    if (CGAL::sign(chords) == CGAL::POSITIVE)
      result.cell.neighbors.push_back({frame.constraints[j].id, CGAL::to_interval(chords).first});
  }
  return result;
}

/// Distance from x to a convex CCW polygon (0 inside), in doubles.
double DistanceToPolygon(const Polygon& polygon, const Vec2& x) {
  if (polygon.empty()) return std::numeric_limits<double>::infinity();
  bool inside = polygon.size() >= 3;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Vec2& a = polygon[k];
    const Vec2& b = polygon[(k + 1) % polygon.size()];
    const Vec2 d = b - a;
    if (d.x() * (x - a).y() - d.y() * (x - a).x() < 0.0) inside = false;
    const double len2 = d.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((x - a).dot(d) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (a + t * d - x).norm());
  }
  return inside ? 0.0 : best;
}

double Hausdorff(const Polygon& a, const Polygon& b) {
  double out = 0.0;
  for (const Vec2& v : a) out = std::max(out, DistanceToPolygon(b, v));
  for (const Vec2& v : b) out = std::max(out, DistanceToPolygon(a, v));
  return out;
}

/// For each edge (v_e, v_{e+1}) of the polygon: both ends within rounding of one wall line of E,
/// 1e-13 · (diam(E) + the largest |coordinate| of E).
std::vector<bool> EdgesOnWalls(const geometry::Environment& environment, const Polygon& polygon) {
  const Polygon& walls = environment.polygon();
  double scale = environment.diameter();
  for (const Vec2& v : walls) scale = std::max(scale, v.cwiseAbs().maxCoeff());
  const double slack = 1e-13 * scale;
  const auto near_line = [&](std::size_t w, const Vec2& x) {
    const Vec2& a = walls[w];
    const Vec2 d = (walls[(w + 1) % walls.size()] - a).normalized();
    return std::abs(d.x() * (x - a).y() - d.y() * (x - a).x()) <= slack;
  };
  std::vector<bool> out(polygon.size(), false);
  for (std::size_t e = 0; e < polygon.size(); ++e)
    for (std::size_t w = 0; w < walls.size() && !out[e]; ++w)
      out[e] = near_line(w, polygon[e]) && near_line(w, polygon[(e + 1) % polygon.size()]);
  return out;
}

}  // namespace

ExactCuvCell ComputeExactCuvCell(const geometry::Environment& environment, std::span<const RobotEstimate> robots,
                                 std::size_t index) {
  return Compute(environment, robots, index).cell;
}

bool IsInExactUvCell(const geometry::Environment& environment, std::span<const RobotEstimate> robots,
                     std::size_t index, const Vec2& x) {
  const Frame frame = MakeFrame(environment, robots, index);
  const XVec local = Exact(x) - Exact(robots[index].position);
  return InWalls(frame, local) && InConstraints(frame, local);
}

CellCertificate CertifyCuvCell(const geometry::Environment& environment, std::span<const RobotEstimate> robots,
                               std::size_t index, const geometry::CuvCell& cell, const CertifyOptions& options) {
  ExactResult exact = Compute(environment, robots, index);
  CellCertificate out;
  const double diameter = environment.diameter();
  out.hausdorff_bound = options.hausdorff_fraction * diameter;

  // C_i ⊇ conv(U_i) ⇔ every exact corner is left of (or on) every edge of the float polygon.
  // An edge of C_i along a wall of E stands for the wall itself: doubles cannot put a vertex
  // exactly on an oblique wall, and the exact corners are in E by construction.
  const XVec origin = Exact(robots[index].position);
  const std::vector<bool> on_wall = EdgesOnWalls(environment, cell.polygon);
  std::vector<XVec> polygon;
  for (const Vec2& v : cell.polygon) polygon.push_back(Exact(v) - origin);
  out.contains = polygon.size() >= 3;
  for (std::size_t k = 0; k < exact.corners.size(); ++k) {
    bool inside = polygon.size() >= 3;
    for (std::size_t e = 0; e < polygon.size() && inside; ++e)
      if (!on_wall[e] &&
          CGAL::sign(Cross(polygon[(e + 1) % polygon.size()] - polygon[e], exact.corners[k] - polygon[e])) ==
              CGAL::NEGATIVE)
        inside = false;
    if (!inside) {
      out.contains = false;
      out.outside = std::max(out.outside, DistanceToPolygon(cell.polygon, exact.cell.corners[k]));
    }
  }
  out.hausdorff = Hausdorff(cell.polygon, exact.cell.hull);

  // A pair within the resolution of touching is below what the float cell can decide: whether
  // the constraint exists at all (overlap or not), so whether its needle-thin bite is reported
  // (finding 26, docs/findings.md). Not a disagreement either way.
  const auto touching = [&](int id) {
    for (const RobotEstimate& r : robots)
      if (r.id == id)
        return std::abs((r.position - robots[index].position).norm() - r.rho - robots[index].rho) <=
               options.touching_fraction * diameter;
    return false;
  };
  const double arc = options.arc_fraction * diameter;
  for (const ExactNeighbor& n : exact.cell.neighbors)
    if (n.arc_lower_bound > arc && !std::binary_search(cell.cuv_neighbors.begin(), cell.cuv_neighbors.end(), n.id) &&
        !touching(n.id))
      out.missing.push_back(n.id);
  std::set_symmetric_difference(cell.ball_overlaps.begin(), cell.ball_overlaps.end(),
                                exact.cell.ball_overlaps.begin(), exact.cell.ball_overlaps.end(),
                                std::back_inserter(out.spurious));
  out.spurious.erase(std::remove_if(out.spurious.begin(), out.spurious.end(), touching), out.spurious.end());
  std::sort(out.spurious.begin(), out.spurious.end());
  out.spurious.erase(std::unique(out.spurious.begin(), out.spurious.end()), out.spurious.end());
  out.exact = std::move(exact.cell);
  return out;
}

}  // namespace cuvtrack::oracle
