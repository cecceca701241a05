#include "harness/network/scheduler.h"

#include <gtest/gtest.h>

#include "harness/network/run.h"
#include "harness/network/test/test_models.h"

namespace cuvtrack::network {
namespace {

TEST(SchedulerTest, LockstepDeliversRoundsInCanonicalOrder) {
  const Model model = BuildModel(testing::LineScenario("sequential", {{0, 1, 2}, {0, 1, 2}, {0, 1, 2}}));
  LockstepPolicy policy;
  const RunOutcome run = RunWithPolicy(model, policy, nullptr, 10000);
  ASSERT_GE(run.trace.size(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(run.trace[k].to, k);  // round 0: the starts
  EXPECT_FALSE(run.failed());
  LockstepPolicy again;
  EXPECT_EQ(RunWithPolicy(model, again, nullptr, 10000).trace, run.trace);
}

TEST(SchedulerTest, DeliverInLockstepFollowsTheLockstepPolicy) {
  const Model model = BuildModel(testing::LineScenario("sequential", {{0, 1, 2}, {0, 1}, {1, 2}}));
  LockstepPolicy policy;
  const RunOutcome run = RunWithPolicy(model, policy, nullptr, 10000);
  World world = model.initial;
  std::vector<TraceEntry> trace;
  const std::int64_t steps = DeliverInLockstep(world, 10000, &trace);
  EXPECT_EQ(steps, static_cast<std::int64_t>(run.trace.size()));
  EXPECT_EQ(trace, run.trace);
  World again = model.initial;
  EXPECT_THROW(static_cast<void>(DeliverInLockstep(again, 2)), std::runtime_error);
}

/// Lockstep as it was before ReadsEnabled: handed the enabled channels before every delivery.
class ListingEveryStep final : public Policy {
 public:
  ChannelKey Choose(const World& world, std::span<const ChannelKey> enabled) override {
    ++listings;
    return lockstep.Choose(world, enabled);
  }
  LockstepPolicy lockstep;
  int listings = 0;
};

/// Counts the steps at which the lockstep policy asks for the channels.
class CountingLockstep final : public Policy {
 public:
  ChannelKey Choose(const World& world, std::span<const ChannelKey> enabled) override {
    return lockstep.Choose(world, enabled);
  }
  bool ReadsEnabled(const World& world) override {
    const bool reads = lockstep.ReadsEnabled(world);
    listings += reads ? 1 : 0;
    return reads;
  }
  LockstepPolicy lockstep;
  int listings = 0;
};

// A closed loop of n robots in radio range has n² channels in flight after a beacon round:
// listing them before each delivery made a lockstep run O(n⁴). Lockstep asks once a round and
// delivers the same steps.
TEST(SchedulerTest, LockstepListsTheChannelsOnceARound) {
  const Model model = BuildModel(testing::LineScenario("sequential", {{0, 1, 2, 3}, {0, 1, 2, 3}, {0, 1, 2, 3}, {0, 3}}));
  ListingEveryStep every;
  const RunOutcome reference = RunWithPolicy(model, every, nullptr, 10000);
  CountingLockstep counting;
  const RunOutcome run = RunWithPolicy(model, counting, nullptr, 10000);
  EXPECT_EQ(run.trace, reference.trace);
  EXPECT_EQ(every.listings, static_cast<int>(reference.trace.size()));
  EXPECT_GT(counting.listings, 0);
  EXPECT_LT(2 * counting.listings, static_cast<int>(run.trace.size())) << counting.listings << " listings";
}

TEST(SchedulerTest, RandomAndPctAreDeterministicPerSeed) {
  const Model model = BuildModel(testing::LineScenario("sequential", {{0, 1, 2}, {0, 1, 2}, {1, 2}}));
  RandomPolicy r1(5);
  RandomPolicy r2(5);
  EXPECT_EQ(RunWithPolicy(model, r1, nullptr, 10000).trace, RunWithPolicy(model, r2, nullptr, 10000).trace);
  PctPolicy p1(5, 3, 30);
  PctPolicy p2(5, 3, 30);
  EXPECT_EQ(RunWithPolicy(model, p1, nullptr, 10000).trace, RunWithPolicy(model, p2, nullptr, 10000).trace);
  EXPECT_THROW(PctPolicy(1, 0, 10), std::invalid_argument);
}

}  // namespace
}  // namespace cuvtrack::network
