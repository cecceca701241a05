/// @file
/// The whole-robot agents on generated closed loops: teams of 2–7 robots with random fields,
/// uncertainty, sensors, targets and radio ranges, several steps, under random and PCT orders.
/// Every in-loop claim (cells, exchange sets, the PHD bit for bit, particles, coverage, CAR
/// separation, deadlock freedom) holds whenever every robot's knowledge is certified; with too
/// short a radio range, the cells of the certified robots still equal the centralized ones and
/// the true positions stay inside their CUV cells.

#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include "harness/network/explorer.h"
#include "harness/network/scenario.h"
#include "harness/network/scheduler.h"
#include "harness/sim/closed_loop.h"

namespace cuvtrack::sim {
namespace {

// A generated closed loop as a model; the case is discarded when its team cannot be placed.
network::Model GenerateLoop(bool finite_range) {
  const int width = *rc::gen::inRange(8, 21);
  const int height = *rc::gen::inRange(8, 21);
  const int robots = *rc::gen::inRange(2, 8);
  const double sigma_low = *rc::gen::inRange(0, 20) / 100.0;
  const double sigma_high = sigma_low + *rc::gen::inRange(0, 20) / 100.0;
  nlohmann::json d = {{"environment", {{"width", width}, {"height", height}}},
                      {"duration", *rc::gen::inRange(1, 4)},
                      {"seed", static_cast<std::uint64_t>(*rc::gen::inRange(1, 1000000))},
                      {"task", "tracking"},
                      {"robots", {{"count", robots}, {"placement", "random"}, {"sigma", {sigma_low, sigma_high}},
                                  {"max_speed", *rc::gen::inRange(1, 4)}}},
                      {"targets", {{"count", *rc::gen::inRange(0, 5)}, {"motion", *rc::gen::element("static", "random_walk")}}},
                      {"filter", {{"sensor_range", *rc::gen::inRange(2, 6)}, {"clutter_rate", *rc::gen::inRange(0, 3) / 2.0}}}};
  if (finite_range) d["comm_range"] = *rc::gen::inRange(3, 25);
  try {
    return BuildClosedLoopModel(ParseSimScenarioJson(d));
  } catch (const network::ScenarioError&) {
    RC_DISCARD("the team cannot be placed");
  }
}

const ClosedLoop& LoopOf(const network::World& world) { return static_cast<const ClosedLoop&>(*world.driver()); }

RC_GTEST_PROP(RobotProperties, EveryClaimHoldsUnderRandomAndPctOrders, ()) {
  const network::Model model = GenerateLoop(false);
  for (const network::Strategy strategy : {network::Strategy::kRandom, network::Strategy::kPct}) {
    network::ExploreOptions options;
    options.strategy = strategy;
    options.schedules = 3;
    options.seed = *rc::gen::inRange<std::uint64_t>(1, 1'000'000);
    options.shrink = false;
    const network::ExploreResult result = network::Explore(model, options);
    for (const network::Report& r : result.violations) RC_FAIL(r.property + ": " + r.detail);
    for (const network::Report& r : result.deadlocks) RC_FAIL("deadlock: " + r.detail);
  }
}

RC_GTEST_PROP(RobotProperties, CertifiedCellsMatchWhateverTheRadioRange, ()) {
  const network::Model model = GenerateLoop(true);
  network::RandomPolicy policy(*rc::gen::inRange<std::uint64_t>(1, 1'000'000));
  const network::RunOutcome run = network::RunWithPolicy(model, policy, nullptr, 10'000'000);
  RC_ASSERT(!run.step_limit_hit);
  // Replay to reach the final world (RunOutcome keeps the schedule, not the world).
  network::World world = model.initial;
  for (const network::Step& step : run.schedule) world.Apply(step);
  for (const network::Finding& f : LoopOf(world).findings()) {
    RC_ASSERT(f.property != std::string(kCellsMatchCentralized));
    RC_ASSERT(f.property != std::string(kCuvCoverage));
    if (LoopOf(world).check_stats().uncertified_cells == 0) RC_FAIL("certified loop: " + f.property + ": " + f.detail);
  }
}

}  // namespace
}  // namespace cuvtrack::sim
