#pragma once
/// @file
/// `cuv replay TRACE [--json]`: re-runs a trace written by `cuv explore` and checks that every
/// step and the outcome are reproduced exactly, or says where the run diverges.

#include <ostream>
#include <string>

#include <CLI/CLI.hpp>

#include "harness/cli/command.h"

namespace cuvtrack::cli {

/// What `cuv replay` was asked to do.
struct ReplayCommandOptions {
  std::string trace_path;
  bool json = false;
};

/// Runs `cuv replay`. Returns kExitOk (identical), kExitFailure (diverged: the first
/// differing step is reported), or kExitBadInput (unreadable or malformed trace).
[[nodiscard]] int RunReplay(const ReplayCommandOptions& options, std::ostream& out, std::ostream& err);

/// Registers the `replay` subcommand; its exit code lands in `result`.
void AddReplayCommand(CLI::App& app, CommandResult& result);

}  // namespace cuvtrack::cli
