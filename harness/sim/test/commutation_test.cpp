// The robot's commutation rule (RobotAgent::Commutes) against what the robots do, and the
// commuting source-set searches against the plain ones, on small closed loops.
//  (a) Along random runs, every pair of deliveries to one robot that the rule says commute
//      does commute there (network::CheckCommutation, and the world after both orders).
//  (b) The commuting searches reach exactly the final states and failures of sleep sets with
//      state matching (which prunes transitions only), and store fewer states.
#include <cstdint>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "harness/network/commutation.h"
#include "harness/network/explorer.h"
#include "harness/sim/closed_loop.h"
#include "harness/sim/sim_scenario.h"

namespace cuvtrack::sim {
namespace {

using network::ChannelKey;
using network::World;

// scenarios/robot_loop_exhaustive.json with `robots` robots, placed from `seed`.
SimScenario Loop(int robots, std::uint64_t seed) {
  SimScenario s = ReadSimScenario(std::string(CUVTRACK_SOURCE_DIR) + "/scenarios/robot_loop_exhaustive.json");
  s.robots.count = robots;
  s.seed = seed;
  return s;
}

struct PairCounts {
  std::uint64_t claimed = 0;    // pairs the rule says commute
  std::uint64_t unclaimed = 0;  // pairs from different senders it says nothing of
};

// Checks every pair of deliveries to one robot enabled in `world` that the rule claims.
void CheckPairs(const World& world, PairCounts* counts) {
  const std::vector<ChannelKey> enabled = world.Enabled();
  for (std::size_t i = 0; i < enabled.size(); ++i) {
    for (std::size_t j = i + 1; j < enabled.size(); ++j) {
      const ChannelKey& t = enabled[i];
      const ChannelKey& u = enabled[j];
      if (t.to != u.to) continue;
      const agent::Agent& robot = world.agent(t.to);
      const messages::Message& a = world.Head(t);
      const messages::Message& b = world.Head(u);
      ASSERT_EQ(robot.Commutes(a, b), robot.Commutes(b, a)) << "the rule must be symmetric";
      if (!robot.Commutes(a, b)) {
        ++counts->unclaimed;
        continue;
      }
      ++counts->claimed;
      EXPECT_TRUE(robot.MayCommute(a) && robot.MayCommute(b));
      const network::CommuteCheck check = network::CheckCommutation(robot, a, b);
      EXPECT_TRUE(check.same_state) << "robot " << t.to << ": " << messages::KindName(a.kind) << " from " << t.from << ", "
                                    << messages::KindName(b.kind) << " from " << u.from;
      EXPECT_TRUE(check.same_outboxes) << messages::KindName(a.kind) << " / " << messages::KindName(b.kind);
      EXPECT_TRUE(check.disjoint) << messages::KindName(a.kind) << " / " << messages::KindName(b.kind);
      World tu = world;
      tu.Deliver(t);
      tu.Deliver(u);
      World ut = world;
      ut.Deliver(u);
      ut.Deliver(t);
      EXPECT_TRUE(tu.StateDigest() == ut.StateDigest()) << messages::KindName(a.kind) << " / " << messages::KindName(b.kind);
    }
  }
}

TEST(Commutation, EveryClaimedPairCommutesAlongRandomRuns) {
  PairCounts counts;
  std::mt19937_64 random(7);
  for (const int robots : {2, 3}) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const network::Model model = BuildClosedLoopModel(Loop(robots, seed));
      for (int run = 0; run < 4; ++run) {
        World world = model.initial;
        while (!world.Quiescent()) {
          CheckPairs(world, &counts);
          if (testing::Test::HasFailure()) return;
          const std::size_t k = std::uniform_int_distribution<std::size_t>(0, world.EnabledCount() - 1)(random);
          world.Deliver(world.NthEnabled(k));
        }
      }
    }
  }
  EXPECT_GT(counts.claimed, 0u) << "no claimed pair was met: this test checked nothing";
  EXPECT_GT(counts.unclaimed, 0u);
}

// The final states (as the model's check sees them) and failures an exhaustive search reached.
struct Reached {
  std::set<std::string> finals;
  std::set<std::string> failures;
  std::uint64_t states = 0;
};

Reached Reach(const network::Model& base, network::Reduction reduction) {
  Reached reached;
  network::Model model = base;
  model.check = [&reached, &base](const World& world) {
    std::string state;
    world.AppendState(&state);
    reached.finals.insert(state);
    return base.check(world);
  };
  network::ExploreOptions options;
  options.strategy = network::Strategy::kExhaustive;
  options.reduction = reduction;
  options.schedules = 10'000'000;
  options.shrink = false;
  options.max_reports = 1000;
  const network::ExploreResult result = network::Explore(model, options);
  EXPECT_TRUE(result.complete) << network::ReductionName(reduction);
  for (const network::Report& r : result.deadlocks) reached.failures.insert(r.detail);
  for (const network::Report& r : result.violations) reached.failures.insert(r.detail);
  reached.states = result.states;
  return reached;
}

void ExpectSameOutcomes(const network::Model& model, network::Reduction reduction, bool smaller) {
  const Reached sleep = Reach(model, network::Reduction::kSleepSetsStateCache);
  const Reached commute = Reach(model, reduction);
  EXPECT_EQ(commute.finals, sleep.finals) << network::ReductionName(reduction);
  EXPECT_EQ(commute.failures, sleep.failures) << network::ReductionName(reduction);
  EXPECT_FALSE(sleep.finals.empty());
  if (smaller) {
    EXPECT_LT(commute.states, sleep.states);
  }
}

// Epoch 0 of 3 robots (beacons of one epoch meet at every robot), and both epochs of 2
// robots, from several placements; without state matching on epoch 0 of 2 robots.
TEST(Commutation, CommutingSearchesReachEveryFinalStateOfSleepSets) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    ExpectSameOutcomes(BuildClosedLoopModel(Loop(3, seed), 0), network::Reduction::kCommutingSourceSetsStateCache, true);
    ExpectSameOutcomes(BuildClosedLoopModel(Loop(2, seed)), network::Reduction::kCommutingSourceSetsStateCache, false);
    ExpectSameOutcomes(BuildClosedLoopModel(Loop(2, seed), 0), network::Reduction::kCommutingSourceSets, false);
  }
}

// Both epochs of the shipped 3-robot loop, where the PHD exchange's commuting pairs meet.
TEST(Commutation, CommutingSearchReachesEveryFinalStateOfTheThreeRobotLoop) {
  ExpectSameOutcomes(BuildClosedLoopModel(Loop(3, 3)), network::Reduction::kCommutingSourceSetsStateCache, false);
}

}  // namespace
}  // namespace cuvtrack::sim
