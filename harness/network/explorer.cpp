#include "harness/network/explorer.h"

#include <algorithm>
#include <array>
#include <memory>
#include <set>
#include <stdexcept>
#include <unordered_map>

#include "core/messages/wire.h"
#include "harness/network/search_support.h"

namespace cuvtrack::network {
namespace {

constexpr const char* kStepLimit = "step_limit";
constexpr int kShrinkTests = 4000;  // Shrink's default: replays per report

// The property a failing run is filed under.
std::string FailureProperty(const RunOutcome& run) {
  if (run.deadlock) return kDeadlockFree;
  if (!run.violations.empty()) return run.violations.front().property;
  return kStepLimit;
}

bool SameFailure(const RunOutcome& original, const RunOutcome& candidate) {
  if (!candidate.failed()) return false;
  if (original.deadlock) return candidate.deadlock.has_value();
  if (original.step_limit_hit) return candidate.step_limit_hit;
  const std::string& property = original.violations.front().property;
  return std::any_of(candidate.violations.begin(), candidate.violations.end(),
                     [&](const Finding& f) { return f.property == property; });
}

std::string Join(const std::vector<int>& ids, const char* separator) {
  std::string out;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    if (k > 0) out += separator;
    out += std::to_string(ids[k]);
  }
  return out;
}

}  // namespace

namespace detail {

Collector::Collector(const Model& model, const ExploreOptions& options, ExploreResult* result)
    : model_(model), options_(options), result_(result) {}

void Collector::Consider(const RunOutcome& run, std::uint64_t schedule_index) {
  if (!run.failed()) return;
  std::vector<Report>& reports = run.deadlock ? result_->deadlocks : result_->violations;
  if (reports.size() >= options_.max_reports) return;
  // One report per distinct failure, before and after shrinking (shrinking is the costly part).
  if (attempts_ >= 4 * options_.max_reports || !keys_.insert(DescribeFailure(run)).second) return;
  ++attempts_;
  Report report;
  report.property = FailureProperty(run);
  report.schedule_index = schedule_index;
  report.choices = options_.shrink ? Shrink(model_, run, options_.max_steps, kShrinkTests, ShrinkBudget()) : run.schedule;
  report.run = Replay(model_, report.choices, /*strict=*/false, options_.max_steps);
  if (!SameFailure(run, report.run)) {  // cannot happen for a deterministic model; stay safe
    report.choices = run.schedule;
    report.run = run;
  }
  // Filed under what the reported (shrunk) run shows first, so the label and the detail
  // always agree: the shrunk run may show another violation before the original one
  // (a report labelled particles_conserved whose detail described double counting).
  report.property = FailureProperty(report.run);
  report.detail = DescribeFailure(report.run);
  if (report.detail != DescribeFailure(run) && !keys_.insert(report.detail).second) return;
  for (const TraceEntry& e : report.run.trace) {
    if (e.action != Action::kDeliver) report.faults.push_back(e);
  }
  reports.push_back(std::move(report));
}

}  // namespace detail

