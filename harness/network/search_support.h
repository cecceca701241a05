#pragma once
/// @file
/// What the exhaustive searches of explorer.cpp (sleep sets) and source_sets.cpp (source-set
/// DPOR) share: filing failures, keying states, and the ledger of what a search ran. Internal
/// to the network library.

#include <cstdint>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "harness/network/explorer.h"

namespace cuvtrack::network::detail {

/// Where reports are filed: one per distinct failure signature, up to max_reports per kind,
/// each shrunk (within a budget as large as the exploration's) when options ask for it.
class Collector {
 public:
  /// Files into `result`'s violations and deadlocks.
  Collector(const Model& model, const ExploreOptions& options, ExploreResult* result);
  /// Files `run` when it failed in a way not filed yet.
  void Consider(const RunOutcome& run, std::uint64_t schedule_index);

 private:
  // The deliveries left for shrinking: as many as the exploration's budget, none when it has none.
  std::uint64_t* ShrinkBudget() { return options_.max_deliveries == 0 ? nullptr : &shrink_budget_; }

  const Model& model_;
  const ExploreOptions& options_;
  ExploreResult* result_;
  std::set<std::string> keys_;
  std::size_t attempts_ = 0;
  std::uint64_t shrink_budget_ = options_.max_deliveries;
};

/// A state's key: World::StateDigest, two independent 64-bit hashes of the parts of
/// World::AppendState (a false match needs a 128-bit collision).
struct StateKey {
  std::uint64_t a = 0;
  std::uint64_t b = 0;
  [[nodiscard]] bool operator==(const StateKey&) const = default;
};

/// Hash of a StateKey for unordered containers (never iterated into output).
struct StateKeyHash {
  std::size_t operator()(const StateKey& k) const { return static_cast<std::size_t>(k.a ^ (k.b * 0x9e3779b97f4a7c15ULL)); }
};

/// The key of `world`'s state.
[[nodiscard]] StateKey KeyOf(const World& world);

/// The FNV-1a hash of a path extended by one trace entry (ExploreResult::distinct_traces).
[[nodiscard]] std::uint64_t ExtendHash(std::uint64_t hash, const TraceEntry& e);

/// The FNV-1a offset basis: the hash of the empty path.
inline constexpr std::uint64_t kEmptyPathHash = 0xcbf29ce484222325ULL;

/// A canonical form of the Mazurkiewicz trace of `steps` under the searches' independence
/// (deliveries to different robots commute; a timer step commutes with nothing): per robot of
/// `robots`, the channels it received from in order, every timer step marked in every
/// robot's sequence. Two runs have equal keys iff they differ only by swapping adjacent
/// independent steps (the projection lemma: equal projections on every dependent pair).
[[nodiscard]] std::string TraceClassKey(std::span<const Step> steps, std::span<const int> robots);

/// The persistent singleton of Reduction::kPersistentStateCache: the first channel of
/// `enabled` (ascending, none a timer) whose head its receiver says commutes with every
/// delivery to it that can come before it (agent::Agent::CommutesWithEveryPriorDelivery,
/// given every message in flight to it), or nullopt.
///
/// Why exploring that delivery d alone loses no quiescent state (Godefroid's persistent
/// sets): a delivery to another robot commutes with d in every state (another agent, other
/// channels' heads and tails, a FIFO's head and tail), and, by the agent's claim, so does
/// every delivery to d's robot that can come before d. So along any path from here that does
/// not take d, d stays enabled and commutes with each step, and the path with d moved to the
/// front ends in the same state. A quiescent state (where the driver checks an epoch and
/// hands out ticks, and where a run ends) has nothing in flight, so every path to it takes
/// d: by induction on its length it is reached from the state after d. The graph is acyclic
/// (each step consumes a message), so no cycle proviso is needed, and the driver's checks
/// run only at quiescent states (World::Refill), which are all kept.
[[nodiscard]] std::optional<ChannelKey> EagerDelivery(const World& world, std::span<const ChannelKey> enabled);

/// What a search ran: complete runs (checked and filed), merged paths, sleep-blocked paths,
/// steps; copied into the ExploreResult at the end.
class SearchLedger {
 public:
  /// Files into `result`; counts trace classes when `options.count_traces`.
  SearchLedger(const Model& model, const ExploreOptions& options, ExploreResult* result);
  /// A run ended in `world` after `path` (quiescent, or at the step limit when `limit`):
  /// checks the end and files a failure under its strict replay.
  void CompleteRun(const World& world, bool limit, std::span<const Step> path, std::uint64_t trace_hash);
  /// Counts one step the search applied.
  void CountStep(bool timer) {
    ++transitions_;
    timer_steps_ += timer ? 1 : 0;
  }
  /// Counts a path cut because its state was explored.
  void CountMerged() { ++merged_; }
  /// Counts a path cut because every enabled step sleeps (a redundant, sleep-set-blocked run).
  void CountSleepBlocked() { ++sleep_blocked_; }
  /// True when a budget (leaves or deliveries) is spent; sets budget_exceeded for deliveries.
  [[nodiscard]] bool BudgetSpent();
  /// Writes the counts into the result; `complete` when nothing was cut off by a budget.
  void Finish(bool complete, std::uint64_t states);

 private:
  const Model& model_;
  const ExploreOptions& options_;
  ExploreResult* result_;
  Collector collector_;
  std::vector<int> robots_;
  std::set<std::uint64_t> hashes_;
  std::set<std::string> classes_;
  std::uint64_t executions_ = 0;
  std::uint64_t merged_ = 0;
  std::uint64_t sleep_blocked_ = 0;
  std::uint64_t transitions_ = 0;
  std::uint64_t timer_steps_ = 0;
};

/// Source-set DPOR (Abdulla et al., POPL 2014, Alg. 1) with sleep sets, optionally with
/// state matching at quiescent epoch boundaries (source_sets.cpp).
void RunSourceSetSearch(const Model& model, const ExploreOptions& options, ExploreResult* result);

/// The steps from the root of a depth-first `stack` (whose entries hold the step that reached
/// them in `via`; the root's is empty) through `last`, the step to the node being pushed.
template <typename Node>
[[nodiscard]] std::vector<Step> PathThrough(const std::vector<Node>& stack, const Step& last) {
  std::vector<Step> path;
  for (std::size_t k = 1; k < stack.size(); ++k) path.push_back(stack[k].via);
  if (!stack.empty()) path.push_back(last);
  return path;
}

}  // namespace cuvtrack::network::detail
