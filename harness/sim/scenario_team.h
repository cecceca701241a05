#pragma once
/// @file
/// The team file (onboard/team_file.h) of a closed-loop scenario: the configuration its robots
/// run with, derived from the scenario's seed as the closed loop derives it. The closed loop
/// configures its own robots through it, so the robots of `cuv run` and those of the robot
/// node given `cuv team`'s output are the same robots.

#include "harness/sim/closed_loop.h"
#include "harness/sim/sim_scenario.h"
#include "onboard/team_file.h"

namespace cuvtrack::sim {

/// The team file of `scenario` whose world starts as `start` (MakeInitialWorld): ρ̄ the
/// largest drawn ρ_i, b as drawn or given, r_comm as given or just over E's diameter, each
/// robot's arrival tolerance its localization error's largest step, the scenario's task
/// models, and the silent-peer rules at their defaults whatever the run injects.
[[nodiscard]] onboard::TeamFile TeamFileOf(const SimScenario& scenario, const InitialWorld& start);

/// The same from the scenario alone. Throws network::ScenarioError when the team cannot be placed.
[[nodiscard]] onboard::TeamFile TeamFileOf(const SimScenario& scenario);

}  // namespace cuvtrack::sim
