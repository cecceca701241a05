#pragma once
/// @file
/// `cuv replay TRACE... [--json] [--merge-out FILE]`: re-runs a trace written by `cuv explore`
/// and checks that every step and the outcome are reproduced exactly, or says where the run
/// diverges. A run recorded on the robots (its per-robot files, or their merged team trace)
/// is merged and replayed by recorded_command.h.

#include <ostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "harness/cli/command.h"

namespace cuvtrack::cli {

/// What `cuv replay` was asked to do.
struct ReplayCommandOptions {
  std::string trace_path;             ///< The first TRACE.
  std::vector<std::string> more_paths;  ///< Further TRACE files (a recorded run's parts).
  std::string merge_out;              ///< A recorded run's merged team trace goes here.
  bool json = false;
};

/// Runs `cuv replay`. Returns kExitOk (identical), kExitFailure (diverged: the first
/// differing step is reported), or kExitBadInput (unreadable or malformed trace).
[[nodiscard]] int RunReplay(const ReplayCommandOptions& options, std::ostream& out, std::ostream& err);

/// Registers the `replay` subcommand; its exit code lands in `result`.
void AddReplayCommand(CLI::App& app, CommandResult& result);

}  // namespace cuvtrack::cli
