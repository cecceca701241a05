#pragma once
/// @file
/// `cuv sweep SCENARIO [-j N] [--out DIR] [--trials K] [--format svg|png] [--quiet]`: the
/// trial grid of the scenario's "sweep" object (sim::RunSweep), resumable. Writes
///   DIR/trials/<trial>/metrics.json  one per trial (kept: a rerun reuses them),
///   DIR/summary.csv                  one row per trial,
///   DIR/table.md                     per configuration, mean and range of the plotted metrics,
///   DIR/<plot>[_<panel>].svg          the box plots the sweep names (Fig. 9 / Fig. 11 style).
/// DIR defaults to out/<scenario file stem>.

#include <optional>
#include <ostream>
#include <string>

#include <CLI/CLI.hpp>

#include "harness/cli/command.h"

namespace cuvtrack::cli {

/// What `cuv sweep` was asked to do.
struct SweepCommandOptions {
  std::string scenario_path;
  std::string out_dir;
  int jobs = 1;
  std::optional<int> trials;   ///< Replaces sweep.trials (a reduced sweep).
  std::string format = "svg";
  bool quiet = false;
};

/// Runs `cuv sweep`: kExitOk, kExitBadInput (one error line), or kExitFailure.
[[nodiscard]] int RunSweepCommand(const SweepCommandOptions& options, std::ostream& out, std::ostream& err);

/// Registers the `sweep` subcommand.
void AddSweepCommand(CLI::App& app, CommandResult& result);

}  // namespace cuvtrack::cli
