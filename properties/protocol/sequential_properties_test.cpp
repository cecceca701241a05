/// @file
/// Alg. 7: the shipped (fixed) sequential exchange is deadlock-free and complete under every
/// interleaving for up to 5 robots (exhaustive search) and under random and PCT schedules for
/// 20 robots; exchange sets are asymmetric.

#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <tuple>

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "harness/network/explorer.h"
#include "properties/explore_assertions.h"
#include "harness/network/protocol_model.h"
#include "properties/protocol/protocol_generators.h"

namespace cuvtrack::properties {
namespace {

using network::Protocol;
using network::Strategy;

network::ExploreResult ExploreSets(const ExchangeSets& sets, Protocol protocol, Strategy strategy, std::uint64_t schedules,
                            std::uint64_t seed) {
  return ExploreModel(network::BuildModel(SetsScenario(sets, protocol)), strategy, schedules, seed);
}

RC_GTEST_PROP(SequentialProperties, FixedPassesExhaustiveSearchUpTo5Robots, ()) {
  const ExchangeSets sets = *GenExchangeSets(2, 5);
  network::ExploreOptions options;
  options.strategy = Strategy::kExhaustive;
  options.schedules = 2'000'000;
  // The largest 5-robot teams need about 400,000 deliveries; a pruning bug that loses
  // the state cache's effect needs far more and must fail here, not at the test timeout.
  options.max_deliveries = 5'000'000;
  options.max_reports = 1;
  // Shrinking a failure gets 2·10⁶ deliveries in all (about 12 s; the 100 passing cases of the
  // CI seed take 4·10⁶).
  static ShrinkBudget shrinking(2'000'000);
  shrinking.Cap(&options);
  const network::ExploreResult result = network::Explore(network::BuildModel(SetsScenario(sets, Protocol::kSequential)), options);
  std::ostringstream description;
  showValue(sets, description);
  shrinking.Book(options, result, description.str());
  AssertComplete(options, result);
  AssertClean(result);
  RC_TAG(std::to_string(sets.sets.size()) + " robots");
}

// What an exhaustive search reached: the final states (each recorded where the model checks
// it), the failures, and the complete runs; nullopt when the search did not finish within
// `max_deliveries`.
struct Reached {
  std::set<std::string> finals;
  std::set<std::string> failures;
  std::uint64_t runs = 0;
  std::uint64_t states = 0;  ///< Distinct states the state cache stored.
  std::uint64_t traces = 0;  ///< Mazurkiewicz traces of the complete runs.
};

// Every state reachable from the initial one by deliveries, the initial state left out
// (breadth first over copies of the world, written here without the explorer), or nullopt
// beyond `limit` states.
std::optional<std::set<std::string>> ReachableStates(const network::Model& model, std::size_t limit) {
  std::set<std::string> seen;
  std::vector<network::World> frontier{model.initial};
  while (!frontier.empty()) {
    std::vector<network::World> next;
    for (const network::World& world : frontier) {
      for (const network::ChannelKey& channel : world.Enabled()) {
        network::World child = world;
        (void)child.Apply(network::Step{channel, network::Action::kDeliver});
        std::string key;
        child.AppendState(&key);
        if (!seen.insert(std::move(key)).second) continue;
        if (seen.size() > limit) return std::nullopt;
        next.push_back(std::move(child));
      }
    }
    frontier = std::move(next);
  }
  return seen;
}

std::optional<Reached> ReachExhaustively(const network::Model& base, network::Reduction reduction, std::uint64_t max_deliveries) {
  Reached reached;
  network::Model model = base;
  model.check = [&reached, &base](const network::World& world) {
    std::string state;
    world.AppendState(&state);
    reached.finals.insert(state);
    return base.check(world);
  };
  network::ExploreOptions options;
  options.strategy = Strategy::kExhaustive;
  options.reduction = reduction;
  options.schedules = 10'000'000;
  options.max_deliveries = max_deliveries;
  options.shrink = false;
  options.max_reports = 1000;
  options.count_traces = reduction == network::Reduction::kNone;
  const network::ExploreResult result = network::Explore(model, options);
  if (!result.complete) return std::nullopt;
  for (const network::Report& r : result.deadlocks) reached.failures.insert(r.detail);
  for (const network::Report& r : result.violations) reached.failures.insert(r.detail);
  reached.runs = result.schedules_run;
  reached.states = result.states;
  reached.traces = result.trace_classes;
  return reached;
}

// The reductions must be sound: the state cache stores every reachable state (sleep sets
// prune transitions, never states) and reaches the same final states and failures as sleep
// sets alone (teams of up to 4, where a state is met again with a different sleep set), and
// sleep sets the same as plain enumeration where the team is small enough to
// enumerate, which must run exactly as many complete interleavings as CountInterleavings
// counts by memoized path counting. Source-set DPOR, alone and with state matching (subtree
// summaries), reaches the same final states and failures as sleep sets; alone it runs one
// complete run per Mazurkiewicz trace, as sleep sets do, and on enumerable teams exactly as
// many as plain enumeration has traces; so does the commuting variant with state matching,
// and the persistent-set search (whose agents here claim nothing) stores what the cache does.
// Teams too large for sleep sets alone are discarded.
RC_GTEST_PROP(SequentialProperties, ReductionsReachEveryFinalState, ()) {
  const ExchangeSets sets = *GenExchangeSets(2, 4);
  const Protocol protocol = *rc::gen::element(Protocol::kSequential, Protocol::kSequentialPaper, Protocol::kNaiveBlocking);
  const network::Model base = network::BuildModel(SetsScenario(sets, protocol));
  const std::optional<Reached> sleep = ReachExhaustively(base, network::Reduction::kSleepSets, 300'000);
  RC_PRE(sleep.has_value());
  const std::optional<Reached> cache = ReachExhaustively(base, network::Reduction::kSleepSetsStateCache, 300'000);
  if (!cache) RC_FAIL("the state cache explored more than sleep sets alone finished with");
  RC_ASSERT(cache->finals == sleep->finals);
  RC_ASSERT(cache->failures == sleep->failures);
  const std::optional<std::set<std::string>> reachable = ReachableStates(base, 100'000);
  if (reachable) RC_ASSERT(cache->states == reachable->size());
  const std::optional<Reached> source = ReachExhaustively(base, network::Reduction::kSourceSets, 300'000);
  if (!source) RC_FAIL("source sets did not finish where sleep sets alone did");
  RC_ASSERT(source->finals == sleep->finals);
  RC_ASSERT(source->failures == sleep->failures);
  RC_ASSERT(source->runs == sleep->runs);
  const std::optional<Reached> stateful = ReachExhaustively(base, network::Reduction::kSourceSetsStateCache, 300'000);
  if (!stateful) RC_FAIL("source sets with state matching did not finish where sleep sets alone did");
  RC_ASSERT(stateful->finals == sleep->finals);
  RC_ASSERT(stateful->failures == sleep->failures);
  // These agents declare no commuting messages: the commuting search (its own happens-before
  // and summary replay) must still reach everything.
  const std::optional<Reached> commuting = ReachExhaustively(base, network::Reduction::kCommutingSourceSetsStateCache, 300'000);
  if (!commuting) RC_FAIL("commuting source sets with state matching did not finish where sleep sets alone did");
  RC_ASSERT(commuting->finals == sleep->finals);
  RC_ASSERT(commuting->failures == sleep->failures);
  // Nor do they claim a persistent delivery: the persistent-set search must be sleep sets
  // with state matching exactly, stored states included.
  const std::optional<Reached> persistent = ReachExhaustively(base, network::Reduction::kPersistentStateCache, 300'000);
  if (!persistent) RC_FAIL("the persistent-set search did not finish where sleep sets alone did");
  RC_ASSERT(persistent->finals == sleep->finals);
  RC_ASSERT(persistent->failures == sleep->failures);
  RC_ASSERT(persistent->states == cache->states);
  const double interleavings = network::CountInterleavings(base);
  const bool enumerable = interleavings <= 20'000.0;
  if (enumerable) {
    const std::optional<Reached> all = ReachExhaustively(base, network::Reduction::kNone, 0);
    RC_ASSERT(all.has_value());
    RC_ASSERT(static_cast<double>(all->runs) == interleavings);
    RC_ASSERT(sleep->finals == all->finals);
    RC_ASSERT(sleep->failures == all->failures);
    RC_ASSERT(sleep->runs <= all->runs);
    RC_ASSERT(source->runs == all->traces);
  }
  RC_TAG(std::to_string(sets.sets.size()) + " robots" + (enumerable ? ", enumerated" : ""));
}

RC_GTEST_PROP(SequentialProperties, StateCacheKeepsEveryOutcome, ()) {
  const ExchangeSets sets = *GenExchangeSets(2, 3);
  const network::Model model = network::BuildModel(SetsScenario(sets, Protocol::kSequentialPaper));
  auto outcomes = [&model](network::Reduction reduction) {
    network::ExploreOptions options;
    options.strategy = Strategy::kExhaustive;
    options.reduction = reduction;
    options.schedules = 200'000;
    options.shrink = false;
    options.max_reports = 1000;
    const network::ExploreResult result = network::Explore(model, options);
    std::set<std::string> details;
    for (const network::Report& r : result.deadlocks) details.insert(r.detail);
    for (const network::Report& r : result.violations) details.insert(r.detail);
    return std::make_pair(result.complete, details);
  };
  const auto [sleep_complete, sleep] = outcomes(network::Reduction::kSleepSets);
  RC_PRE(sleep_complete);
  const auto [cache_complete, cache] = outcomes(network::Reduction::kSleepSetsStateCache);
  RC_ASSERT(cache_complete);
  RC_ASSERT(cache == sleep);
  RC_CLASSIFY(sleep.empty(), "no failure");
}

RC_GTEST_PROP(SequentialProperties, FixedPassesRandomAndPctWith20Robots, ()) {
  const ExchangeSets sets = *GenExchangeSets(20, 20);
  const std::uint64_t seed = *rc::gen::arbitrary<std::uint64_t>();
  AssertClean(ExploreSets(sets, Protocol::kSequential, Strategy::kRandom, 10, seed));
  AssertClean(ExploreSets(sets, Protocol::kSequential, Strategy::kPct, 10, seed));
}

RC_GTEST_PROP(SequentialProperties, FixedPassesOnGeometricSensorSets, ()) {
  ExchangeCase value = *GenExchangeCase(20);
  value.region = network::RegionKind::kSensor;
  const network::Model model = network::BuildModel(ToNetworkScenario(value, Protocol::kSequential));
  network::ExploreOptions options;
  options.strategy = *rc::gen::element(Strategy::kRandom, Strategy::kPct);
  options.schedules = 5;
  options.seed = *rc::gen::arbitrary<std::uint64_t>();
  AssertClean(network::Explore(model, options));
}

}  // namespace
}  // namespace cuvtrack::properties
