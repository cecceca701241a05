/// @file
/// Alg. 7: the shipped (fixed) sequential exchange is deadlock-free and complete under every
/// interleaving for up to 5 robots (exhaustive search) and under random and PCT schedules for
/// 20 robots; exchange sets are asymmetric.

#include <set>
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
  const network::ExploreResult result = network::Explore(network::BuildModel(SetsScenario(sets, Protocol::kSequential)), options);
  AssertComplete(options, result);
  AssertClean(result);
  RC_TAG(std::to_string(sets.sets.size()) + " robots");
}

// The reductions must be sound: on small teams every reduction reaches the same set of final
// states (each recorded where the model checks it) and the same failures as plain
// enumeration, and plain enumeration runs exactly as many complete interleavings as
// CountInterleavings counts by memoized path counting.
RC_GTEST_PROP(SequentialProperties, ReductionsReachEveryFinalState, ()) {
  const ExchangeSets sets = *GenExchangeSets(2, 3);
  const Protocol protocol = *rc::gen::element(Protocol::kSequential, Protocol::kSequentialPaper, Protocol::kNaiveBlocking);
  const network::Model base = network::BuildModel(SetsScenario(sets, protocol));
  const double interleavings = network::CountInterleavings(base);
  RC_PRE(interleavings <= 20'000.0);
  auto reached = [&base](network::Reduction reduction) {
    std::set<std::string> finals;
    network::Model model = base;
    model.check = [&finals, &base](const network::World& world) {
      std::string state;
      world.AppendState(&state);
      finals.insert(state);
      return base.check(world);
    };
    network::ExploreOptions options;
    options.strategy = Strategy::kExhaustive;
    options.reduction = reduction;
    options.schedules = 1'000'000;
    options.shrink = false;
    options.max_reports = 1000;
    const network::ExploreResult result = network::Explore(model, options);
    AssertComplete(options, result);
    std::set<std::string> failures;
    for (const network::Report& r : result.deadlocks) failures.insert(r.detail);
    for (const network::Report& r : result.violations) failures.insert(r.detail);
    return std::make_tuple(finals, failures, result.schedules_run);
  };
  const auto [all_finals, all_failures, all_runs] = reached(network::Reduction::kNone);
  RC_ASSERT(static_cast<double>(all_runs) == interleavings);
  for (const network::Reduction reduction : {network::Reduction::kSleepSets, network::Reduction::kSleepSetsStateCache}) {
    const auto [finals, failures, runs] = reached(reduction);
    RC_ASSERT(finals == all_finals);
    RC_ASSERT(failures == all_failures);
    RC_ASSERT(runs <= all_runs);
  }
  RC_TAG(std::string(network::ProtocolName(protocol)));
}

// The state cache must not lose outcomes: on small teams running the printed Alg. 7 (which
// deadlocks in many ways), sleep sets alone and sleep sets + state cache reach the same set of
// distinct final outcomes.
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
