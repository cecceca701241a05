#include "core/geometry/voronoi.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

#include "core/geometry/internal/labelled_polygon.h"

namespace cuvtrack::geometry {
namespace {

std::string RobotName(std::span<const RobotEstimate> robots, std::size_t k) {
  return "robots[" + std::to_string(k) + "] (id " + std::to_string(robots[k].id) + ")";
}

}  // namespace

VoronoiCell ComputeVoronoiCell(const Environment& environment, std::span<const RobotEstimate> robots,
                               std::size_t index) {
  const Vec2& self = robots[index].position;
  internal::LabelledPolygon cell = internal::LabelAsWalls(environment.polygon());
  // Rounding depends on the order of the clips, so clip in a canonical order that does not
  // depend on how the caller lists the robots: nearest first (far ones then rarely cut), ties
  // by id. A robot that knows only its neighbourhood then gets the whole-team cell bit for bit.
  std::vector<std::size_t> order;
  order.reserve(robots.size());
  for (std::size_t j = 0; j < robots.size(); ++j) {
    if (j != index) order.push_back(j);
  }
  std::vector<double> distance(robots.size());
  for (const std::size_t j : order) distance[j] = (robots[j].position - self).squaredNorm();
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return distance[a] != distance[b] ? distance[a] < distance[b] : robots[a].id < robots[b].id;
  });
  for (const std::size_t j : order) {
    if (cell.empty()) break;
    // ‖x − q̂_i‖ ≤ ‖x − q̂_j‖  ⇔  (q̂_j − q̂_i)·x ≤ (q̂_j − q̂_i)·(q̂_i + q̂_j)/2.
    const Vec2 normal = robots[j].position - self;
    cell = internal::ClipLabelled(cell, normal, normal.dot(0.5 * (self + robots[j].position)), static_cast<int>(j));
  }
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

void ValidateRobots(const Environment& environment, std::span<const RobotEstimate> robots) {
  std::map<int, std::size_t> seen_ids;
  const double coincidence = 1e-12 * environment.diameter();
  for (std::size_t k = 0; k < robots.size(); ++k) {
    const RobotEstimate& r = robots[k];
    if (auto [it, fresh] = seen_ids.emplace(r.id, k); !fresh)
      throw std::invalid_argument(RobotName(robots, k) + ": id repeats robots[" + std::to_string(it->second) + "]");
    if (!r.position.allFinite()) throw std::invalid_argument(RobotName(robots, k) + ": position is not finite");
    if (!environment.Contains(r.position))
      throw std::invalid_argument(RobotName(robots, k) + ": position lies outside the environment");
    if (!std::isfinite(r.rho) || r.rho < 0.0)
      throw std::invalid_argument(RobotName(robots, k) + ": rho must be finite and non-negative");
    for (std::size_t m = 0; m < k; ++m)
      if ((robots[m].position - r.position).norm() <= coincidence)
        throw std::invalid_argument(RobotName(robots, k) + ": position coincides with " + RobotName(robots, m));
  }
}

}  // namespace cuvtrack::geometry
