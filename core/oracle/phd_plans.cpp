#include "core/oracle/phd_plans.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "core/agent/agent.h"
#include "core/agent/phd_regions.h"
#include "core/phd/particle_grid.h"
#include "core/phd/phd_filter.h"

namespace cuvtrack::oracle {

using agent::PhdAgentConfig;
using agent::PhdStepPlan;
using agent::PhdVariant;
namespace ids = agent::ids;

namespace {

// True when p lies strictly inside the convex CCW polygon (exact orientation tests).
bool StrictlyInside(const geometry::Polygon& polygon, const geometry::Vec2& p) {
  if (polygon.size() < 3) return false;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    if (phd::Orientation(polygon[k], polygon[(k + 1) % polygon.size()], p) <= 0) return false;
  }
  return true;
}

}  // namespace

std::vector<geometry::Polygon> LowerOverlapCells(const TeamGeometry& team, std::size_t k) {
  std::vector<geometry::Polygon> cells;
  for (std::size_t j = 0; j < team.ids.size(); ++j) {
    if (team.ids[j] < team.ids[k] && ids::Contains(team.overlap_neighbors[k], team.ids[j])) cells.push_back(team.cuv[j]);
  }
  return cells;
}

std::vector<PhdStepPlan> ComputePhdStepPlans(const agent::PhdContext& context, const TeamGeometry& before,
                                             const TeamGeometry& now, std::span<const PhdRobotStep> step,
                                             PhdVariant variant) {
  const std::size_t n = now.ids.size();
  if (before.ids != now.ids || step.size() != n) {
    throw std::invalid_argument("ComputePhdStepPlans: every epoch must list the same robots");
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (step[k].estimate.id != now.ids[k]) throw std::invalid_argument("ComputePhdStepPlans: robot ids differ between epochs");
  }
  const std::vector<int>& ids = now.ids;
  std::vector<PhdStepPlan> plans(n);
  for (std::size_t k = 0; k < n; ++k) {
    PhdStepPlan& plan = plans[k];
    plan.cell = now.cuv[k];
    plan.lower_overlap_cells = LowerOverlapCells(now, k);
    plan.suppliers = BruteForceExchangeSet(ids, before.cuv, agent::ExpandedCell(context, now.cuv[k]));
    ids::Erase(&plan.suppliers, ids[k]);
    plan.scan = phd::SensorScan{ids[k], step[k].estimate.position, step[k].measurements};
    const geometry::Polygon fov = agent::FieldOfViewPolygon(context, step[k].estimate.position);
    plan.local_update = variant == PhdVariant::kPaperLocalShortcut &&
                        std::all_of(fov.begin(), fov.end(), [&](const geometry::Vec2& p) { return StrictlyInside(now.cuv[k], p); });
    if (!plan.local_update) plan.scan_holders = BruteForceExchangeSet(ids, now.cuv, fov);
  }
  // Inverse lists by a pass over the forward ones (ids ascend within each list, and robots are
  // visited in id order, so the inverse lists come out ascending after one sort).
  std::vector<std::size_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return ids[a] < ids[b]; });
  const auto index_of = [&](std::int32_t id) {
    const auto it = std::lower_bound(order.begin(), order.end(), id, [&](std::size_t a, std::int32_t v) { return ids[a] < v; });
    return *it;
  };
  for (const std::size_t j : order) {
    for (const std::int32_t k : plans[j].suppliers) plans[index_of(k)].customers.push_back(ids[j]);
    for (const std::int32_t k : plans[j].scan_holders) plans[index_of(k)].holder_scans.push_back(ids[j]);
  }
  return plans;
}

std::vector<PhdAgentConfig> ComputePhdPlans(std::shared_ptr<const agent::PhdContext> context,
                                            const geometry::Environment& environment,
                                            const std::vector<std::vector<PhdRobotStep>>& team, PhdVariant variant) {
  if (!context) throw std::invalid_argument("ComputePhdPlans: context is required");
  if (team.size() < 2) throw std::invalid_argument("ComputePhdPlans: need epoch 0 and at least one filter step");
  const std::size_t n = team[0].size();
  std::vector<TeamGeometry> geometry;
  for (const std::vector<PhdRobotStep>& epoch : team) {
    std::vector<geometry::RobotEstimate> estimates;
    for (const PhdRobotStep& r : epoch) estimates.push_back(r.estimate);
    geometry.push_back(ComputeTeamGeometry(environment, estimates));
  }
  std::vector<std::vector<PhdStepPlan>> plans(n);
  for (std::size_t e = 1; e < team.size(); ++e) {
    std::vector<PhdStepPlan> step = ComputePhdStepPlans(*context, geometry[e - 1], geometry[e], team[e], variant);
    for (std::size_t k = 0; k < n; ++k) plans[k].push_back(std::move(step[k]));
  }
  std::vector<PhdAgentConfig> configs;
  for (std::size_t k = 0; k < n; ++k) {
    configs.push_back(PhdAgentConfig{.id = geometry[0].ids[k],
                                     .context = context,
                                     .variant = variant,
                                     .initial_cell = geometry[0].cuv[k],
                                     .initial_lower_overlap_cells = LowerOverlapCells(geometry[0], k),
                                     .steps = std::make_shared<const std::vector<PhdStepPlan>>(std::move(plans[k])),
                                     .record_history = true});
  }
  return configs;
}

}  // namespace cuvtrack::oracle
