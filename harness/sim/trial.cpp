#include "harness/sim/trial.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "harness/io/run_failure.h"
#include "harness/network/faults.h"
#include "harness/network/run.h"
#include "harness/network/scheduler.h"
#include "harness/sim/closed_loop.h"

namespace cuvtrack::sim {
namespace {

// PCT's bug depth d in a trial (`cuv explore --depth` chooses it for a search).
constexpr int kPctDepth = 3;

// Generous: an epoch sends a few dozen messages per robot.
std::int64_t DeliveryBudget(int robots, int steps) {
  return (static_cast<std::int64_t>(steps) + 1) * (10'000 + 100'000 * static_cast<std::int64_t>(robots));
}

// Delivers until the loop is over, in the chosen order (with faults when configured);
// returns the deliveries made and counts the fault steps in `fault_steps`. PCT's change
// points fall among the first thousandth of the budget (a trial's real length).
std::int64_t Deliver(network::World& world, const TrialOptions& options, const network::FaultSpec& faults,
                     std::int64_t budget, std::int64_t* fault_steps) {
  const bool faulty = faults.any();
  if (options.strategy == network::Strategy::kLockstep && !faulty) return network::DeliverInLockstep(world, budget);
  const std::unique_ptr<network::Policy> policy =
      network::MakePolicy(options.strategy, options.schedule_seed, kPctDepth, std::max<std::int64_t>(1, budget / 1000));
  network::FaultInjector injector(faults, network::FaultStreamSeed(faults, options.schedule_seed));
  network::DriveWithPolicy(world, *policy, faulty ? &injector : nullptr, budget, [fault_steps](network::World& w, const network::Step& step) {
    if (step.action == network::Action::kDeliver) {
      w.Deliver(step.channel);
    } else {
      ++*fault_steps;
      (void)w.Apply(step);
    }
  });
  if (!world.Quiescent()) {
    const std::string what = "delivery did not settle within " + std::to_string(budget) + " steps";
    // Without faults the protocol settles under every order: not settling is a bug. Under
    // faults it is their cost: dup and delay near 1 together multiply the traffic past any budget.
    if (!faulty) throw std::runtime_error(what);
    throw io::RunFailure(what + " (the trial's delivery budget) under faults " + network::FormatFaultSpec(faults) +
                         ": duplicates and delays this likely multiply the traffic past it; lower dup or delay");
  }
  return world.steps();
}

}  // namespace

TrialResult RunTrial(const SimScenario& s, const TrialOptions& options) {
  const network::FaultSpec& faults = s.faults;
  LoopOptions loop_options{.record_frames = options.record_frames,
                           .on_frame = options.on_frame,
                           .checks = options.check_oracle ? LoopPropertyNames() : std::vector<std::string>{},
                           .steps = std::nullopt,
                           .progress = options.progress,
                           .faults = faults,
                           .seeded_bug = options.seeded_bug};
  auto loop = std::make_unique<ClosedLoop>(std::make_shared<const SimScenario>(s), std::move(loop_options));
  std::vector<std::unique_ptr<agent::Agent>> agents = loop->MakeAgents();
  network::World world(std::move(agents), std::move(loop));
  network::ConfigureWorld(faults, &world);
  std::int64_t fault_steps = 0;
  const std::int64_t deliveries = Deliver(world, options, faults, DeliveryBudget(s.robots.count, StepCount(s)), &fault_steps);
  const auto& done = static_cast<const ClosedLoop&>(*world.driver());
  if (!done.done()) throw std::logic_error("RunTrial: the network fell quiet before the trial ended");
  for (const network::Finding& f : done.findings()) {
    if (f.property == network::kDeadlockFree) throw std::runtime_error(f.detail);
  }
  TrialResult result = done.result();
  result.metrics.deliveries = deliveries;
  result.findings = done.findings();
  result.epochs_checked = done.check_stats().epochs_checked;
  result.uncertified_cells = done.check_stats().uncertified_cells;
  result.empty_cars = done.check_stats().empty_cars;
  result.degraded_epochs = done.check_stats().degraded_epochs;
  result.fault_steps = fault_steps;
  result.silent_balls_checked = done.check_stats().silent_balls_checked;
  result.certified_cells_checked = done.check_stats().certified_cells_checked;
  result.certified_beyond_assumption = done.check_stats().certified_beyond_assumption;
  result.gone_obstacles_checked = done.check_stats().gone_obstacles_checked;
  result.regathers_checked = done.check_stats().regathers_checked;
  result.examined = done.check_stats().examined;
  result.reconvergence_epochs = done.check_stats().reconvergence_epochs;
  result.unconverged = done.check_stats().unconverged;
  result.max_divergence = done.check_stats().max_divergence;
  return result;
}

nlohmann::json MetricsJson(const SimScenario& s, const TrialMetrics& m) {
  nlohmann::json j;
  j["scenario"] = s.name;
  j["method"] = std::string(MethodName(s.method));
  j["task"] = std::string(TaskName(s.task));
  j["seed"] = s.seed;
  j["robots"] = s.robots.count;
  j["steps"] = m.steps;
  j["b_buffer"] = m.b_buffer;
  const metrics::CollisionStats& c = m.collisions;
  j["collisions"] = c.ball_overlap_events;
  j["collision_pair_steps"] = c.ball_overlap_pair_steps;
  j["collision_pairs"] = c.ball_overlap_pairs;
  j["contacts"] = c.contact_events;
  j["contact_pair_steps"] = c.contact_pair_steps;
  j["min_ball_gap"] = std::isfinite(c.min_ball_gap) ? nlohmann::json(c.min_ball_gap) : nlohmann::json(nullptr);
  j["min_true_distance"] = std::isfinite(c.min_true_distance) ? nlohmann::json(c.min_true_distance) : nlohmann::json(nullptr);
  j["deadlock_avoidance_steps"] = m.deadlock_avoidance_steps;
  j["no_safe_region_steps"] = m.no_safe_region_steps;
  j["uncertified_cells"] = m.uncertified_cells;
  const auto put = [&j](const char* key, const auto& value) {
    if (value) j[key] = *value;
  };
  put("ospa_mean", m.ospa_mean);
  put("ospa_final", m.ospa_final);
  put("ospa_mean_local_maxima", m.ospa_mean_local_maxima);
  put("ospa_mean_rounded_mass", m.ospa_mean_rounded_mass);
  put("target_count_error_mean", m.target_count_error_mean);
  put("osp", m.osp);
  put("dip", m.dip);
  put("reached_goals", m.reached_goals);
  if (s.task == Task::kGoals) {
    j["goals"] = s.robots.count;
    j["all_goals_reached"] = m.reached_goals && *m.reached_goals == s.robots.count;
    j["all_goals_time"] = m.all_goals_time ? nlohmann::json(*m.all_goals_time) : nlohmann::json(nullptr);
  }
  put("messages_per_robot_step", m.messages_per_robot_step);
  put("bytes_per_robot_step", m.bytes_per_robot_step);
  put("oracle_mismatches", m.oracle_mismatches);
  return j;
}

}  // namespace cuvtrack::sim
