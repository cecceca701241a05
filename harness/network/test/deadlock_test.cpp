#include "harness/network/deadlock.h"

#include <gtest/gtest.h>

#include "harness/network/test/test_models.h"

namespace cuvtrack::network {
namespace {

using messages::Kind;

World RunFirstEnabled(World world) {
  while (!world.Quiescent()) (void)world.Apply(Step{world.Enabled().front(), Action::kDeliver});
  return world;
}

TEST(DeadlockTest, NaiveCallersFormACycle) {
  // Starts are delivered first (they sort first), so 0, 1 and 2 all call before anyone serves.
  const Model model = BuildModel(testing::LineScenario("naive_blocking", {{1, 2}, {2, 0}, {0, 1}}));
  const World end = RunFirstEnabled(model.initial);
  const std::optional<Deadlock> deadlock = FindDeadlock(end);
  ASSERT_TRUE(deadlock.has_value());
  EXPECT_EQ(deadlock->cycle, (std::vector<int>{0, 1}));
  EXPECT_EQ(deadlock->unfinished, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(deadlock->waits.size(), 3u);
  EXPECT_EQ(deadlock->waits[0], (WaitEdge{0, {1, Kind::kReply}}));
}

TEST(DeadlockTest, WaitingOnAFinishedRobotHasNoCycle) {
  const Model model = BuildModel(testing::LineScenario("sequential_paper", {{0}, {0, 1}}));
  const World end = RunFirstEnabled(model.initial);
  const std::optional<Deadlock> deadlock = FindDeadlock(end);
  ASSERT_TRUE(deadlock.has_value());
  EXPECT_TRUE(deadlock->cycle.empty());
  EXPECT_EQ(deadlock->waits, (std::vector<WaitEdge>{{1, {0, Kind::kRequest}}}));
}

TEST(DeadlockTest, NoneWhenEveryoneFinishesOrMessagesAreInFlight) {
  const Model model = BuildModel(testing::LineScenario("sequential", {{0, 1}, {0, 1}}));
  EXPECT_FALSE(FindDeadlock(model.initial).has_value());  // starts in flight
  EXPECT_FALSE(FindDeadlock(RunFirstEnabled(model.initial)).has_value());
}

}  // namespace
}  // namespace cuvtrack::network
