#pragma once
/// @file
/// `cuv sweep SCENARIO [-j N] [--out DIR] [--trials K] [--shard I/N] [--format svg|png] [--quiet]`:
/// the trial grid of the scenario's "sweep" object (sim::RunSweep), resumable. Writes
///   DIR/sweep.json                   the manifest (sim::SweepManifest),
///   DIR/trials/<trial>/metrics.json  one per trial (kept: a rerun reuses them),
///   DIR/summary.csv                  one row per trial,
///   DIR/table.md                     per configuration, mean and range of the plotted metrics,
///   DIR/comparison.md                the paper's claims against ours (sim::ComparisonPage), when
///                                    the scenario has a "paper" block,
///   DIR/<plot>[_<panel>].svg          the box plots the sweep names (Fig. 9 / Fig. 11 style).
/// DIR defaults to out/<scenario file stem>. With --shard only sweep.json and the shard's
/// trials. `cuv sweep --merge DIR... [--out OUT]` writes all of the above into OUT from the
/// shards' directories (sim::MergeSweeps), the same bytes as one run of the whole grid.

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "harness/cli/command.h"

namespace cuvtrack::cli {

/// What `cuv sweep` was asked to do.
struct SweepCommandOptions {
  std::string scenario_path;
  std::string out_dir;
  int jobs = 1;
  std::optional<int> trials;   ///< Replaces sweep.trials (a reduced sweep).
  std::optional<std::string> shard;     ///< "I/N": run only that shard (sim::ParseSweepShard).
  std::vector<std::string> merge_dirs;  ///< Non-empty: merge these shard directories instead of running.
  std::string format = "svg";
  bool quiet = false;
};

/// Runs `cuv sweep`: kExitOk, kExitBadInput (one error line), or kExitFailure.
[[nodiscard]] int RunSweepCommand(const SweepCommandOptions& options, std::ostream& out, std::ostream& err);

/// Registers the `sweep` subcommand.
void AddSweepCommand(CLI::App& app, CommandResult& result);

}  // namespace cuvtrack::cli
