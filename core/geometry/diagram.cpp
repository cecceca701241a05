#include "core/geometry/diagram.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <utility>

#include "core/geometry/car.h"
#include "core/geometry/point_index.h"
#include "core/geometry/internal/voronoi_near.h"
#include "core/geometry/voronoi.h"

namespace cuvtrack::geometry {
namespace {

/// The team indexed once for every robot's queries: positions in a kd-tree, and the largest ρ
/// (a ball overlap can be any distance up to ρ_i + max ρ).
class IndexedTeam {
 public:
  explicit IndexedTeam(std::span<const RobotEstimate> robots) : robots_(robots), positions_(Positions(robots)) {
    for (const RobotEstimate& r : robots) max_rho_ = std::max(max_rho_, r.rho);
  }

  [[nodiscard]] const PointIndex& positions() const { return positions_; }

  /// The robots in the discs and those whose ball overlaps robots[index]'s, never itself.
  [[nodiscard]] RegionQuery Query(std::size_t index) const {
    return [this, index](std::span<const Disc> discs, const Disc& within) {
      const Disc overlaps{robots_[index].position, robots_[index].rho + max_rho_};
      const Disc everywhere{Vec2::Zero(), std::numeric_limits<double>::infinity()};
      // Both answers ascending, each index once: their union is a merge.
      thread_local std::vector<std::size_t> near;
      thread_local std::vector<std::size_t> touching;
      thread_local std::vector<std::size_t> both;
      positions_.InDiscsInto(discs, within, near);
      positions_.InDiscsInto({&overlaps, 1}, everywhere, touching);
      both.clear();
      std::set_union(near.begin(), near.end(), touching.begin(), touching.end(), std::back_inserter(both));
      std::vector<RobotEstimate> found;
      found.reserve(both.size());
      for (const std::size_t j : both)
        if (j != index) found.push_back(robots_[j]);
      return found;
    };
  }

 private:
  static std::vector<Vec2> Positions(std::span<const RobotEstimate> robots) {
    std::vector<Vec2> out;
    out.reserve(robots.size());
    for (const RobotEstimate& r : robots) out.push_back(r.position);
    return out;
  }

  std::span<const RobotEstimate> robots_;
  PointIndex positions_;
  double max_rho_ = 0.0;
};

/// `start` seeds the local rule's first query; empty means V_i.
RobotCells CellsFromIndex(const Environment& environment, std::span<const RobotEstimate> robots, std::size_t index,
                          const IndexedTeam& team, double b_buffer, const CuvOptions& options, const Polygon& start = {}) {
  VoronoiCell voronoi = internal::ComputeVoronoiCellNear(environment, robots, index, team.positions());
  LocalCuvCell local = ComputeLocalCuvCellInRegion(environment, robots[index], team.Query(index),
                                                   start.empty() ? voronoi.polygon : start, options);
  return AssembleRobotCells(robots[index], std::move(voronoi), std::move(local), b_buffer);
}

}  // namespace

RobotCells AssembleRobotCells(const RobotEstimate& self, VoronoiCell voronoi, LocalCuvCell local, double b_buffer) {
  CuvCell& cuv = local.cell;
  RobotCells out;
  out.id = self.id;
  out.rho = self.rho;
  // Def. 4 uses b_i = ρ_i; with overlapping balls the CAR guarantee is void (docs/design.md §3).
  if (cuv.ball_overlaps.empty()) out.car = ComputeCar(voronoi.polygon, self.rho, b_buffer);
  out.voronoi = std::move(voronoi.polygon);
  out.voronoi_neighbors = std::move(voronoi.neighbors);
  out.cuv = std::move(cuv.polygon);
  out.cuv_neighbors = std::move(cuv.cuv_neighbors);
  out.ball_overlaps = std::move(cuv.ball_overlaps);
  out.discovery_radius = local.discovery_radius;
  return out;
}

void ValidateBBuffer(double b_buffer) {
  if (!std::isfinite(b_buffer) || b_buffer < 0.0)
    throw std::invalid_argument("b_buffer: must be finite and non-negative");
}

RobotCells ComputeRobotCells(const Environment& environment, std::span<const RobotEstimate> robots, std::size_t index,
                             double b_buffer, const CuvOptions& options) {
  return CellsFromIndex(environment, robots, index, IndexedTeam(robots), b_buffer, options);
}

RobotCells ComputeRobotCellsFrom(const Environment& environment, std::span<const RobotEstimate> robots, std::size_t index,
                                 const Polygon& start, double b_buffer, const CuvOptions& options) {
  return CellsFromIndex(environment, robots, index, IndexedTeam(robots), b_buffer, options, start);
}

std::vector<RobotCells> ComputeDiagram(const Environment& environment, std::span<const RobotEstimate> robots,
                                       double b_buffer, const CuvOptions& options) {
  ValidateBBuffer(b_buffer);
  ValidateRobots(environment, robots);
  const IndexedTeam team(robots);
  std::vector<RobotCells> cells;
  cells.reserve(robots.size());
  for (std::size_t i = 0; i < robots.size(); ++i)
    cells.push_back(CellsFromIndex(environment, robots, i, team, b_buffer, options));
  return cells;
}

}  // namespace cuvtrack::geometry