namespace {

// The steps run k may take: its own bound (max_steps), and no more than what is left of the
// delivery budget, so that the budget holds inside a run too. Precondition: the budget is
// not spent.
std::int64_t RunStepBound(const ExploreOptions& options, std::uint64_t spent) {
  if (options.max_deliveries == 0) return options.max_steps;
  const std::uint64_t left = options.max_deliveries - spent;
  return left < static_cast<std::uint64_t>(options.max_steps) ? static_cast<std::int64_t>(left) : options.max_steps;
}

void RunPolicies(const Model& model, const ExploreOptions& options, ExploreResult* result) {
  detail::Collector collector(model, options, result);
  std::set<std::uint64_t> hashes;
  std::int64_t expected_steps = 1;
  if (options.strategy == Strategy::kPct) {
    LockstepPolicy lockstep;
    expected_steps = std::max<std::int64_t>(1, RunWithPolicy(model, lockstep, nullptr, options.max_steps).trace.size());
  }
  const std::uint64_t runs = options.strategy == Strategy::kLockstep ? 1 : options.schedules;
  const std::uint64_t fault_seed = FaultStreamSeed(options.faults, options.seed);
  for (std::uint64_t k = 0; k < runs; ++k) {
    if (options.max_deliveries != 0 && result->deliveries >= options.max_deliveries) {
      result->budget_exceeded = true;
      break;
    }
    const std::unique_ptr<Policy> policy = MakePolicy(options.strategy, Mix64(options.seed + k), options.depth, expected_steps);
    FaultInjector faults(options.faults, fault_seed + k);
    const std::int64_t bound = RunStepBound(options, result->deliveries);
    const RunOutcome run = RunWithPolicy(model, *policy, options.faults.any() ? &faults : nullptr, bound);
    result->deliveries += run.trace.size();
    if (run.step_limit_hit && bound < options.max_steps) {  // the budget ran out inside the run: not a finding
      result->budget_exceeded = true;
      break;
    }
    hashes.insert(TraceHash(run.trace));
    ++result->schedules_run;
    AddExamined(run.examined, &result->examined);
    collector.Consider(run, k);
  }
  result->distinct_traces = hashes.size();
  result->complete = false;
}

// ---- exhaustive search ------------------------------------------------------------------

bool SortedContains(const std::vector<ChannelKey>& set, const ChannelKey& key) {
  return std::binary_search(set.begin(), set.end(), key);
}

bool IsSubset(const std::vector<ChannelKey>& a, const std::vector<ChannelKey>& b) {
  return std::includes(b.begin(), b.end(), a.begin(), a.end());
}

struct Frame {
  World world;
  std::vector<ChannelKey> enabled;
  std::vector<ChannelKey> sleep;  // sorted
  std::size_t next = 0;
  Step via;
  std::uint64_t trace_hash = 0;
};

// Depth-first search with sleep sets (Godefroid) and, for kSleepSetsStateCache, visited-state
// matching that keeps a state's sleep set (a state met again with a smaller one is explored).
class ExhaustiveSearch {
 public:
  ExhaustiveSearch(const Model& model, const ExploreOptions& options, ExploreResult* result)
      : model_(model),
        options_(options),
        ledger_(model, options, result),
        cache_(options.reduction == Reduction::kSleepSetsStateCache || options.reduction == Reduction::kPersistentStateCache),
        persistent_(options.reduction == Reduction::kPersistentStateCache &&
                    (model.initial.driver() == nullptr || !model.initial.driver()->HasTimerChoices())) {}

  void Run() {
    Push(Frame{.world = model_.initial, .enabled = {}, .sleep = {}, .next = 0, .via = {}, .trace_hash = detail::kEmptyPathHash});
    bool budget_hit = false;
    while (!stack_.empty()) {
      if (ledger_.BudgetSpent()) {
        budget_hit = true;
        break;
      }
      Frame& top = stack_.back();
      while (top.next < top.enabled.size() && SortedContains(top.sleep, top.enabled[top.next])) ++top.next;
      if (top.next == top.enabled.size()) {
        stack_.pop_back();
        continue;
      }
      Take(top.enabled[top.next++]);
    }
    ledger_.Finish(!budget_hit, visited_.size());
  }

 private:
  void Take(const ChannelKey& t) {
    const bool sleep_sets = options_.reduction != Reduction::kNone;
    Frame& top = stack_.back();
    // A timer step (Driver::TimerChoices) is dependent on every step: it can fire only while
    // the epoch is unfinished, and it spends the run's budget of timers. So it never sleeps,
    // and after it nothing does.
    const bool timer = t.from == kTimerSource;
    Frame child{.world = top.world, .enabled = {}, .sleep = {}, .next = 0, .via = Step{t, timer ? Action::kTimer : Action::kDeliver},
                .trace_hash = 0};
    child.trace_hash = detail::ExtendHash(top.trace_hash, child.world.Apply(child.via));
    ledger_.CountStep(timer);
    if (sleep_sets && !timer) {
      for (const ChannelKey& u : top.sleep) {
        if (u.to != t.to) child.sleep.push_back(u);  // deliveries to different robots commute
      }
      top.sleep.insert(std::upper_bound(top.sleep.begin(), top.sleep.end(), t), t);
    }
    if (cache_ && Merged(child)) {
      ledger_.CountMerged();
      return;
    }
    Push(std::move(child));
  }

