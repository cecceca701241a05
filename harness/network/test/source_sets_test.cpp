/// @file
/// Source-set DPOR (Reduction::kSourceSets): the same final states and failures as plain
/// enumeration, exactly one complete run per Mazurkiewicz trace, fewer steps than sleep sets.

#include <set>
#include <string>

#include <gtest/gtest.h>

#include "harness/network/explorer.h"
#include "harness/network/test/test_models.h"

namespace cuvtrack::network {
namespace {

// What a complete exhaustive search found: the result, the final states it checked, the failures.
struct Outcome {
  ExploreResult result;
  std::set<std::string> finals;
  std::set<std::string> failures;
};

Outcome Search(const Model& base, Reduction reduction) {
  Outcome out;
  Model model = base;
  model.check = [&out, &base](const World& world) {
    std::string state;
    world.AppendState(&state);
    out.finals.insert(state);
    return base.check(world);
  };
  ExploreOptions o;
  o.strategy = Strategy::kExhaustive;
  o.reduction = reduction;
  o.schedules = 10'000'000;
  o.shrink = false;
  o.max_reports = 1000;
  o.count_traces = true;
  out.result = Explore(model, o);
  for (const Report& r : out.result.deadlocks) out.failures.insert(r.detail);
  for (const Report& r : out.result.violations) out.failures.insert(r.detail);
  return out;
}

// Three robots of the protocol as printed (it deadlocks in some orders): plain enumeration
// counts the traces, source sets run exactly one complete run per trace and reach every final
// state and failure, with fewer steps and fewer sleep-blocked paths than sleep sets alone.
TEST(SourceSetsTest, OneRunPerTraceAndEveryOutcomeOfPlainEnumeration) {
  const Model model = BuildModel(testing::LineScenario("sequential_paper", {{0, 1, 2}, {0, 1, 2}, {1, 2}}));
  const Outcome all = Search(model, Reduction::kNone);
  const Outcome sleep = Search(model, Reduction::kSleepSets);
  const Outcome source = Search(model, Reduction::kSourceSets);
  ASSERT_TRUE(all.result.complete);
  ASSERT_TRUE(source.result.complete);
  EXPECT_EQ(static_cast<double>(all.result.schedules_run), CountInterleavings(model));
  EXPECT_GT(all.result.schedules_run, all.result.trace_classes);  // traces are a real reduction here
  EXPECT_FALSE(all.failures.empty()) << "the printed protocol must deadlock for this test to mean anything";
  EXPECT_EQ(source.finals, all.finals);
  EXPECT_EQ(source.failures, all.failures);
  EXPECT_EQ(source.result.schedules_run, all.result.trace_classes);
  EXPECT_EQ(source.result.trace_classes, all.result.trace_classes);
  EXPECT_EQ(sleep.result.trace_classes, all.result.trace_classes);
  EXPECT_LT(source.result.transitions, sleep.result.transitions);
  EXPECT_LE(source.result.sleep_blocked, sleep.result.sleep_blocked);
  const Outcome cached = Search(model, Reduction::kSourceSetsStateCache);
  ASSERT_TRUE(cached.result.complete);
  EXPECT_EQ(cached.finals, all.finals);
  EXPECT_EQ(cached.failures, all.failures);
  EXPECT_LT(cached.result.transitions, source.result.transitions);
}

// Without a driver there is no epoch boundary: the epoch cache stores nothing and changes nothing.
TEST(SourceSetsTest, EpochCacheIsSourceSetsWithoutEpochs) {
  const Model model = BuildModel(testing::LineScenario("sequential", {{0, 1, 2}, {0, 1, 2}, {1, 2}}));
  const Outcome source = Search(model, Reduction::kSourceSets);
  const Outcome cached = Search(model, Reduction::kSourceSetsEpochCache);
  EXPECT_TRUE(cached.result.complete);
  EXPECT_GT(cached.result.schedules_run, 1u);  // more than one trace, or nothing is compared
  EXPECT_EQ(cached.result.states, 0u);
  EXPECT_EQ(cached.result.schedules_run, source.result.schedules_run);
  EXPECT_EQ(cached.result.transitions, source.result.transitions);
  EXPECT_EQ(cached.finals, source.finals);
  EXPECT_TRUE(cached.failures.empty());
}

// A team on which state matching with a summary replay that scheduled only the racing
// channel itself (not the other steps below the match that a reversal may start with) missed
// two of the naive protocol's deadlocks (found by ReductionsReachEveryFinalState).
TEST(SourceSetsTest, StateMatchingKeepsEveryDeadlockOfAnAsymmetricTeam) {
  for (const char* protocol : {"naive_blocking", "sequential_paper"}) {
    const Model model = BuildModel(testing::LineScenario(protocol, {{0, 3}, {1, 2, 0, 3}, {2, 0, 3}, {1, 2, 0, 3}}));
    const Outcome sleep = Search(model, Reduction::kSleepSetsStateCache);
    const Outcome cached = Search(model, Reduction::kSourceSetsStateCache);
    ASSERT_TRUE(cached.result.complete);
    EXPECT_FALSE(sleep.failures.empty()) << protocol;
    EXPECT_EQ(cached.failures, sleep.failures) << protocol;
    EXPECT_EQ(cached.finals, sleep.finals) << protocol;
  }
}

TEST(SourceSetsTest, ReductionNamesRoundTrip) {
  for (const Reduction r : {Reduction::kNone, Reduction::kSleepSets, Reduction::kSleepSetsStateCache, Reduction::kSourceSets,
                            Reduction::kSourceSetsEpochCache, Reduction::kSourceSetsStateCache, Reduction::kCommutingSourceSets,
                            Reduction::kCommutingSourceSetsStateCache, Reduction::kPersistentStateCache}) {
    EXPECT_EQ(ReductionFromName(ReductionName(r)), r);
  }
  EXPECT_FALSE(ReductionFromName("dpor").has_value());
}

}  // namespace
}  // namespace cuvtrack::network
