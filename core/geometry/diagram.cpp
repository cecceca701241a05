#include "core/geometry/diagram.h"

#include <cmath>
#include <stdexcept>

#include "core/geometry/car.h"
#include "core/geometry/voronoi.h"

namespace cuvtrack::geometry {

std::vector<RobotCells> ComputeDiagram(const Environment& environment, std::span<const RobotEstimate> robots,
                                       double b_buffer, const CuvOptions& options) {
  if (!std::isfinite(b_buffer) || b_buffer < 0.0)
    throw std::invalid_argument("b_buffer: must be finite and non-negative");
  ValidateRobots(environment, robots);
  std::vector<RobotCells> cells;
  cells.reserve(robots.size());
  for (std::size_t i = 0; i < robots.size(); ++i) {
    VoronoiCell voronoi = ComputeVoronoiCell(environment, robots, i);
    CuvCell cuv = ComputeCuvCell(environment, robots, i, options);
    RobotCells out;
    out.id = robots[i].id;
    out.rho = robots[i].rho;
    // Def. 4 uses b_i = ρ_i; with overlapping balls the CAR guarantee is void (DESIGN.md §3).
    if (cuv.ball_overlaps.empty()) out.car = ComputeCar(voronoi.polygon, robots[i].rho, b_buffer);
    out.voronoi = std::move(voronoi.polygon);
    out.voronoi_neighbors = std::move(voronoi.neighbors);
    out.cuv = std::move(cuv.polygon);
    out.cuv_neighbors = std::move(cuv.cuv_neighbors);
    out.ball_overlaps = std::move(cuv.ball_overlaps);
    cells.push_back(std::move(out));
  }
  return cells;
}

}  // namespace cuvtrack::geometry
