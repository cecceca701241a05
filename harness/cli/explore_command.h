#pragma once
/// @file
/// `cuv explore SCENARIO --strategy lockstep|random|pct|exhaustive [--schedules N] [--seed S]
/// [--depth D] [--faults SPEC] [--reduction NAME] [--count-traces] [--trace-out DIR] [--json]`: runs a scenario's protocol under
/// many schedules and checks every property the scenario names.

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "harness/cli/command.h"

namespace cuvtrack::cli {

/// What `cuv explore` was asked to do.
struct ExploreCommandOptions {
  std::string scenario_path;
  std::string strategy;
  std::uint64_t schedules = 0;  ///< 0: the strategy's default (100, exhaustive: 1000000).
  std::uint64_t seed = 1;
  int depth = 3;
  std::uint64_t max_deliveries = 20'000'000;  ///< Delivery budget of the whole exploration; 0: none.
  std::int64_t max_steps = 1'000'000;         ///< Deliveries of one run before it counts as not settling.
  std::string faults;      ///< `drop=P,dup=P,delay=P[,seed=N]`; empty: none.
  std::string trace_out;   ///< Directory for failing traces; empty: none written.
  /// A run recorded on the robots (its files or merged team trace) instead of SCENARIO.
  std::vector<std::string> from_trace;
  std::int64_t from_step = 0;  ///< Steps of the recording replayed before exploring.
  /// Exhaustive: a network::ReductionName; empty: the target's default.
  std::string reduction;
  bool count_traces = false;  ///< Exhaustive: count Mazurkiewicz traces (ExploreResult::trace_classes).
  bool json = false;
};

/// Runs `cuv explore`. Returns kExitOk (no violation, no deadlock), kExitFailure (at least
/// one, traces written to --trace-out; or the delivery budget ran out first), or kExitBadInput (one "error: ..." line on `err`).
[[nodiscard]] int RunExplore(const ExploreCommandOptions& options, std::ostream& out, std::ostream& err);

/// Registers the `explore` subcommand; its exit code lands in `result`.
void AddExploreCommand(CLI::App& app, CommandResult& result);

}  // namespace cuvtrack::cli
