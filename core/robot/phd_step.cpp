// Step planning: the plan of the robot's PHD step, assembled from what it learnt this epoch.
#include "core/robot/robot_agent.h"

#include <algorithm>

#include <Eigen/Geometry>

#include "core/agent/exchange_set.h"
#include "core/robot/internal/bounds.h"
#include "core/robot/internal/walk_graphs.h"

namespace cuvtrack::robot {

using agent::Outbox;
using geometry::Polygon;
using geometry::Vec2;
using internal::kCurrentCells;
using internal::kPreviousCells;
using internal::BoxesMeet;
using internal::GrownBox;

std::vector<Polygon> RobotAgent::LowerOverlapCells() const {
  const Knowledge& k = *knowledge_.at(epoch_);
  std::vector<Polygon> lower;
  for (const std::int32_t j : k.output->overlap_neighbors) {
    if (j < config_.id && config_.seeded_bug != SeededBug::kDesignatesOverlaps) lower.push_back(k.cells.at(j));
  }
  return lower;
}

agent::PhdStepPlan RobotAgent::LocalStepPlan() const {
  agent::PhdStepPlan plan;
  plan.cell = knowledge_.at(epoch_)->output->owned_cell;
  plan.lower_overlap_cells = LowerOverlapCells();
  plan.scan = phd::SensorScan{config_.id, tick_.estimate, tick_.scan};
  return plan;
}

void RobotAgent::StartPhd(Outbox* out) {
  phd_.emplace(agent::PhdAgent(agent::PhdAgentConfig{.id = config_.id,
                                     .context = config_.phd,
                                     .variant = agent::PhdVariant::kFixed,
                                     .initial_cell = knowledge_.at(epoch_)->output->owned_cell,
                                     .initial_lower_overlap_cells = LowerOverlapCells(),
                                     .steps = std::make_shared<const std::vector<agent::PhdStepPlan>>(),
                                     .record_history = config_.record_history,
                                     .first_epoch = epoch_ + 1}));
  SendAll(out, phd_.mut().OnStart());
}

bool RobotAgent::RunHeldStep(Outbox* out) {
  // What arrived is used. Without a plan (the epoch stalled before its walks ended) the robot
  // has no exchanges, but it still has its own scan: it applies it to its own particles,
  // normalized over them alone. The normalizer η_z then lacks the other holders' terms, so a
  // target another robot's particles also see weighs more in this robot's copy for this epoch;
  // the next epoch re-gathers from the designated holders (docs/faults.md).
  agent::PhdStepPlan plan = LocalStepPlan();
  const bool local_scan = agent::RegionMeetsCell(agent::FieldOfViewPolygon(*config_.phd, tick_.estimate), plan.cell);
  if (local_scan) {
    plan.scan_holders = {config_.id};
    plan.holder_scans = {config_.id};
  }
  phd_.mut().AppendStep(std::move(plan));
  SendAll(out, phd_.mut().OnStart());
  return local_scan;
}

std::vector<std::int32_t> RobotAgent::CustomersOfOldCell() const {
  const Knowledge& now = *knowledge_.at(epoch_);
  const EpochOutput& o = *now.output;
  const Polygon& old_cell = knowledge_.at(epoch_ - 1)->output->owned_cell;
  const Eigen::AlignedBox2d old_box = GrownBox(old_cell, 0.0);
  const double expansion = agent::ExpandedCellReach(*config_.phd);
  std::vector<std::int32_t> customers;
  for (const auto& [j, cell] : now.cells) {
    if (!agent::ids::Contains(o.heard, j) || !BoxesMeet(GrownBox(cell, expansion), old_box)) continue;
    const std::optional<bool> visited = VisitAnswerOf(epoch_ - 1, WalkKey(epoch_, j, kPreviousCells), old_cell, cell, {});
    if (visited ? *visited : ExpandedCellMeets(epoch_, j, cell, old_cell)) customers.push_back(j);
  }
  return customers;
}

std::vector<std::int32_t> RobotAgent::ScansOnOwnCell() const {
  const Knowledge& now = *knowledge_.at(epoch_);
  const EpochOutput& o = *now.output;
  const agent::PhdContext& context = *config_.phd;
  std::vector<std::pair<std::int32_t, Vec2>> sensors = {{config_.id, tick_.estimate}};
  for (const std::int32_t j : o.heard) sensors.emplace_back(j, now.beacons.at(j).position);
  std::sort(sensors.begin(), sensors.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  const Eigen::AlignedBox2d cell_box = GrownBox(o.owned_cell, 0.0);
  std::vector<std::int32_t> scans;
  for (const auto& [s, position] : sensors) {
    if (!BoxesMeet(GrownBox(position, agent::FieldOfViewReach(context)), cell_box)) continue;
    const std::optional<bool> visited = VisitAnswerOf(epoch_, WalkKey(epoch_, s, kCurrentCells), o.owned_cell, {}, std::span<const double>(position.data(), 2));
    if (visited ? *visited : FieldOfViewMeets(position, o.owned_cell)) scans.push_back(s);
  }
  return scans;
}

void RobotAgent::StartPhdStep(Outbox* out) {
  Knowledge& now = knowledge_.at(epoch_).mut();
  EpochOutput& o = *now.output;
  o.suppliers = *walk_.result(WalkKey(epoch_, config_.id, kPreviousCells));
  agent::ids::Erase(&o.suppliers, config_.id);
  if (config_.seeded_bug == SeededBug::kSupplierDropped && !o.suppliers.empty()) o.suppliers.pop_back();
  o.scan_holders = *walk_.result(WalkKey(epoch_, config_.id, kCurrentCells));
  o.customers = CustomersOfOldCell();
  o.holder_scans = ScansOnOwnCell();
  agent::PhdStepPlan plan = LocalStepPlan();
  plan.suppliers = o.suppliers;
  plan.customers = o.customers;
  plan.scan_holders = o.scan_holders;
  plan.holder_scans = o.holder_scans;
  if (config_.stale_beacon_epochs > 0) {
    // A robot heard again after a silence held its copies apart from ours: it counts as
    // unclean this epoch, and the next epoch's neighbours re-gather too.
    const std::vector<std::int32_t>& heard_before = knowledge_.at(epoch_ - 1)->output->heard;
    for (const std::int32_t j : o.heard) {
      if (config_.seeded_bug != SeededBug::kRegatherLastHeardOnly || j == o.heard.back()) now.unclean = now.unclean || !agent::ids::Contains(heard_before, j);
    }
    plan.regather = (LastEpochUnclean() || !now.unclean_peers.empty() || now.unclean) && config_.seeded_bug != SeededBug::kRegatherSkipped;
    o.regathered = plan.regather;
  }
  phd_.mut().AppendStep(std::move(plan));
  SendAll(out, phd_.mut().OnStart());
}

}  // namespace cuvtrack::robot
