#include "harness/network/world.h"

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <string>
#include <vector>

#include "core/agent/naive_blocking_agent.h"
#include "core/agent/sequential_exchange_agent.h"
#include "core/messages/wire.h"

namespace cuvtrack::network {
namespace {

using messages::Kind;
using messages::kDriverId;

World Pair() {
  std::vector<std::unique_ptr<agent::Agent>> agents;
  agents.push_back(std::make_unique<agent::NaiveBlockingAgent>(agent::NaiveBlockingConfig{.id = 4, .targets = {}}));
  agents.push_back(std::make_unique<agent::NaiveBlockingAgent>(agent::NaiveBlockingConfig{.id = 1, .targets = {4}}));
  return World(std::move(agents));
}

TEST(WorldTest, StartsAreInFlightAndAgentsSorted) {
  const World world = Pair();
  EXPECT_EQ(world.Enabled(), (std::vector<ChannelKey>{{kDriverId, 1}, {kDriverId, 4}}));
  EXPECT_EQ(world.agents().front()->id(), 1);
  EXPECT_EQ(world.Head({kDriverId, 4}).kind, Kind::kStart);
  EXPECT_THROW((void)world.Head({1, 4}), std::invalid_argument);
  EXPECT_THROW((void)world.agent(2), std::invalid_argument);
}

TEST(WorldTest, FirstEnabledIsTheSmallestChannelInFlight) {
  World world = Pair();
  while (!world.Quiescent()) {
    EXPECT_EQ(world.FirstEnabled(), world.Enabled().front());
    (void)world.Apply(Step{world.FirstEnabled(), Action::kDeliver});
  }
  EXPECT_THROW((void)world.FirstEnabled(), std::logic_error);
}

TEST(WorldTest, DeliveringRecordsTheEntryAndPostsReplies) {
  World world = Pair();
  const TraceEntry start = world.Apply(Step{{kDriverId, 1}, Action::kDeliver});
  EXPECT_EQ(start.index, 0);
  EXPECT_EQ(start.kind, Kind::kStart);
  EXPECT_EQ(world.Pending({1, 4}), 1u);
  const TraceEntry request = world.Apply(Step{{1, 4}, Action::kDeliver});
  EXPECT_EQ(request.kind, Kind::kRequest);
  EXPECT_EQ(request.hash, messages::PayloadHash(agent::MakeMessage(Kind::kRequest, 1, 4, 1)));
  EXPECT_EQ(world.Head({4, 1}).kind, Kind::kReply);  // 4 has not started: it serves at once
  EXPECT_THROW((void)world.Apply(Step{{1, 4}, Action::kDeliver}), std::invalid_argument);
}

TEST(WorldTest, FaultActions) {
  World dropped = Pair();
  (void)dropped.Apply(Step{{kDriverId, 1}, Action::kDeliver});
  (void)dropped.Apply(Step{{1, 4}, Action::kDrop});
  EXPECT_TRUE(dropped.IsEnabled({kDriverId, 4}));
  EXPECT_FALSE(dropped.IsEnabled({1, 4}));

  World duplicated = Pair();
  (void)duplicated.Apply(Step{{kDriverId, 1}, Action::kDeliver});
  (void)duplicated.Apply(Step{{1, 4}, Action::kDuplicate});
  EXPECT_EQ(duplicated.Pending({1, 4}), 1u);  // the original stays
  EXPECT_EQ(duplicated.Pending({4, 1}), 1u);  // the copy was served
}

TEST(WorldTest, CopiesAreIndependentAndStatesCanonical) {
  World a = Pair();
  World b = a;
  std::string sa;
  std::string sb;
  a.AppendState(&sa);
  b.AppendState(&sb);
  EXPECT_EQ(sa, sb);
  (void)b.Apply(Step{{kDriverId, 1}, Action::kDeliver});
  EXPECT_FALSE(a.agent(1).finished());
  std::string sb2;
  b.AppendState(&sb2);
  EXPECT_NE(sa, sb2);
  // Different orders of independent deliveries reach the same state.
  World x = Pair();
  World y = Pair();
  (void)x.Apply(Step{{kDriverId, 1}, Action::kDeliver});
  (void)x.Apply(Step{{kDriverId, 4}, Action::kDeliver});
  (void)y.Apply(Step{{kDriverId, 4}, Action::kDeliver});
  (void)y.Apply(Step{{kDriverId, 1}, Action::kDeliver});
  std::string sx;
  std::string sy;
  x.AppendState(&sx);
  y.AppendState(&sy);
  EXPECT_EQ(sx, sy);
}

// A copy shares its agents until a step changes one (copy on write) and keeps the digests of
// the parts that did not change: every digest equals that of a world that reached the same
// state without any cache, and neither world sees the other's steps.
TEST(WorldTest, CopiesShareUntilWrittenAndDigestsFollowEveryChange) {
  World a = Pair();
  const Digest start = a.StateDigest();
  std::string sa;
  a.AppendState(&sa);
  World b = a;
  EXPECT_EQ(b.StateDigest(), start);
  EXPECT_EQ(b.agents()[0].get(), a.agents()[0].get());  // shared
  (void)b.Apply(Step{{kDriverId, 1}, Action::kDeliver});
  EXPECT_NE(b.agents()[0].get(), a.agents()[0].get());  // robot 1 got its own copy
  EXPECT_EQ(b.agents()[1].get(), a.agents()[1].get());  // robot 4 is still shared
  std::string sa2;
  a.AppendState(&sa2);
  EXPECT_EQ(sa, sa2);
  EXPECT_EQ(a.StateDigest(), start);
  World fresh = Pair();  // the same step, no digest taken before it
  (void)fresh.Apply(Step{{kDriverId, 1}, Action::kDeliver});
  EXPECT_EQ(b.StateDigest(), fresh.StateDigest());
  EXPECT_NE(b.StateDigest(), start);
  // Different orders of independent deliveries reach the same digest, cached parts or not.
  World x = Pair();
  World y = Pair();
  (void)x.StateDigest();
  (void)x.Apply(Step{{kDriverId, 1}, Action::kDeliver});
  (void)x.StateDigest();
  (void)x.Apply(Step{{kDriverId, 4}, Action::kDeliver});
  (void)y.Apply(Step{{kDriverId, 4}, Action::kDeliver});
  (void)y.Apply(Step{{kDriverId, 1}, Action::kDeliver});
  EXPECT_EQ(x.StateDigest(), y.StateDigest());
  // mutable_agent unshares too, and drops the agent's digest.
  World c = a;
  (void)c.mutable_agent(4);
  EXPECT_NE(c.agents()[1].get(), a.agents()[1].get());
  EXPECT_EQ(c.StateDigest(), start);
}

World SequentialTeam() {
  std::vector<std::unique_ptr<agent::Agent>> agents;
  for (int k = 0; k < 4; ++k) {
    agents.push_back(std::make_unique<agent::SequentialExchangeAgent>(agent::SequentialConfig{.id = k, .exchange_set = {0, 1, 2, 3}}));
  }
  return World(std::move(agents));
}

// Applies up to `steps` deliveries to `world`, each on the channel a draw of `seed` picks.
std::vector<TraceEntry> DeliverRandomly(World& world, std::uint64_t seed, int steps) {
  std::mt19937_64 rng(seed);
  std::vector<TraceEntry> trace;
  for (int k = 0; k < steps && !world.Quiescent(); ++k) {
    const std::uint64_t draw = rng();
    trace.push_back(world.Apply(Step{world.NthEnabled(draw % world.EnabledCount()), Action::kDeliver}));
  }
  return trace;
}

std::string StateOf(const World& world) {
  std::string out;
  world.AppendState(&out);
  return out;
}

// A world assigned another is a copy of it, whatever it held before (messages still in
// flight, agents of another type): it runs step for step as a fresh copy does, leaves the
// original as it was, and copies into the agents it owned alone instead of cloning them.
TEST(WorldTest, AssignedWorldsRunAsFreshCopiesAndReuseTheirAgents) {
  const World initial = SequentialTeam();
  const std::string start = StateOf(initial);
  World reused = Pair();
  int reused_agents = 0;
  for (std::uint64_t seed = 0; seed < 24; ++seed) {
    // The agents reused owned alone and that are of the team's type (not Pair's, at first).
    std::vector<const agent::Agent*> owned;
    for (const auto& a : reused.agents()) owned.push_back(a.use_count() == 1 && seed > 0 ? a.get() : nullptr);
    reused = initial;
    ASSERT_EQ(StateOf(reused), start);
    EXPECT_EQ(reused.Enabled(), initial.Enabled());
    EXPECT_EQ(reused.steps(), 0);
    EXPECT_TRUE(reused.OpenedSince(reused.OpenedCount())->empty());
    World fresh = initial;
    // Odd seeds stop half way, so that the next assignment finds messages in flight.
    const int steps = seed % 2 == 1 ? 9 : 1000;
    EXPECT_EQ(DeliverRandomly(reused, seed, steps), DeliverRandomly(fresh, seed, steps)) << "seed " << seed;
    EXPECT_EQ(StateOf(reused), StateOf(fresh)) << "seed " << seed;
    EXPECT_EQ(reused.Enabled(), fresh.Enabled()) << "seed " << seed;
    EXPECT_EQ(StateOf(initial), start);
    if (steps < 1000) continue;
    ASSERT_TRUE(reused.Quiescent());
    for (std::size_t k = 0; k < owned.size(); ++k) {
      if (owned[k] == nullptr) continue;
      EXPECT_EQ(reused.agents()[k].get(), owned[k]) << "seed " << seed << ", robot " << k;
      ++reused_agents;
    }
  }
  EXPECT_GT(reused_agents, 30);  // the reuse was exercised, not only the fallback to Clone
  // Back to agents without AssignFrom: cloned, and still a copy.
  const World pair = Pair();
  reused = pair;
  World fresh = pair;
  EXPECT_EQ(DeliverRandomly(reused, 5, 1000), DeliverRandomly(fresh, 5, 1000));
  EXPECT_EQ(StateOf(reused), StateOf(fresh));
  EXPECT_NE(reused.agents()[0].get(), pair.agents()[0].get());
}

// Counts the times the network fell quiet; ticks robot 0 the first time only.
class QuietCounter final : public Driver {
 public:
  [[nodiscard]] std::unique_ptr<Driver> Clone() const override { return std::make_unique<QuietCounter>(*this); }
  [[nodiscard]] std::vector<int> Reach(int /*sender*/) const override { return {}; }
  [[nodiscard]] std::vector<messages::Message> OnQuiet(const World& /*world*/) override {
    if (quiet_++ > 0) return {};
    return {agent::MakeMessage(Kind::kStart, kDriverId, 0, 0)};
  }
  void AppendState(std::string* out) const override { messages::ByteWriter(out).I32(quiet_); }