  // True when the child's state was explored before with a sleep set no larger than now.
  bool Merged(const Frame& child) {
    const detail::StateKey key = detail::KeyOf(child.world);
    auto [it, inserted] = visited_.try_emplace(key, child.sleep);
    if (inserted) return false;
    if (IsSubset(it->second, child.sleep)) return true;
    std::vector<ChannelKey> both;
    std::set_intersection(it->second.begin(), it->second.end(), child.sleep.begin(), child.sleep.end(), std::back_inserter(both));
    it->second = std::move(both);
    return false;
  }

  void Push(Frame frame) {
    const bool limit = static_cast<std::int64_t>(stack_.size()) >= options_.max_steps;
    if (frame.world.Quiescent() || limit) {
      ledger_.CompleteRun(frame.world, limit && !frame.world.Quiescent(), detail::PathThrough(stack_, frame.via), frame.trace_hash);
      return;
    }
    frame.world.Enabled(&frame.enabled);
    const std::vector<ChannelKey> timers = frame.world.TimerChoices();  // kTimerSource sorts first
    frame.enabled.insert(frame.enabled.begin(), timers.begin(), timers.end());
    if (persistent_ && frame.enabled.size() > 1) {
      if (const std::optional<ChannelKey> eager = detail::EagerDelivery(frame.world, frame.enabled)) frame.enabled.assign(1, *eager);
    }
    if (std::all_of(frame.enabled.begin(), frame.enabled.end(), [&frame](const ChannelKey& c) { return SortedContains(frame.sleep, c); })) {
      ledger_.CountSleepBlocked();
      return;
    }
    stack_.push_back(std::move(frame));
  }

  const Model& model_;
  const ExploreOptions& options_;
  detail::SearchLedger ledger_;
  const bool cache_;       // visited-state matching
  const bool persistent_;  // persistent singletons (never with timer choices)
  std::vector<Frame> stack_;
  std::unordered_map<detail::StateKey, std::vector<ChannelKey>, detail::StateKeyHash> visited_;
};

// Paths from `world` to a quiescent state, memoized by state.
double CountPaths(const World& world, std::unordered_map<detail::StateKey, double, detail::StateKeyHash>* memo) {
  if (world.Quiescent()) return 1;
  const detail::StateKey key = detail::KeyOf(world);
  if (const auto it = memo->find(key); it != memo->end()) return it->second;
  double total = 0;
  for (const ChannelKey& c : world.Enabled()) {
    World next = world;
    (void)next.Apply(Step{c, Action::kDeliver});
    total += CountPaths(next, memo);
  }
  (*memo)[key] = total;
  return total;
}

std::string DescribeWait(const WaitEdge& w) {
  return std::to_string(w.waiter) + " waits for " + std::string(messages::KindName(w.wait.kind)) + " from " +
         std::to_string(w.wait.peer);
}

bool IsSourceSets(Reduction r) {
  return r != Reduction::kNone && r != Reduction::kSleepSets && r != Reduction::kSleepSetsStateCache && r != Reduction::kPersistentStateCache;
}

constexpr std::array<std::pair<Reduction, std::string_view>, 9> kReductionNames{{
    {Reduction::kNone, "none"},
    {Reduction::kSleepSets, "sleep-sets"},
    {Reduction::kSleepSetsStateCache, "sleep-sets-cache"},
    {Reduction::kSourceSets, "source-sets"},
    {Reduction::kSourceSetsEpochCache, "source-sets-epoch-cache"},
    {Reduction::kSourceSetsStateCache, "source-sets-cache"},
    {Reduction::kCommutingSourceSets, "source-sets-commute"},
    {Reduction::kCommutingSourceSetsStateCache, "source-sets-commute-cache"},
    {Reduction::kPersistentStateCache, "persistent-cache"},
}};

}  // namespace

std::string_view ReductionName(Reduction reduction) {
  for (const auto& [r, name] : kReductionNames) {
    if (r == reduction) return name;
  }
  return "?";
}

std::optional<Reduction> ReductionFromName(std::string_view name) {
  for (const auto& [r, n] : kReductionNames) {
    if (n == name) return r;
  }
  return std::nullopt;
}

