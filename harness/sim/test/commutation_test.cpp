// The robot's commutation rule (RobotAgent::Commutes) against what the robots do, and the
// commuting source-set searches against the plain ones, on small closed loops.
//  (a) Along random runs, every pair of deliveries to one robot that the rule says commute
//      does commute there (network::CheckCommutation, and the world after both orders).
//  (b) The commuting searches reach exactly the final states and failures of sleep sets with
//      state matching (which prunes transitions only), and store fewer states.
//  (c) The same for the persistent-set rule (RobotAgent::CommutesWithEveryPriorDelivery):
//      every delivery it claims commutes, state and channels, with every other delivery to
//      its robot deliverable there, and the persistent-set search reaches what sleep sets do.
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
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
#include "harness/sim/test/exhaustive_loop.h"

namespace cuvtrack::sim {
namespace {

using network::ChannelKey;
using network::World;

using test::ExhaustiveLoop;

struct PairCounts {
  std::uint64_t claimed = 0;    // pairs the rule says commute
  std::uint64_t unclaimed = 0;  // pairs from different senders it says nothing of
};

// True when delivering t then u leaves the same world as u then t.
bool WorldCommutes(const World& world, const ChannelKey& t, const ChannelKey& u) {
  World tu = world;
  tu.Deliver(t);
  tu.Deliver(u);
  World ut = world;
  ut.Deliver(u);
  ut.Deliver(t);
  return tu.StateDigest() == ut.StateDigest();
}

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
      EXPECT_TRUE(WorldCommutes(world, t, u)) << messages::KindName(a.kind) << " / " << messages::KindName(b.kind);
    }
  }
}

// Calls `check` at every state of 4 random runs of the loop of 2 and 3 robots, both epochs,
// from placements 1 to 3 (`random_seed` picks the runs); stops at the first failure.
void AlongRandomRuns(std::uint64_t random_seed, const std::function<void(const World&)>& check) {
  std::mt19937_64 random(random_seed);
  for (const int robots : {2, 3}) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const network::Model model = BuildClosedLoopModel(ExhaustiveLoop(robots, seed));
      for (int run = 0; run < 4; ++run) {
        World world = model.initial;
        while (!world.Quiescent()) {
          check(world);
          if (testing::Test::HasFailure()) return;
          const std::size_t k = std::uniform_int_distribution<std::size_t>(0, world.EnabledCount() - 1)(random);
          world.Deliver(world.NthEnabled(k));
        }
      }
    }
  }
}

TEST(Commutation, EveryClaimedPairCommutesAlongRandomRuns) {
  PairCounts counts;
  AlongRandomRuns(7, [&counts](const World& world) { CheckPairs(world, &counts); });
  if (testing::Test::HasFailure()) return;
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
    ExpectSameOutcomes(BuildClosedLoopModel(ExhaustiveLoop(3, seed), 0), network::Reduction::kCommutingSourceSetsStateCache, true);
    ExpectSameOutcomes(BuildClosedLoopModel(ExhaustiveLoop(2, seed)), network::Reduction::kCommutingSourceSetsStateCache, false);
    ExpectSameOutcomes(BuildClosedLoopModel(ExhaustiveLoop(2, seed), 0), network::Reduction::kCommutingSourceSets, false);
  }
}

// Both epochs of the shipped 3-robot loop, where the PHD exchange's commuting pairs meet.
TEST(Commutation, CommutingSearchReachesEveryFinalStateOfTheThreeRobotLoop) {
  ExpectSameOutcomes(BuildClosedLoopModel(ExhaustiveLoop(3, 3)), network::Reduction::kCommutingSourceSetsStateCache, false);
}

// ---- the persistent-set rule (RobotAgent::CommutesWithEveryPriorDelivery) ----------------

// Every message in flight to robot `to` in `world`.
std::vector<const messages::Message*> InFlightTo(const World& world, int to) {
  std::vector<const messages::Message*> in_flight;
  for (const ChannelKey& c : world.Enabled()) {
    if (c.to != to) continue;
    for (const messages::Message& m : world.InFlight(c)) in_flight.push_back(&m);
  }
  return in_flight;
}

// For every delivery the rule claims in `world`, checks it against every other delivery to
// its robot enabled there, both orders: the agent's state and channels (CheckCommutation)
// and the world's digest. Counts claimed and unclaimed deliveries.
void CheckPriorDeliveryClaims(const World& world, PairCounts* counts) {
  const std::vector<ChannelKey> enabled = world.Enabled();
  for (const ChannelKey& t : enabled) {
    const agent::Agent& robot = world.agent(t.to);
    const messages::Message& a = world.Head(t);
    if (!robot.CommutesWithEveryPriorDelivery(a, InFlightTo(world, t.to))) {
      ++counts->unclaimed;
      continue;
    }
    ++counts->claimed;
    for (const ChannelKey& u : enabled) {
      if (u.to != t.to || u == t) continue;
      const messages::Message& b = world.Head(u);
      const network::CommuteCheck check = network::CheckCommutation(robot, a, b);
      EXPECT_TRUE(check.same_state) << "robot " << t.to << ": " << messages::KindName(a.kind) << " from " << t.from << ", "
                                    << messages::KindName(b.kind) << " from " << u.from;
      EXPECT_TRUE(check.same_channels) << messages::KindName(a.kind) << " / " << messages::KindName(b.kind);
      EXPECT_TRUE(WorldCommutes(world, t, u)) << messages::KindName(a.kind) << " / " << messages::KindName(b.kind);
    }
  }
}

