/// @file
/// `cuv`: the cuvtrack command-line tool. Each subcommand lives in its own
/// `<name>_command.{h,cpp}` and registers itself here.

#include <string>

#include <CLI/CLI.hpp>

#include "harness/cli/cells_command.h"
#include "harness/cli/command.h"
#include "harness/cli/explore_command.h"
#include "harness/cli/ospa_command.h"
#include "harness/cli/replay_command.h"
#include "harness/cli/run_command.h"
#include "harness/cli/sweep_command.h"
#include "harness/cli/team_command.h"

int main(int argc, char** argv) {
  CLI::App app{"cuvtrack: the convex uncertain Voronoi diagram and its distributed algorithms, verified.", "cuv"};
  app.set_version_flag("--version", std::string("cuv ") + CUVTRACK_VERSION);
  app.require_subcommand(1);
  app.footer("Run 'cuv SUBCOMMAND --help' for its input and output.\n"
             "Exit codes: 0 success, 1 failure (e.g. an output file), 2 bad input or usage.");
  cuvtrack::cli::CommandResult result;
  cuvtrack::cli::AddCellsCommand(app, result);
  cuvtrack::cli::AddExploreCommand(app, result);
  cuvtrack::cli::AddOspaCommand(app, result);
  cuvtrack::cli::AddReplayCommand(app, result);
  cuvtrack::cli::AddRunCommand(app, result);
  cuvtrack::cli::AddSweepCommand(app, result);
  cuvtrack::cli::AddTeamCommand(app, result);
  return cuvtrack::cli::RunApp(app, argc, argv, result);
}
