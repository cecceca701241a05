#include "core/oracle/team_geometry.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include <Eigen/Geometry>

#include "core/agent/exchange_set.h"
#include "core/geometry/diagram.h"

namespace cuvtrack::oracle {

std::vector<std::int32_t> BruteForceExchangeSet(std::span<const int> ids, std::span<const geometry::Polygon> cells,
                                                const geometry::Polygon& region) {
  if (ids.size() != cells.size()) throw std::invalid_argument("BruteForceExchangeSet: ids and cells differ in length");
  std::vector<std::int32_t> result;
  // Boxes first: most cells of a large team are far from the region. Boxes that merely touch
  // go on to the exact test, so the result is agent::RegionMeetsCell's.
  Eigen::AlignedBox2d box;
  for (const geometry::Vec2& v : region) box.extend(v);
  for (std::size_t k = 0; k < ids.size(); ++k) {
    Eigen::AlignedBox2d cell_box;
    for (const geometry::Vec2& v : cells[k]) cell_box.extend(v);
    if (!box.isEmpty() && !cell_box.isEmpty() && !box.intersects(cell_box)) continue;
    if (agent::RegionMeetsCell(region, cells[k])) result.push_back(ids[k]);
  }
  std::sort(result.begin(), result.end());
  return result;
}

TeamGeometry MakeTeamGeometry(std::vector<int> ids, std::vector<geometry::Polygon> cuv,
                              std::vector<std::vector<std::int32_t>> voronoi_neighbors, double environment_diameter) {
  const std::size_t n = ids.size();
  if (cuv.size() != n || voronoi_neighbors.size() != n) {
    throw std::invalid_argument("MakeTeamGeometry: ids, cells and neighbour lists differ in length");
  }
  TeamGeometry team{std::move(ids), std::move(cuv), std::move(voronoi_neighbors), {}};
  // Bounding boxes first: most pairs of a large team are far apart.
  std::vector<Eigen::AlignedBox2d> boxes(n);
  const double tolerance = 1e-9 * environment_diameter;
  for (std::size_t i = 0; i < n; ++i) {
    for (const geometry::Vec2& v : team.cuv[i]) boxes[i].extend(v);
  }
  team.overlap_neighbors.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      if (boxes[i].isEmpty() || boxes[j].isEmpty()) continue;
      if (boxes[i].exteriorDistance(boxes[j]) > tolerance) continue;
      if (agent::CellsOverlap(team.cuv[i], team.cuv[j], environment_diameter)) {
        team.overlap_neighbors[i].push_back(team.ids[j]);
        team.overlap_neighbors[j].push_back(team.ids[i]);
      }
    }
  }
  for (auto& list : team.overlap_neighbors) std::sort(list.begin(), list.end());
  return team;
}

TeamGeometry ComputeTeamGeometry(const geometry::Environment& environment,
                                 std::span<const geometry::RobotEstimate> robots) {
  // The indexed diagram, not one ComputeCuvCell per robot against the whole team: that costs
  // O(n) candidates per constraint pair, O(n³) for the team, and a 400-robot exploration spent
  // 97 % of its time here. ComputeDiagram equals the scan bit for bit (IndexedDiagramEqualsScan).
  std::vector<int> ids;
  std::vector<geometry::Polygon> cuv;
  std::vector<std::vector<std::int32_t>> voronoi_neighbors;
  for (geometry::RobotCells& cells : geometry::ComputeDiagram(environment, robots, 0.0)) {
    ids.push_back(cells.id);
    cuv.push_back(std::move(cells.cuv));
    voronoi_neighbors.emplace_back(cells.voronoi_neighbors.begin(), cells.voronoi_neighbors.end());
  }
  return MakeTeamGeometry(std::move(ids), std::move(cuv), std::move(voronoi_neighbors), environment.diameter());
}

}  // namespace cuvtrack::oracle
