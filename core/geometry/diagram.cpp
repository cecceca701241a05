#include "core/geometry/diagram.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/geometry/car.h"
#include "core/geometry/voronoi.h"

namespace cuvtrack::geometry {
namespace {

/// Robots within `radius` of robots[index], plus every robot whose ball overlaps its ball (those
/// are reported as overlaps however far their centres are).
NeighborhoodQuery RangeQuery(std::span<const RobotEstimate> robots, std::size_t index) {
  return [robots, index](double radius) {
    const RobotEstimate& self = robots[index];
    std::vector<RobotEstimate> near;
    for (std::size_t j = 0; j < robots.size(); ++j) {
      if (j == index) continue;
      const double distance = (robots[j].position - self.position).norm();
      if (distance <= radius || distance <= self.rho + robots[j].rho) near.push_back(robots[j]);
    }
    return near;
  };
}

/// Distance to the farthest Voronoi neighbour: the first range query of the local rule.
double VoronoiNeighborReach(std::span<const RobotEstimate> robots, std::size_t index,
                            const std::vector<int>& neighbor_ids) {
  double reach = 0.0;
  for (const RobotEstimate& r : robots)
    if (std::binary_search(neighbor_ids.begin(), neighbor_ids.end(), r.id))
      reach = std::max(reach, (r.position - robots[index].position).norm());
  return reach;
}

}  // namespace

RobotCells ComputeRobotCells(const Environment& environment, std::span<const RobotEstimate> robots, std::size_t index,
                             double b_buffer, const CuvOptions& options) {
  VoronoiCell voronoi = ComputeVoronoiCell(environment, robots, index);
  LocalCuvCell local = ComputeLocalCuvCell(environment, robots[index], RangeQuery(robots, index),
                                           VoronoiNeighborReach(robots, index, voronoi.neighbors), options);
  CuvCell& cuv = local.cell;
  RobotCells out;
  out.id = robots[index].id;
  out.rho = robots[index].rho;
  // Def. 4 uses b_i = ρ_i; with overlapping balls the CAR guarantee is void (docs/design.md §3).
  if (cuv.ball_overlaps.empty()) out.car = ComputeCar(voronoi.polygon, robots[index].rho, b_buffer);
  out.voronoi = std::move(voronoi.polygon);
  out.voronoi_neighbors = std::move(voronoi.neighbors);
  out.cuv = std::move(cuv.polygon);
  out.cuv_neighbors = std::move(cuv.cuv_neighbors);
  out.ball_overlaps = std::move(cuv.ball_overlaps);
  out.discovery_radius = local.discovery_radius;
  return out;
}

std::vector<RobotCells> ComputeDiagram(const Environment& environment, std::span<const RobotEstimate> robots,
                                       double b_buffer, const CuvOptions& options) {
  if (!std::isfinite(b_buffer) || b_buffer < 0.0)
    throw std::invalid_argument("b_buffer: must be finite and non-negative");
  ValidateRobots(environment, robots);
  std::vector<RobotCells> cells;
  cells.reserve(robots.size());
  for (std::size_t i = 0; i < robots.size(); ++i) cells.push_back(ComputeRobotCells(environment, robots, i, b_buffer, options));
  return cells;
}

}  // namespace cuvtrack::geometry