// Along random runs of 2 and 3 robots over both epochs, every claimed delivery commutes with
// every other delivery to its robot deliverable there (the claim's instances that a run can
// show; the rest of it, messages not yet sent, rests on the argument in commutation.cpp and
// on the searches below reaching what sleep sets reach).
TEST(Commutation, EveryPriorDeliveryClaimCommutesAlongRandomRuns) {
  PairCounts counts;
  AlongRandomRuns(11, [&counts](const World& world) { CheckPriorDeliveryClaims(world, &counts); });
  if (testing::Test::HasFailure()) return;
  EXPECT_GT(counts.claimed, 0u) << "no claimed delivery was met: this test checked nothing";
  EXPECT_GT(counts.unclaimed, 0u);
}

// The persistent-set search reaches the final states and failures of sleep sets with state
// matching, and stores fewer states: both epochs of 2 robots and epoch 0 of 3, from several
// placements.
TEST(Commutation, PersistentSearchReachesEveryFinalStateOfSleepSets) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    ExpectSameOutcomes(BuildClosedLoopModel(ExhaustiveLoop(2, seed)), network::Reduction::kPersistentStateCache, true);
    ExpectSameOutcomes(BuildClosedLoopModel(ExhaustiveLoop(3, seed), 0), network::Reduction::kPersistentStateCache, true);
  }
}

// Both epochs of the shipped 3-robot loop; the stored states of both searches are reported.
TEST(Commutation, PersistentSearchReachesEveryFinalStateOfTheThreeRobotLoop) {
  const network::Model model = BuildClosedLoopModel(ExhaustiveLoop(3, 3));
  const Reached sleep = Reach(model, network::Reduction::kSleepSetsStateCache);
  const Reached persistent = Reach(model, network::Reduction::kPersistentStateCache);
  EXPECT_EQ(persistent.finals, sleep.finals);
  EXPECT_EQ(persistent.failures, sleep.failures);
  EXPECT_FALSE(sleep.finals.empty());
  EXPECT_LT(persistent.states, sleep.states);
  RecordProperty("sleep_sets_cache_states", std::to_string(sleep.states));
  RecordProperty("persistent_cache_states", std::to_string(persistent.states));
  std::printf("stored states: sleep-sets-cache %llu, persistent-cache %llu\n", static_cast<unsigned long long>(sleep.states),
              static_cast<unsigned long long>(persistent.states));
}

// A measurement, not run by default (harness/network/README.md, "Partial-order reduction"):
// over the reachable states of the shipped loop with CUVTRACK_MEASURE_ROBOTS robots (3 by
// default; the first 30 000 states met depth first for more), how many enabled deliveries
// commute with every other delivery to their robot enabled there (what a persistent-set rule
// could claim at best, if no message sent later could come first), and how many the rule
// claims; by kind (start/N: a kStart with N values). Every claimed one must be among the first.
TEST(Commutation, DISABLED_MeasurePersistentCandidates) {
  const char* robots_env = std::getenv("CUVTRACK_MEASURE_ROBOTS");
  const network::Model model = BuildClosedLoopModel(ExhaustiveLoop(robots_env != nullptr ? std::atoi(robots_env) : 3, 3));
  std::set<std::pair<std::uint64_t, std::uint64_t>> seen;
  std::vector<World> stack{model.initial};
  std::map<std::string, std::array<std::uint64_t, 3>> by_kind;  // deliveries, commuting with every enabled one, claimed
  std::array<std::uint64_t, 3> states{};                         // states, with a commuting delivery, with a claimed one
  while (!stack.empty() && states[0] < 30'000) {
    const World world = std::move(stack.back());
    stack.pop_back();
    const network::Digest digest = world.StateDigest();
    if (world.Quiescent() || !seen.insert({digest.a, digest.b}).second) continue;
    const std::vector<ChannelKey> enabled = world.Enabled();
    bool some = false;
    bool claimed_any = false;
    for (const ChannelKey& c : enabled) {
      const bool all = std::all_of(enabled.begin(), enabled.end(),
                                   [&](const ChannelKey& o) { return o.to != c.to || o == c || WorldCommutes(world, c, o); });
      const messages::Message& head = world.Head(c);
      const bool claimed = world.agent(c.to).CommutesWithEveryPriorDelivery(head, InFlightTo(world, c.to));
      EXPECT_TRUE(all || !claimed) << messages::KindName(head.kind);
      std::string kind(messages::KindName(head.kind));
      if (head.kind == messages::Kind::kStart) kind += "/" + std::to_string(head.values.size());
      std::array<std::uint64_t, 3>& k = by_kind[kind];
      k[0] += 1;
      k[1] += all ? 1 : 0;
      k[2] += claimed ? 1 : 0;
      some = some || all;
      claimed_any = claimed_any || claimed;
      World next = world;
      next.Deliver(c);
      stack.push_back(std::move(next));
    }
    states[0] += 1;
    states[1] += some ? 1 : 0;
    states[2] += claimed_any ? 1 : 0;
  }
  std::printf("states %llu, with a delivery commuting with every enabled one to its robot %llu, with a claimed one %llu\n",
              static_cast<unsigned long long>(states[0]), static_cast<unsigned long long>(states[1]),
              static_cast<unsigned long long>(states[2]));
  for (const auto& [kind, k] : by_kind) {
    std::printf("%-12s deliveries %8llu  commuting %8llu  claimed %8llu\n", kind.c_str(), static_cast<unsigned long long>(k[0]),
                static_cast<unsigned long long>(k[1]), static_cast<unsigned long long>(k[2]));
  }
}

}  // namespace
}  // namespace cuvtrack::sim
