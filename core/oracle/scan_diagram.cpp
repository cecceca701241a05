#include "core/oracle/scan_diagram.h"

#include <algorithm>
#include <utility>

#include "core/geometry/cuv_cell.h"
#include "core/geometry/voronoi.h"

namespace cuvtrack::oracle {
namespace {

using geometry::RobotEstimate;

// The reference's range query: scans the team for the robots within `radius` of
// robots[index], plus every robot whose ball overlaps its ball (those are reported as
// overlaps however far their centres are).
geometry::NeighborhoodQuery ScanQuery(std::span<const RobotEstimate> robots, std::size_t index) {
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

// The reference's first query radius: the farthest Voronoi neighbour, found by a scan.
double ScanReach(std::span<const RobotEstimate> robots, std::size_t index, const std::vector<int>& neighbor_ids) {
  double reach = 0.0;
  for (const RobotEstimate& r : robots)
    if (std::binary_search(neighbor_ids.begin(), neighbor_ids.end(), r.id))
      reach = std::max(reach, (r.position - robots[index].position).norm());
  return reach;
}


geometry::RobotCells CellsByScan(const geometry::Environment& environment, std::span<const RobotEstimate> robots,
                                 std::size_t index, double b_buffer, const geometry::CuvOptions& options) {
  geometry::VoronoiCell voronoi = geometry::ComputeVoronoiCell(environment, robots, index);
  geometry::LocalCuvCell local = geometry::ComputeLocalCuvCell(environment, robots[index], ScanQuery(robots, index),
                                                               ScanReach(robots, index, voronoi.neighbors), options);
  return geometry::AssembleRobotCells(robots[index], std::move(voronoi), std::move(local), b_buffer);
}

}  // namespace

std::vector<geometry::RobotCells> ComputeDiagramByScan(const geometry::Environment& environment,
                                                       std::span<const RobotEstimate> robots, double b_buffer,
                                                       const geometry::CuvOptions& options) {
  geometry::ValidateBBuffer(b_buffer);
  geometry::ValidateRobots(environment, robots);
  std::vector<geometry::RobotCells> cells;
  cells.reserve(robots.size());
  for (std::size_t i = 0; i < robots.size(); ++i) cells.push_back(CellsByScan(environment, robots, i, b_buffer, options));
  return cells;
}

}  // namespace cuvtrack::oracle