ExploreResult Explore(const Model& model, const ExploreOptions& options) {
  if (options.schedules == 0) throw std::invalid_argument("--schedules must be positive");
  if (options.depth < 1) throw std::invalid_argument("--depth must be >= 1");
  if (options.strategy == Strategy::kExhaustive && options.faults.any()) {
    throw std::invalid_argument("--faults cannot be combined with --strategy exhaustive");
  }
  ExploreResult result;
  result.strategy = options.strategy;
  if (options.strategy == Strategy::kExhaustive && IsSourceSets(options.reduction)) {
    detail::RunSourceSetSearch(model, options, &result);
  } else if (options.strategy == Strategy::kExhaustive) {
    ExhaustiveSearch(model, options, &result).Run();
  } else {
    RunPolicies(model, options, &result);
  }
  return result;
}

double CountInterleavings(const Model& model) {
  std::unordered_map<detail::StateKey, double, detail::StateKeyHash> memo;
  return CountPaths(model.initial, &memo);
}

std::string DescribeStop(const ExploreOptions& options, const ExploreResult& result) {
  if (result.budget_exceeded) {
    return "delivery budget of " + std::to_string(options.max_deliveries) + " spent after " +
           std::to_string(result.schedules_run) + " schedules (" + std::to_string(result.merged) + " merged)";
  }
  if (options.strategy == Strategy::kExhaustive && !result.complete) {
    return "schedule budget of " + std::to_string(options.schedules) + " spent before the search space was covered";
  }
  return "";
}

std::vector<Step> Shrink(const Model& model, const RunOutcome& failing, std::int64_t max_steps, int max_tests,
                         std::uint64_t* step_budget) {
  int tests = 0;
  auto fails = [&](const std::vector<Step>& candidate) {
    if (step_budget != nullptr && *step_budget == 0) {
      tests = max_tests;  // no replay left: keep what was found
      return false;
    }
    ++tests;
    const RunOutcome replay = Replay(model, candidate, /*strict=*/false, max_steps);
    if (step_budget != nullptr) *step_budget -= std::min<std::uint64_t>(*step_budget, replay.trace.size());
    return SameFailure(failing, replay);
  };
  std::vector<Step> current = failing.schedule;
  if (fails({})) return {};
  std::size_t n = 2;
  while (current.size() >= 2 && tests < max_tests) {
    const std::size_t chunk = (current.size() + n - 1) / n;
    bool reduced = false;
    for (std::size_t start = 0; start < current.size() && tests < max_tests; start += chunk) {
      std::vector<Step> complement(current.begin(), current.begin() + static_cast<std::ptrdiff_t>(start));
      complement.insert(complement.end(), current.begin() + static_cast<std::ptrdiff_t>(std::min(start + chunk, current.size())),
                        current.end());
      if (fails(complement)) {
        current = std::move(complement);
        n = std::max<std::size_t>(n - 1, 2);
        reduced = true;
        break;
      }
    }
    if (!reduced) {
      if (n >= current.size()) break;
      n = std::min(current.size(), 2 * n);
    }
  }
  if (current.size() == 1 && fails({})) current.clear();
  return current;
}

std::string DescribeFailure(const RunOutcome& outcome) {
  if (outcome.deadlock) {
    const Deadlock& d = *outcome.deadlock;
    std::string text = "deadlock: ";
    if (d.cycle.empty()) {
      text += "no cycle; robots " + Join(d.unfinished, ", ") + " wait for robots that will never send";
    } else {
      std::vector<int> closed = d.cycle;
      closed.push_back(d.cycle.front());
      text += "cycle " + Join(closed, " -> ");
    }
    std::string waits;
    for (const WaitEdge& w : d.waits) {
      if (!waits.empty()) waits += ", ";
      waits += DescribeWait(w);
    }
    return text + " (" + waits + ")";
  }
  if (!outcome.violations.empty()) {
    return outcome.violations.front().property + ": " + outcome.violations.front().detail;
  }
  if (outcome.step_limit_hit) return "step limit reached with messages still in flight";
  return "no failure";
}

}  // namespace cuvtrack::network
