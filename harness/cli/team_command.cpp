#include "harness/cli/team_command.h"

#include <iostream>
#include <memory>

#include "harness/io/output_file.h"
#include "harness/sim/scenario_team.h"
#include "harness/sim/sim_scenario.h"
#include "onboard/team_file.h"

namespace cuvtrack::cli {
namespace {

constexpr const char* kDescription = "Write the team file of a closed-loop scenario: what the robot node (cuvtrack_node) runs with";

int Run(const TeamOptions& options, std::ostream& out) {
  const std::string text = onboard::FormatTeamFile(sim::TeamFileOf(sim::ReadSimScenario(options.scenario_path)));
  if (options.out_path.empty()) {
    out << text << std::flush;
    if (!out) throw io::OutputError("cannot write standard output");
  } else {
    io::WriteFileAtomically(options.out_path, text);
  }
  return kExitOk;
}

}  // namespace

int RunTeam(const TeamOptions& options, std::ostream& out, std::ostream& err) {
  return RunReportingErrors([&] { return Run(options, out); }, err);
}

void AddTeamCommand(CLI::App& app, CommandResult& result) {
  CLI::App* team = app.add_subcommand("team", kDescription);
  auto options = std::make_shared<TeamOptions>();
  team->add_option("SCENARIO", options->scenario_path, "A closed-loop scenario (scenarios/*.json with a \"task\")")->type_name("PATH")->required();
  team->add_option("--out", options->out_path, "Write the team file here (atomically) instead of standard output")->type_name("PATH");
  team->callback([options, &result] { result.exit_code = RunTeam(*options, std::cout, std::cerr); });
}

}  // namespace cuvtrack::cli
