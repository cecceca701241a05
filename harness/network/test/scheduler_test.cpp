#include "harness/network/scheduler.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>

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

// Runs reuse this thread's last world; a run inside a run (a check that runs another model)
// gets a world of its own, so that neither sees the other's robots.
TEST(SchedulerTest, RunsInsideARunAndRunsAfterOneAreUnaffected) {
  const Model inner = BuildModel(testing::LineScenario("sequential", {{0, 1}, {0, 1}}));
  RandomPolicy inner_policy(3);
  const RunOutcome inner_alone = RunWithPolicy(inner, inner_policy, nullptr, 10000);
  Model outer = BuildModel(testing::LineScenario("sequential", {{0, 1, 2, 3}, {1, 2}, {0, 1, 2}, {2, 3}}));
  RandomPolicy outer_policy(9);
  const RunOutcome outer_alone = RunWithPolicy(outer, outer_policy, nullptr, 10000);
  std::vector<RunOutcome> nested;
  outer.check = [&inner, &nested, check = outer.check](const World& world) {
    RandomPolicy policy(3);
    nested.push_back(RunWithPolicy(inner, policy, nullptr, 10000));
    return check(world);
  };
  RandomPolicy again(9);
  const RunOutcome outer_nested = RunWithPolicy(outer, again, nullptr, 10000);
  ASSERT_EQ(nested.size(), 1u);
  EXPECT_EQ(nested[0].trace, inner_alone.trace);
  EXPECT_EQ(nested[0].examined, inner_alone.examined);
  EXPECT_EQ(outer_nested.trace, outer_alone.trace);
  EXPECT_EQ(outer_nested.violations, outer_alone.violations);
  EXPECT_EQ(outer_nested.examined, outer_alone.examined);
  EXPECT_EQ(outer_nested.examined.at("exchange_complete").count, 7);  // 3 + 1 + 2 + 1 receipts
  RandomPolicy last(3);
  EXPECT_EQ(RunWithPolicy(inner, last, nullptr, 10000).trace, inner_alone.trace);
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


/// RandomPolicy as it was before World::NthEnabled: a draw over the listed channels.
class ListedRandom final : public Policy {
 public:
  explicit ListedRandom(std::uint64_t seed) : rng_(seed) {}
  ChannelKey Choose(const World& /*world*/, std::span<const ChannelKey> enabled) override {
    return enabled[BoundedDraw(rng_, enabled.size())];
  }

 private:
  std::mt19937_64 rng_;
};

/// PctPolicy as it was before it stopped listing the channels: every enabled channel looked
/// at before each step, fresh priorities drawn in ascending channel order.
class ListedPct final : public Policy {
 public:
  ListedPct(std::uint64_t seed, int depth, std::int64_t expected_steps) : rng_(seed), depth_(depth) {
    for (int i = 1; i < depth; ++i) {
      change_points_.push_back(static_cast<std::int64_t>(BoundedDraw(rng_, static_cast<std::uint64_t>(expected_steps))));
    }
    std::sort(change_points_.begin(), change_points_.end());
  }
  ChannelKey Choose(const World& /*world*/, std::span<const ChannelKey> enabled) override {
    const ChannelKey* best = nullptr;
    std::uint64_t best_priority = 0;
    for (const ChannelKey& c : enabled) {
      auto [it, inserted] = priority_.try_emplace(c, 0);
      if (inserted) it->second = static_cast<std::uint64_t>(depth_) + (rng_() >> 1);
      if (best == nullptr || it->second > best_priority) {
        best = &c;
        best_priority = it->second;
      }
    }
    for (std::size_t i = 0; i < change_points_.size(); ++i) {
      if (change_points_[i] == step_) priority_[*best] = static_cast<std::uint64_t>(depth_) - 1 - i;
    }
    ++step_;
    return *best;
  }

 private:
  std::mt19937_64 rng_;
  int depth_;
  std::vector<std::int64_t> change_points_;
  std::map<ChannelKey, std::uint64_t> priority_;
  std::int64_t step_ = 0;
};

/// The 10-robot round of explore_bench: geometric, asymmetric exchange sets.
Model TenRobots() {
  return BuildModel(ParseScenario(R"({"environment": [[0,0],[12,0],[12,12],[0,12]],
    "generator": {"count": 10, "seed": 4, "rho": [0.05, 0.4], "sensor_range": [1.5, 4.0]},
    "protocol": "sequential", "region": "sensor"})"));
}

// Traces are pinned by seed: random and PCT schedules that stopped listing the channels
// (World::NthEnabled, PCT's log of opened channels) pick the very channels the listing
// versions picked, with and without faults (which drop, delay and park messages).
TEST(SchedulerTest, RandomAndPctPickWhatTheListingVersionsPicked) {
  const Model models[] = {TenRobots(), BuildModel(testing::LineScenario("sequential", {{0, 1, 2, 3}, {0, 1, 2, 3}, {1, 2}, {0, 3}}))};
  const FaultSpec faults = ParseFaultSpec("drop=0.05,dup=0.05,delay=0.3");
  for (const Model& model : models) {
    for (std::uint64_t seed = 1; seed <= 40; ++seed) {
      const bool faulty = seed % 2 == 0;
      FaultInjector f1(faults, seed);
      FaultInjector f2(faults, seed);
      ListedRandom listed(seed);
      RandomPolicy random(seed);
      EXPECT_EQ(RunWithPolicy(model, random, faulty ? &f1 : nullptr, 100000).trace,
                RunWithPolicy(model, listed, faulty ? &f2 : nullptr, 100000).trace) << "random, seed " << seed;
      FaultInjector f3(faults, seed);
      FaultInjector f4(faults, seed);
      const int depth = 1 + static_cast<int>(seed % 4);
      ListedPct listed_pct(seed, depth, 200);
      PctPolicy pct(seed, depth, 200);
      EXPECT_EQ(RunWithPolicy(model, pct, faulty ? &f3 : nullptr, 100000).trace,
                RunWithPolicy(model, listed_pct, faulty ? &f4 : nullptr, 100000).trace) << "pct, seed " << seed;
    }
  }
}

}  // namespace
}  // namespace cuvtrack::network