 private:
  int quiet_ = 0;
};

World Lone() {
  std::vector<std::unique_ptr<agent::Agent>> agents;
  agents.push_back(std::make_unique<agent::NaiveBlockingAgent>(agent::NaiveBlockingConfig{.id = 0, .targets = {}}));
  return World(std::move(agents), std::make_unique<QuietCounter>());
}

// The driver's digest follows its state too: a copy that was digested before the driver
// changed (on quiescence) digests as a world that never was.
TEST(WorldTest, DriverDigestFollowsTheDriver) {
  World digested = Lone();
  const Digest before = digested.StateDigest();
  World copy = digested;
  (void)copy.Apply(Step{{kDriverId, 0}, Action::kDeliver});
  World fresh = Lone();
  (void)fresh.Apply(Step{{kDriverId, 0}, Action::kDeliver});
  EXPECT_EQ(copy.StateDigest(), fresh.StateDigest());
  EXPECT_NE(copy.StateDigest(), before);
  EXPECT_EQ(digested.StateDigest(), before);
  std::string a;
  std::string b;
  std::string start;
  digested.AppendState(&a);
  fresh.AppendState(&b);
  Lone().AppendState(&start);
  EXPECT_NE(a, b);
  EXPECT_EQ(a, start);  // the copy's driver changed, not the original's
}

// A row's channels close from the front by moving its start and reopen in the dead slots before
// it (World::Row): whatever the order of openings and closings, the channels in flight, their
// order and a copy's state are those of a plain sorted list of them.
TEST(WorldTest, ChannelsInFlightFollowEveryOpeningAndClosing) {
  constexpr int kRobots = 20;
  std::vector<std::unique_ptr<agent::Agent>> agents;
  for (int id = 0; id < kRobots; ++id) {
    agents.push_back(std::make_unique<agent::NaiveBlockingAgent>(agent::NaiveBlockingConfig{.id = id, .targets = {}}));
  }
  World world(std::move(agents));
  std::map<int, std::size_t> pending;  // the model: start events in flight per robot
  for (int id = 0; id < kRobots; ++id) pending[id] = 1;
  std::mt19937 rng(7);
  for (int op = 0; op < 2000; ++op) {
    const std::uint32_t draw = rng();
    if (draw % 3 == 0 || world.Quiescent()) {
      const int id = static_cast<int>((draw / 3) % kRobots);
      world.Tick(id);
      ++pending[id];
    } else if (draw % 3 == 1) {
      const ChannelKey first = world.Enabled().front();  // the front of the row closes first
      (void)world.Apply(Step{first, Action::kDeliver});
      if (--pending[first.to] == 0) pending.erase(first.to);
    } else {
      const ChannelKey chosen = world.NthEnabled((draw / 3) % world.EnabledCount());
      (void)world.Apply(Step{chosen, Action::kDeliver});
      if (--pending[chosen.to] == 0) pending.erase(chosen.to);
    }
    std::vector<ChannelKey> expected;
    for (const auto& [id, count] : pending) {
      expected.push_back({kDriverId, id});
      ASSERT_EQ(world.Pending({kDriverId, id}), count);
    }
    const std::vector<ChannelKey> enabled = world.Enabled();
    ASSERT_EQ(enabled, expected) << "after operation " << op;
    for (std::size_t k = 0; k < enabled.size(); ++k) ASSERT_EQ(world.NthEnabled(k), enabled[k]);
    std::string state;
    std::string copied;
    world.AppendState(&state);
    World(world).AppendState(&copied);
    ASSERT_EQ(copied, state);
  }
}

TEST(WorldTest, RejectsRepeatedIds) {
  std::vector<std::unique_ptr<agent::Agent>> agents;
  agents.push_back(std::make_unique<agent::NaiveBlockingAgent>(agent::NaiveBlockingConfig{.id = 1, .targets = {}}));
  agents.push_back(std::make_unique<agent::NaiveBlockingAgent>(agent::NaiveBlockingConfig{.id = 1, .targets = {}}));
  EXPECT_THROW(World(std::move(agents)), std::invalid_argument);
}

}  // namespace
}  // namespace cuvtrack::network
