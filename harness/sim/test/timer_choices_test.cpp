// Exhaustive exploration with timer choices: a retransmission timer may fire at any robot and
// any point of a run (SimScenario::timer_choices), and every claim still holds; the search
// tries those timers, and finds a robot that is not idempotent on what they make it resend.
#include <gtest/gtest.h>

#include "harness/network/explorer.h"
#include "harness/network/strict_json.h"
#include "harness/sim/closed_loop.h"
#include "harness/sim/sim_scenario.h"

namespace cuvtrack::sim {
namespace {

SimScenario Timers(int choices) {
  SimScenario s = ReadSimScenario(std::string(CUVTRACK_SOURCE_DIR) + "/scenarios/robot_loop_timers.json");
  s.timer_choices = choices;
  return s;
}

network::ExploreResult Exhaustive(const SimScenario& s, robot::SeededBug bug = robot::SeededBug::kNone,
                                  network::Reduction reduction = network::Reduction::kSleepSetsStateCache) {
  network::ExploreOptions options;
  options.strategy = network::Strategy::kExhaustive;
  options.reduction = reduction;
  options.schedules = 1'000'000;
  return network::Explore(BuildClosedLoopModel(s, std::nullopt, {}, bug), options);
}

TEST(TimerChoices, EveryPlacementOfATimerKeepsEveryClaim) {
  const network::ExploreResult without = Exhaustive(Timers(0));
  const network::ExploreResult with = Exhaustive(Timers(1));
  ASSERT_TRUE(without.complete);
  ASSERT_TRUE(with.complete);
  for (const network::Report& r : with.violations) ADD_FAILURE() << r.property << ": " << r.detail;
  EXPECT_TRUE(with.deadlocks.empty());
  EXPECT_EQ(without.timer_steps, 0u);
  EXPECT_GT(with.timer_steps, 0u) << "the search must try the timers, or this test checks nothing";
  EXPECT_GT(with.schedules_run, without.schedules_run);
}

// A robot that takes any timer for the end of beacon collection: at quiescence every expected
// beacon is in, so no delivery order shows it; a retransmission timer that fires while a
// neighbour's beacon is still in flight makes it miss that neighbour in a lossless run (it
// learns so from the neighbour's cell and holds, but the neighbour went unheard).
TEST(TimerChoices, FindARobotThatEndsCollectionOnAnyTimer) {
  EXPECT_TRUE(Exhaustive(Timers(0), robot::SeededBug::kTimerClosesCollection).violations.empty());
  const network::ExploreResult found = Exhaustive(Timers(1), robot::SeededBug::kTimerClosesCollection);
  ASSERT_FALSE(found.violations.empty());
  EXPECT_EQ(found.violations[0].property, "epochs_progress");
  EXPECT_NE(found.violations[0].detail.find("went unheard"), std::string::npos) << found.violations[0].detail;
}

// Source-set DPOR must place timers as sleep sets do: a timer is disabled by the steps it
// depends on without racing with them, so a search that scheduled timers by races alone
// would never fire one and miss this robot.
TEST(TimerChoices, SourceSetsFindTheRobotThatEndsCollectionOnAnyTimer) {
  for (const network::Reduction r : {network::Reduction::kSourceSetsEpochCache, network::Reduction::kSourceSetsStateCache}) {
    const network::ExploreResult clean = Exhaustive(Timers(1), robot::SeededBug::kNone, r);
    EXPECT_TRUE(clean.complete);
    EXPECT_TRUE(clean.violations.empty()) << network::ReductionName(r);
    EXPECT_GT(clean.timer_steps, 0u) << network::ReductionName(r);
    const network::ExploreResult found = Exhaustive(Timers(1), robot::SeededBug::kTimerClosesCollection, r);
    ASSERT_FALSE(found.violations.empty()) << network::ReductionName(r);
    EXPECT_EQ(found.violations[0].property, "epochs_progress");
  }
}

}  // namespace
}  // namespace cuvtrack::sim
