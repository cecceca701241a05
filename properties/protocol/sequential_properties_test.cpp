/// @file
/// Alg. 7: the shipped (fixed) sequential exchange is deadlock-free and complete under every
/// interleaving for up to 5 robots (exhaustive search) and under random and PCT schedules for
/// 20 robots; exchange sets are asymmetric.

#include <set>
#include <string>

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
  const network::ExploreResult result = ExploreSets(sets, Protocol::kSequential, Strategy::kExhaustive, 2'000'000, 1);
  RC_ASSERT(result.complete);
  AssertClean(result);
  RC_TAG(std::to_string(sets.sets.size()) + " robots");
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
