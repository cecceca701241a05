#include "harness/sim/distributed_tracker.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "harness/network/scheduler.h"

namespace cuvtrack::sim {
namespace {

const agent::PhdAgent& AsPhdAgent(const agent::Agent& a) { return static_cast<const agent::PhdAgent&>(a); }

void DeliverEpoch(network::World* world, int epoch) {
  // Generous: an epoch sends a few messages per robot and neighbour.
  const std::int64_t budget = 1000 + 100'000 * static_cast<std::int64_t>(world->agents().size());
  static_cast<void>(network::DeliverInLockstep(*world, budget));
  for (const auto& a : world->agents()) {
    const agent::PhdAgent& robot = AsPhdAgent(*a);
    if (!robot.finished() || robot.completed_epochs() != epoch) {
      throw std::runtime_error("epoch " + std::to_string(epoch) + ": the PHD protocol of robot " + std::to_string(a->id()) +
                               " did not finish");
    }
  }
}

}  // namespace

agent::TeamGeometry TeamFromDiagram(std::span<const geometry::RobotCells> cells, bool voronoi_cells,
                                    double environment_diameter) {
  std::vector<int> ids;
  std::vector<geometry::Polygon> owned;
  std::vector<std::vector<std::int32_t>> neighbors;
  for (const geometry::RobotCells& c : cells) {
    ids.push_back(c.id);
    owned.push_back(voronoi_cells ? c.voronoi : c.cuv);
    neighbors.emplace_back(c.voronoi_neighbors.begin(), c.voronoi_neighbors.end());
  }
  return agent::MakeTeamGeometry(std::move(ids), std::move(owned), std::move(neighbors), environment_diameter);
}

DistributedTracker::DistributedTracker(const phd::PhdParams& params, agent::TeamGeometry initial, bool check_oracle)
    : context_(std::make_shared<const agent::PhdContext>(params)), before_(std::move(initial)) {
  std::vector<std::unique_ptr<agent::Agent>> agents;
  const auto no_plans = std::make_shared<const std::vector<agent::PhdStepPlan>>();
  for (std::size_t k = 0; k < before_.ids.size(); ++k) {
    agents.push_back(std::make_unique<agent::PhdAgent>(agent::PhdAgentConfig{.id = before_.ids[k],
                                                                              .context = context_,
                                                                              .variant = agent::PhdVariant::kFixed,
                                                                              .initial_cell = before_.cuv[k],
                                                                              .initial_lower_overlap_cells =
                                                                                  agent::LowerOverlapCells(before_, k),
                                                                              .steps = no_plans,
                                                                              .record_history = false}));
  }
  world_ = std::make_unique<network::World>(std::move(agents));
  DeliverEpoch(world_.get(), 0);
  if (check_oracle) oracle_.emplace(params);
}

void DistributedTracker::Step(int epoch, agent::TeamGeometry now, std::span<const agent::PhdRobotStep> robots) {
  std::vector<agent::PhdStepPlan> plans = agent::ComputePhdStepPlans(*context_, before_, now, robots, agent::PhdVariant::kFixed);
  for (std::size_t k = 0; k < plans.size(); ++k) {
    static_cast<agent::PhdAgent&>(world_->mutable_agent(now.ids[k])).AppendStep(std::move(plans[k]));
    world_->Tick(now.ids[k]);
  }
  DeliverEpoch(world_.get(), epoch);
  before_ = std::move(now);
  weights_.assign(static_cast<std::size_t>(context_->grid.size()), 0.0);
  for (const auto& a : world_->agents()) {
    const agent::PhdAgent& robot = AsPhdAgent(*a);
    for (std::size_t k = 0; k < robot.particle_ids().size(); ++k) {
      weights_[static_cast<std::size_t>(robot.particle_ids()[k])] = robot.particle_weights()[k];
    }
  }
  if (oracle_) {
    std::vector<phd::SensorScan> scans;
    for (const agent::PhdRobotStep& r : robots) scans.push_back({r.estimate.id, r.estimate.position, r.measurements});
    oracle_->Step(scans);
    const std::span<const double> expected = oracle_->weights();
    if (!std::equal(expected.begin(), expected.end(), weights_.begin(), weights_.end())) ++mismatches_;
  }
}

std::optional<geometry::Vec2> DistributedTracker::Centroid(int id) const {
  const agent::PhdAgent& robot = AsPhdAgent(world_->agent(id));
  double mass = 0.0;
  geometry::Vec2 moment = geometry::Vec2::Zero();
  for (std::size_t k = 0; k < robot.particle_ids().size(); ++k) {
    const double w = robot.particle_weights()[k];
    mass += w;
    moment += w * context_->grid.Position(robot.particle_ids()[k]);
  }
  if (!(mass > 0.0)) return std::nullopt;
  return geometry::Vec2(moment / mass);
}

std::optional<int> DistributedTracker::mismatches() const { return oracle_ ? std::optional<int>(mismatches_) : std::nullopt; }

agent::PhdTraffic DistributedTracker::Traffic() const {
  agent::PhdTraffic total;
  for (const auto& a : world_->agents()) {
    const agent::PhdTraffic& t = AsPhdAgent(*a).traffic();
    total.messages += t.messages;
    total.bytes += t.bytes;
  }
  return total;
}

}  // namespace cuvtrack::sim
