#pragma once
/// @file
/// `cuv team SCENARIO.json [--out TEAM.json]`: the team file (onboard/team_file.h) of a
/// closed-loop scenario, the configuration the robot node (turtlebot3/) runs with. Its robots
/// are those `cuv run` simulates: the same values through the same builder
/// (onboard::MakeRobotConfig), derived from the scenario's seed as the closed loop derives
/// them (ρ̄, b, r_comm, the arrival tolerances). Without --out it prints the file.

#include <ostream>
#include <string>

#include <CLI/CLI.hpp>

#include "harness/cli/command.h"

namespace cuvtrack::cli {

/// What `cuv team` was asked to do.
struct TeamOptions {
  std::string scenario_path;  ///< A closed-loop scenario (one with a "task").
  std::string out_path;       ///< Where to write (atomically); empty: standard output.
};

/// Runs `cuv team`. Returns kExitOk, kExitBadInput (one error line) for a scenario that is
/// malformed or whose team cannot be placed, kExitFailure when the output cannot be written.
[[nodiscard]] int RunTeam(const TeamOptions& options, std::ostream& out, std::ostream& err);

/// Registers the `team` subcommand on `app`; when it runs, its exit code lands in `result`.
void AddTeamCommand(CLI::App& app, CommandResult& result);

}  // namespace cuvtrack::cli
