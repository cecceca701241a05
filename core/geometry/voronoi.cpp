#include "core/geometry/voronoi.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>

#include "core/geometry/internal/labelled_polygon.h"
#include "core/geometry/point_index.h"
#include "core/geometry/internal/voronoi_near.h"

namespace cuvtrack::geometry {
namespace {

std::string RobotName(std::span<const RobotEstimate> robots, std::size_t k) {
  return "robots[" + std::to_string(k) + "] (id " + std::to_string(robots[k].id) + ")";
}

/// Clips V_i by robot j's half-plane ‖x − q̂_i‖ ≤ ‖x − q̂_j‖ ⇔ (q̂_j − q̂_i)·x ≤ (q̂_j − q̂_i)·(q̂_i + q̂_j)/2.
/// `spare` is a second buffer for the clip (any content).
void ClipBy(internal::LabelledPolygon& cell, std::span<const RobotEstimate> robots, std::size_t index, std::size_t j,
            internal::LabelledPolygon& spare) {
  const Vec2& self = robots[index].position;
  const Vec2 normal = robots[j].position - self;
  internal::ClipLabelledInPlace(cell, normal, normal.dot(0.5 * (self + robots[j].position)), static_cast<int>(j), spare);
}

/// Rounding depends on the order of the clips, so clip in a canonical order that does not
/// depend on how the caller lists the robots: nearest first (far ones then rarely cut), ties
/// by id. A robot that knows only its neighbourhood then gets the whole-team cell bit for bit.
void SortCanonically(std::vector<std::size_t>& order, std::span<const RobotEstimate> robots, const Vec2& self) {
  std::vector<std::pair<double, std::size_t>> keyed;
  keyed.reserve(order.size());
  for (const std::size_t j : order) keyed.emplace_back((robots[j].position - self).squaredNorm(), j);
  std::sort(keyed.begin(), keyed.end(), [&](const auto& a, const auto& b) {
    return a.first != b.first ? a.first < b.first : robots[a.second].id < robots[b.second].id;
  });
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = keyed[k].second;
}

/// The clipped cell as a VoronoiCell: near-duplicate vertices dropped, neighbours from labels.
VoronoiCell Finish(internal::LabelledPolygon cell, const Environment& environment, std::span<const RobotEstimate> robots) {
  // Cocircular sites leave near-duplicate vertices whose edge direction is rounding noise.
  cell = internal::RemoveNearlyCollinear(std::move(cell), 1e-12 * environment.diameter());
  VoronoiCell out;
  out.polygon = internal::Points(cell);
  const double min_edge = 1e-9 * environment.diameter();
  for (std::size_t k = 0; k < cell.size(); ++k) {
    const int label = cell[k].edge_label;
    if (label == internal::kWallLabel) continue;
    if ((cell[(k + 1) % cell.size()].point - cell[k].point).norm() <= min_edge) continue;
    out.neighbors.push_back(robots[static_cast<std::size_t>(label)].id);
  }
  std::sort(out.neighbors.begin(), out.neighbors.end());
  out.neighbors.erase(std::unique(out.neighbors.begin(), out.neighbors.end()), out.neighbors.end());
  return out;
}

/// How far beyond a vertex's circle a robot must be for its clip to leave the cell unchanged
/// bit for bit. Robot j outside B(v, ‖v − q̂_i‖ + m) for every vertex v has
/// (q̂_j − q̂_i)·v − offset = (‖v − q̂_i‖² − ‖v − q̂_j‖²)/2 ≤ −m ‖q̂_j − q̂_i‖/2 there, while
/// evaluating it rounds by about 4 ε ‖q̂_j − q̂_i‖ max|x|: m = 1e-9 max(diam E, max|x|) keeps
/// every vertex strictly inside by a factor of 10⁵, so ClipLabelled copies the cell unchanged.
double NoOpMargin(const Environment& environment) {
  double scale = environment.diameter();
  for (const Vec2& v : environment.polygon()) scale = std::max(scale, v.cwiseAbs().maxCoeff());
  return 1e-9 * scale;
}

}  // namespace

VoronoiCell ComputeVoronoiCell(const Environment& environment, std::span<const RobotEstimate> robots,
                               std::size_t index) {
  internal::LabelledPolygon cell = internal::LabelAsWalls(environment.polygon());
  std::vector<std::size_t> order;
  order.reserve(robots.size());
  for (std::size_t j = 0; j < robots.size(); ++j) {
    if (j != index) order.push_back(j);
  }
  SortCanonically(order, robots, robots[index].position);
  internal::LabelledPolygon spare;
  for (const std::size_t j : order) {
    if (cell.empty()) break;
    ClipBy(cell, robots, index, j, spare);
  }
  return Finish(std::move(cell), environment, robots);
}

namespace internal {

VoronoiCell ComputeVoronoiCellNear(const Environment& environment, std::span<const RobotEstimate> robots,
                                   std::size_t index, const PointIndex& positions) {
  const Vec2& self = robots[index].position;
  const auto distance2 = [&](std::size_t j) { return (robots[j].position - self).squaredNorm(); };
  const double margin = NoOpMargin(environment);
  LabelledPolygon cell = LabelAsWalls(environment.polygon());
  // Rings of the canonical order: every robot with squared distance ≤ done has clipped the
  // cell, in that order; the next ring reaches `next`.
  double done = -1.0;
  double next = positions.LeafReach(index) * positions.LeafReach(index);
  std::vector<Disc> circles;
  std::vector<std::size_t> found;
  std::vector<std::size_t> ring;
  LabelledPolygon spare;
  const Disc everywhere{Vec2::Zero(), std::numeric_limits<double>::infinity()};
  while (!cell.empty()) {
    ring.clear();
    const Disc reach{self, std::sqrt(next)};
    positions.InDiscsInto({&reach, 1}, everywhere, found);
    for (const std::size_t j : found)
      if (j != index && distance2(j) > done && distance2(j) <= next) ring.push_back(j);
    SortCanonically(ring, robots, self);
    for (const std::size_t j : ring) {
      if (cell.empty()) break;
      ClipBy(cell, robots, index, j, spare);
    }
    done = next;
    // Robot j cuts the cell only where ‖x − q̂_j‖ < ‖x − q̂_i‖, a half-plane, which a convex
    // polygon meets at a vertex: j lies in a vertex's circle B(v, ‖v − q̂_i‖). When no robot
    // beyond the rings does, every later clip of the whole-team order is a no-op.
    circles.clear();
    for (const LabelledVertex& v : cell) circles.push_back({v.point, (v.point - self).norm() + margin});
    double beyond = std::numeric_limits<double>::infinity();
    positions.InDiscsInto(circles, everywhere, found);
    for (const std::size_t j : found)
      if (j != index && distance2(j) > done) beyond = std::min(beyond, distance2(j));
    if (beyond == std::numeric_limits<double>::infinity()) break;
    next = std::max(4.0 * done, beyond);
  }
  return Finish(std::move(cell), environment, robots);
}

}  // namespace internal

void ValidateRobots(const Environment& environment, std::span<const RobotEstimate> robots) {
  // The checks of one robot in turn, robots in input order; the first failure is reported.
  // Coincidence with an earlier robot is the last check of each robot: it is found with a
  // point index over the robots that passed the others, and wins if it comes first.
  std::map<int, std::size_t> seen_ids;
  std::optional<std::string> problem;
  std::size_t checked = 0;
  for (; checked < robots.size() && !problem; ++checked) {
    const RobotEstimate& r = robots[checked];
    if (auto [it, fresh] = seen_ids.emplace(r.id, checked); !fresh)
      problem = "id repeats robots[" + std::to_string(it->second) + "]";
    else if (!r.position.allFinite())
      problem = "position is not finite";
    else if (!environment.Contains(r.position))
      problem = "position lies outside the environment";
    else if (!std::isfinite(r.rho) || r.rho < 0.0)
      problem = "rho must be finite and non-negative";
  }
  const std::size_t failed = problem ? checked - 1 : robots.size();
  std::vector<Vec2> positions;
  positions.reserve(failed);
  for (std::size_t k = 0; k < failed; ++k) positions.push_back(robots[k].position);
  const PointIndex index(positions);
  const double coincidence = 1e-12 * environment.diameter();
  for (std::size_t k = 0; k < failed; ++k) {
    const Disc near{robots[k].position, coincidence};
    for (const std::size_t m : index.InDiscs({&near, 1})) {
      if (m >= k) break;
      if ((robots[m].position - robots[k].position).norm() <= coincidence)
        throw std::invalid_argument(RobotName(robots, k) + ": position coincides with " + RobotName(robots, m));
    }
  }
  if (problem) throw std::invalid_argument(RobotName(robots, failed) + ": " + *problem);
}

}  // namespace cuvtrack::geometry
