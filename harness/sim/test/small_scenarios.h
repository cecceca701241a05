#pragma once
/// @file
/// Small closed-loop scenarios shared by the closed-loop tests.

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "harness/network/faults.h"
#include "harness/sim/sim_scenario.h"
#include "harness/sim/trial.h"

namespace cuvtrack::sim::test {

/// Five robots tracking three random-walk targets in 16 m × 12 m for 6 steps; `extra` is a JSON
/// merge patch over it (e.g. R"({"faults": "drop=0.1"})").
inline SimScenario SmallTracking(const std::string& extra = "{}") {
  nlohmann::json d = nlohmann::json::parse(R"({
    "environment": {"width": 16, "height": 12}, "duration": 6, "time_step": 1, "seed": 5,
    "task": "tracking", "robots": {"count": 5, "placement": "random", "sigma": [0.1, 0.3], "max_speed": 1},
    "targets": {"count": 3, "motion": "random_walk", "birth_rate": 0.2},
    "filter": {"sensor_range": 3, "clutter_rate": 0.5}})");
  d.merge_patch(nlohmann::json::parse(extra));
  return ParseSimScenarioJson(d);
}

/// SmallTracking(extra) under the faults `spec`, in random delivery order `seed`, with every
/// in-loop property checked; every robot is `bug` (robot::SeededBug, tests of the checks only).
inline TrialResult FaultyTrial(const std::string& spec, std::uint64_t seed, const std::string& extra = "{}",
                               robot::SeededBug bug = robot::SeededBug::kNone) {
  TrialOptions options;
  options.check_oracle = true;
  options.strategy = network::Strategy::kRandom;
  options.schedule_seed = seed;
  options.seeded_bug = bug;
  SimScenario scenario = SmallTracking(extra);
  scenario.faults = network::ParseFaultSpec(spec);
  return RunTrial(scenario, options);
}

}  // namespace cuvtrack::sim::test
