#pragma once
/// @file
/// What each in-loop property examined in a run, and the runs in which examining nothing is
/// itself a failure: a check whose gate never opens passes everything, so a run whose world
/// gave a property something to look at and in which it looked at nothing is reported.

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "harness/network/faults.h"
#include "harness/network/run.h"
#include "harness/sim/sim_scenario.h"

namespace cuvtrack::sim {

/// What `property` counts when it examines (e.g. "robot_pairs" for car_separation).
[[nodiscard]] const char* ExaminedUnit(std::string_view property);

/// The in-loop properties that must examine something in a run of `scenario` for `steps`
/// steps under `faults`, sorted. Judged from the scenario, the faults and the steps alone,
/// never from what the robots or the checks did, so a check gated on the wrong condition
/// cannot excuse itself.
[[nodiscard]] std::vector<std::string> PropertiesThatMustExamine(const SimScenario& scenario, const network::FaultSpec& faults, int steps);

/// One finding for each property of `must` that `examined` counts at zero (or not at all).
[[nodiscard]] std::vector<network::Finding> UnexaminedFindings(const std::vector<std::string>& must,
                                                               const std::map<std::string, std::int64_t>& examined);

}  // namespace cuvtrack::sim
