#pragma once
/// @file
/// Running a model under many schedules: lockstep, random, PCT and exhaustive search, with
/// failing schedules shrunk to short interleavings.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "harness/network/run.h"
#include "harness/network/scheduler.h"

namespace cuvtrack::network {

/// Which redundancy the exhaustive search removes.
enum class Reduction : std::uint8_t {
  kNone,                 ///< Every delivery order (a baseline for counting).
  kSleepSets,            ///< Godefroid's sleep sets: deliveries to different robots commute.
  kSleepSetsStateCache,  ///< Sleep sets plus visited-state matching (the default).
  /// Source-set DPOR with sleep sets (Abdulla et al. 2014): one complete run per Mazurkiewicz
  /// trace, plus sleep-set-blocked paths; no state matching.
  kSourceSets,
  /// kSourceSets plus state matching at quiescent epoch boundaries only (where no race
  /// crosses; source_sets.cpp argues why that is sound).
  kSourceSetsEpochCache,
  /// kSourceSets plus state matching everywhere, each state keeping a summary of its subtree
  /// whose races with a new path are added on a match (Yang et al., SPIN 2008).
  kSourceSetsStateCache,
  /// kSourceSets where, besides deliveries to different robots, two deliveries to one robot
  /// commute when its agent's rule says so (agent::Agent::Commutes): fewer traces.
  kCommutingSourceSets,
  /// kSourceSetsStateCache with the independence of kCommutingSourceSets.
  kCommutingSourceSetsStateCache,
  /// kSleepSetsStateCache with a static persistent-set reduction: a state where some
  /// delivery commutes with every delivery to its robot that can come before it (agent::
  /// Agent::CommutesWithEveryPriorDelivery) explores that one delivery alone, the lowest
  /// channel of them; fewer states, not only fewer transitions.
  kPersistentStateCache,
};

/// The reduction's name on the command line: none, sleep-sets, sleep-sets-cache,
/// source-sets, source-sets-epoch-cache, source-sets-cache, source-sets-commute,
/// source-sets-commute-cache, persistent-cache.
[[nodiscard]] std::string_view ReductionName(Reduction reduction);

/// The reduction named `name` (ReductionName), or nullopt.
[[nodiscard]] std::optional<Reduction> ReductionFromName(std::string_view name);

/// Knobs of Explore.
struct ExploreOptions {
  Strategy strategy = Strategy::kRandom;
  /// random/pct: schedules to run; exhaustive: budget of explored leaves (complete runs and
  /// paths merged into visited states). Lockstep runs once.
  std::uint64_t schedules = 100;
  std::uint64_t seed = 1;
  int depth = 3;            ///< PCT bug depth d.
  FaultSpec faults;         ///< Not allowed with exhaustive (Explore throws).
  Reduction reduction = Reduction::kSleepSetsStateCache;
  std::int64_t max_steps = 1'000'000;  ///< Per run.
  /// Budget of message deliveries over the whole exploration (every run, every step of the
  /// exhaustive search; shrinking is bounded apart, by as many deliveries again); 0 = none. It holds inside a run as well: the
  /// run that would overspend it is cut where it runs out (and is not a finding). When it is
  /// spent the exploration stops early, `complete` is false and `budget_exceeded` says so, so that a search that
  /// blows up (a pruning bug, a livelocked protocol) fails fast with a reason instead of
  /// running into a test timeout. Deterministic (no clock): 20 million deliveries of the exchange
  /// protocols take about a minute; a whole-robot delivery costs up to a thousand times more.
  std::uint64_t max_deliveries = 20'000'000;
  bool shrink = true;
  std::size_t max_reports = 8;  ///< Distinct findings kept per kind.
  /// Exhaustive: count the Mazurkiewicz traces of the complete runs (ExploreResult::
  /// trace_classes); keeps one key per run, so for small cases.
  bool count_traces = false;
};

/// A failing run, shrunk.
struct Report {
  std::string property;              ///< kDeadlockFree for deadlocks, "step_limit" for runaway runs.
  std::string detail;                ///< One line.
  std::uint64_t schedule_index = 0;  ///< Which explored schedule failed first.
  std::vector<Step> choices;         ///< The shrunk schedule: explicit choices, then FirstEnabled.
  RunOutcome run;                    ///< The full run of `choices` (its schedule replays strictly).
  std::vector<TraceEntry> faults;    ///< The fault steps of `run`, i.e. the faults it needs.
};

/// What Explore found.
struct ExploreResult {
  Strategy strategy = Strategy::kRandom;
  /// Runs executed; for exhaustive search, complete interleavings reached (paths merged into
  /// an explored state are counted in `merged` instead).
  std::uint64_t schedules_run = 0;
  std::uint64_t distinct_traces = 0;
  bool complete = false;  ///< Exhaustive search covered every interleaving within the budget.
  /// Exhaustive: distinct states stored (state caches; epoch-boundary states only for
  /// kSourceSetsEpochCache).
  std::uint64_t states = 0;
  std::uint64_t transitions = 0;  ///< Exhaustive: deliveries executed by the search.
  std::uint64_t merged = 0;       ///< Exhaustive: paths cut because their state was explored.
  /// Exhaustive: paths cut because every enabled step slept (redundant explorations).
  std::uint64_t sleep_blocked = 0;
  /// Exhaustive with count_traces: distinct Mazurkiewicz traces among the complete runs
  /// (detail::TraceClassKey); under kNone, every trace of the model.
  std::uint64_t trace_classes = 0;
  std::uint64_t timer_steps = 0;  ///< Exhaustive: timer steps executed (the model's timer choices).
  std::uint64_t deliveries = 0;   ///< Deliveries executed (what `max_deliveries` bounds).
  bool budget_exceeded = false;   ///< Stopped because `max_deliveries` was spent.
  /// What each property examined, summed over the runs checked (every complete run; an
  /// exhaustive path merged into an explored state is not checked again).
  ExaminedCounts examined;
  std::vector<Report> violations;
  std::vector<Report> deadlocks;
};

/// Runs `model` under the strategy. Throws std::invalid_argument on faults with exhaustive
/// search, schedules == 0 or depth < 1.
[[nodiscard]] ExploreResult Explore(const Model& model, const ExploreOptions& options);

/// The number of distinct delivery orders (maximal interleavings) of `model`, counted without
/// enumerating them: paths through the state graph, memoized per state. A double, since the
/// count outgrows 64 bits quickly (exact below 2^53).
[[nodiscard]] double CountInterleavings(const Model& model);

/// One line saying why an exploration stopped before its end, e.g. "delivery budget of
/// 20000000 spent after 812 schedules"; empty when it ran to its end.
[[nodiscard]] std::string DescribeStop(const ExploreOptions& options, const ExploreResult& result);

/// Delta debugging (Zeller's ddmin) over the steps of `failing`: the smallest sub-schedule
/// found whose lenient replay fails in the same way (same property, or any deadlock).
/// Runs at most `max_tests` replays and, when `step_budget` is given, no replay once it is
/// spent: each replay's steps are taken from it (the last may overdraw it by one run, which
/// then leaves it at 0). A runaway run (a step-limit failure of max_steps steps) would
/// otherwise cost max_tests · max_steps deliveries to shrink.
[[nodiscard]] std::vector<Step> Shrink(const Model& model, const RunOutcome& failing, std::int64_t max_steps,
                                       int max_tests = 4000, std::uint64_t* step_budget = nullptr);

/// One line describing how a run failed, e.g. "deadlock: cycle 0 -> 1 -> 0 (0 waits for reply
/// from 1, 1 waits for reply from 0)".
[[nodiscard]] std::string DescribeFailure(const RunOutcome& outcome);

}  // namespace cuvtrack::network
