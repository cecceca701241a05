#include "harness/network/explorer.h"

#include <memory>
#include <set>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "core/messages/wire.h"
#include "harness/network/test/test_models.h"
#include "harness/network/trace.h"

namespace cuvtrack::network {
namespace {

const std::vector<std::vector<int>> kAllToAll4 = {{0, 1, 2, 3}, {0, 1, 2, 3}, {0, 1, 2, 3}, {0, 1, 2, 3}};
// Asymmetric: 0 ∈ E_1 but 1 ∉ E_0; 3 ∈ E_2 but 2 ∉ E_3.
const std::vector<std::vector<int>> kAsymmetric = {{0, 2}, {0, 1}, {1, 2, 3}, {0, 3}};

ExploreOptions Options(Strategy strategy, std::uint64_t schedules) {
  ExploreOptions o;
  o.strategy = strategy;
  o.schedules = schedules;
  o.seed = 11;
  return o;
}

TEST(ExplorerTest, NaiveBlockingDeadlockIsFoundAndShrunk) {
  const Model model = BuildModel(testing::LineScenario("naive_blocking", kAllToAll4));
  const ExploreResult result = Explore(model, Options(Strategy::kRandom, 50));
  EXPECT_EQ(result.schedules_run, 50u);
  ASSERT_FALSE(result.deadlocks.empty());
  const Report& report = result.deadlocks.front();
  ASSERT_TRUE(report.run.deadlock.has_value());
  EXPECT_GE(report.run.deadlock->cycle.size(), 2u);
  EXPECT_LE(report.choices.size(), 2u);  // the canonical completion deadlocks by itself
  EXPECT_LE(report.run.trace.size(), 8u);
  EXPECT_NE(report.detail.find("cycle 0 -> 1 -> 0"), std::string::npos) << report.detail;
}

TEST(ExplorerTest, FixedSequentialPassesExhaustiveSearch) {
  const Model model = BuildModel(testing::LineScenario("sequential", kAsymmetric));
  const ExploreResult result = Explore(model, Options(Strategy::kExhaustive, 1'000'000));
  EXPECT_TRUE(result.complete);
  EXPECT_TRUE(result.deadlocks.empty());
  EXPECT_TRUE(result.violations.empty());
  EXPECT_EQ(result.schedules_run, 1u);  // every interleaving ends in the same state
  EXPECT_GT(result.states, 10u);
}

// A check that examines nothing passes everything: every checked run says how much each
// property looked at, and the exploration sums it.
TEST(ExplorerTest, EveryCheckedRunSaysWhatEachPropertyExamined) {
  const Model model = BuildModel(testing::LineScenario("sequential", kAsymmetric));
  LockstepPolicy lockstep;
  const RunOutcome one = RunWithPolicy(model, lockstep, nullptr, 1'000'000);
  ASSERT_FALSE(one.failed());
  EXPECT_EQ(one.examined.at(kDeadlockFree), (Examined{"robots", 4}));
  const Examined receipts = one.examined.at("exchange_complete");
  EXPECT_EQ(receipts.unit, "expected_receipts");
  EXPECT_GT(receipts.count, 0);

  const ExploreResult random = Explore(model, Options(Strategy::kRandom, 7));
  ASSERT_EQ(random.schedules_run, 7u);
  EXPECT_EQ(random.examined.at(kDeadlockFree).count, 7 * 4);
  EXPECT_EQ(random.examined.at("exchange_complete").count, 7 * receipts.count);

  const ExploreResult exhaustive = Explore(model, Options(Strategy::kExhaustive, 1'000'000));
  ASSERT_GT(exhaustive.schedules_run, 0u);
  EXPECT_EQ(exhaustive.examined.at(kDeadlockFree).count, static_cast<std::int64_t>(4 * exhaustive.schedules_run));
}

// A deadlocked run is judged only by deadlock_free: the model's checks examined nothing in it.
TEST(ExplorerTest, ADeadlockedRunExaminesOnlyDeadlockFreedom) {
  const Model model = BuildModel(testing::LineScenario("sequential_paper", kAsymmetric));
  const ExploreResult result = Explore(model, Options(Strategy::kExhaustive, 1'000'000));
  ASSERT_FALSE(result.deadlocks.empty());
  const RunOutcome& deadlocked = result.deadlocks.front().run;
  EXPECT_EQ(deadlocked.examined.size(), 1u);
  EXPECT_EQ(deadlocked.examined.count(kDeadlockFree), 1u);
}

TEST(ExplorerTest, PaperSequentialDeadlocksWithAsymmetricSets) {
  const Model model = BuildModel(testing::LineScenario("sequential_paper", kAsymmetric));
  const ExploreResult result = Explore(model, Options(Strategy::kExhaustive, 1'000'000));
  EXPECT_TRUE(result.complete);
  ASSERT_FALSE(result.deadlocks.empty());
  EXPECT_TRUE(result.deadlocks.front().run.deadlock.has_value());
}

TEST(ExplorerTest, ReductionsFindTheSameOutcomesWithFewerRuns) {
  const Model model = BuildModel(testing::LineScenario("sequential_paper", {{0, 1, 2}, {0, 1, 2}, {1, 2}}));
  std::vector<ExploreResult> results;
  for (const Reduction r : {Reduction::kNone, Reduction::kSleepSets, Reduction::kSleepSetsStateCache}) {
    ExploreOptions o = Options(Strategy::kExhaustive, 10'000'000);
    o.reduction = r;
    o.max_reports = 100;
    results.push_back(Explore(model, o));
    EXPECT_TRUE(results.back().complete);
  }
  EXPECT_GT(results[0].schedules_run, results[1].schedules_run);
  EXPECT_GE(results[1].schedules_run, results[2].schedules_run);
  EXPECT_GT(results[0].transitions, results[1].transitions);
  EXPECT_GE(results[1].transitions, results[2].transitions);
  EXPECT_EQ(results[0].deadlocks.size(), results[1].deadlocks.size());
  EXPECT_EQ(results[1].deadlocks.size(), results[2].deadlocks.size());
  // Without reduction, every complete interleaving is executed once.
  EXPECT_EQ(static_cast<double>(results[0].schedules_run), CountInterleavings(model));
}

TEST(ExplorerTest, SameSeedGivesByteIdenticalTraces) {
  const Model model = BuildModel(testing::LineScenario("naive_blocking", kAllToAll4));
  for (const Strategy s : {Strategy::kRandom, Strategy::kPct}) {
    ExploreOptions o = Options(s, 20);
    o.shrink = false;
    const ExploreResult a = Explore(model, o);
    const ExploreResult b = Explore(model, o);
    ASSERT_EQ(a.deadlocks.size(), b.deadlocks.size());
    ASSERT_FALSE(a.deadlocks.empty());
    for (std::size_t k = 0; k < a.deadlocks.size(); ++k) {
      EXPECT_EQ(FormatTrace({}, a.deadlocks[k].run.trace), FormatTrace({}, b.deadlocks[k].run.trace));
    }
    EXPECT_EQ(a.distinct_traces, b.distinct_traces);
  }
}

TEST(ExplorerTest, FaultsAreNamedInTheReport) {
  const Model model = BuildModel(testing::LineScenario("sequential", kAllToAll4));
  ExploreOptions o = Options(Strategy::kRandom, 30);
  o.faults = ParseFaultSpec("drop=0.2");
  const ExploreResult result = Explore(model, o);
  ASSERT_FALSE(result.deadlocks.empty());
  for (const Report& r : result.deadlocks) {
    ASSERT_FALSE(r.faults.empty()) << "the fixed protocol only fails through a fault";
    EXPECT_EQ(r.faults.front().action, Action::kDrop);
  }
  o.strategy = Strategy::kExhaustive;
  EXPECT_THROW((void)Explore(model, o), std::invalid_argument);
}

TEST(ExplorerTest, ShrinkKeepsTheFailure) {
  const Model model = BuildModel(testing::LineScenario("sequential_paper", kAsymmetric));
  RandomPolicy policy(3);
  const RunOutcome run = RunWithPolicy(model, policy, nullptr, 10000);
  ASSERT_TRUE(run.deadlock.has_value());
  const std::vector<Step> shrunk = Shrink(model, run, 10000);
  EXPECT_LE(shrunk.size(), run.schedule.size());
  EXPECT_TRUE(Replay(model, shrunk, false, 10000).deadlock.has_value());
  // Strict replay of the full schedule reproduces the trace exactly.
  EXPECT_EQ(Replay(model, run.schedule, true, 10000).trace, run.trace);
}

// A model in which every run that completes fails a property, so a deadlocking schedule has
// nearby schedules that fail differently: shrinking must keep the deadlock, not settle for
// any failure. The fixed protocol deadlocks only through a dropped message, and the
// canonical completion (no drop) finishes.
TEST(ExplorerTest, ShrinkKeepsTheKindOfFailure) {
  Model model = BuildModel(testing::LineScenario("sequential", kAllToAll4));
  model.properties.push_back("never_finishes");
  model.check = [](const World&) { return std::vector<Finding>{{"never_finishes", "every completed run fails"}}; };
  const RunOutcome canonical = Replay(model, {}, /*strict=*/false, 10000);
  ASSERT_FALSE(canonical.deadlock.has_value()) << "the canonical completion must finish for this test to mean anything";
  ASSERT_FALSE(canonical.violations.empty());
  int deadlocks = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    RandomPolicy policy(seed);
    FaultInjector faults(ParseFaultSpec("drop=0.2"), seed);
    const RunOutcome run = RunWithPolicy(model, policy, &faults, 10000);
    if (!run.deadlock) continue;
    ++deadlocks;
    const RunOutcome shrunk = Replay(model, Shrink(model, run, 10000), /*strict=*/false, 10000);
    ASSERT_TRUE(shrunk.deadlock.has_value()) << "seed " << seed << ": the shrunk schedule fails another way";
    EXPECT_TRUE(shrunk.violations.empty()) << "seed " << seed;
  }
  ASSERT_GT(deadlocks, 0) << "no seed deadlocked";
  // Explore files the shrunk deadlock as a deadlock as well.
  ExploreOptions o = Options(Strategy::kRandom, 20);
  o.faults = ParseFaultSpec("drop=0.2");
  const ExploreResult result = Explore(model, o);
  ASSERT_FALSE(result.deadlocks.empty());
  for (const Report& report : result.deadlocks) EXPECT_TRUE(report.run.deadlock.has_value()) << report.detail;
}

}  // namespace
}  // namespace cuvtrack::network

namespace cuvtrack::network {
namespace {

// An agent that sends a message to every other robot of `team` on its start, keeps the
// senders of what it receives in arrival order (so deliveries to it never commute), and
// claims, falsely, that every delivery commutes with every one before it.
class ClaimingAgent final : public agent::Agent {
 public:
  ClaimingAgent(int id, int team) : id_(id), team_(team) {}
  [[nodiscard]] int id() const override { return id_; }
  [[nodiscard]] agent::Outbox OnStart() override {
    agent::Outbox out;
    for (int k = 0; k < team_; ++k) {
      if (k != id_) out.push_back(agent::MakeMessage(messages::Kind::kRequest, id_, k, 0));
    }
    return out;
  }
  [[nodiscard]] agent::Outbox OnMessage(const messages::Message& message) override {
    received_.push_back(message.from);
    return {};
  }
  [[nodiscard]] std::vector<agent::Wait> waiting_for() const override { return {}; }
  [[nodiscard]] bool finished() const override { return true; }
  [[nodiscard]] bool CommutesWithEveryPriorDelivery(const messages::Message& /*m*/,
                                                    std::span<const messages::Message* const> /*in_flight*/) const override {
    return true;
  }
  [[nodiscard]] std::unique_ptr<agent::Agent> Clone() const override { return std::make_unique<ClaimingAgent>(*this); }
  void AppendState(std::string* out) const override { messages::ByteWriter(out).I32List(received_); }

 private:
  int id_;
  int team_;
  std::vector<std::int32_t> received_;
};

// Starts every robot of `team` once; says it has timer choices when `timers` (it fires none).
class StartOnce final : public Driver {
 public:
  StartOnce(int team, bool timers) : team_(team), timers_(timers) {}
  [[nodiscard]] std::unique_ptr<Driver> Clone() const override { return std::make_unique<StartOnce>(*this); }
  [[nodiscard]] std::vector<int> Reach(int /*sender*/) const override { return {}; }
  [[nodiscard]] bool HasTimerChoices() const override { return timers_; }
  [[nodiscard]] std::vector<messages::Message> OnQuiet(const World& /*world*/) override {
    std::vector<messages::Message> ticks;
    for (int k = 0; k < team_ && !started_; ++k) ticks.push_back(agent::MakeMessage(messages::Kind::kStart, messages::kDriverId, k, 0));
    started_ = true;
    return ticks;
  }
  void AppendState(std::string* out) const override { messages::ByteWriter(out).U8(started_ ? 1 : 0); }

 private:
  int team_;
  bool timers_;
  bool started_ = false;
};

// The final states an exhaustive search under `reduction` reaches, and its stored states.
std::pair<std::set<std::string>, std::uint64_t> FinalsOf(bool timers, Reduction reduction) {
  std::vector<std::unique_ptr<agent::Agent>> agents;
  for (int k = 0; k < 3; ++k) agents.push_back(std::make_unique<ClaimingAgent>(k, 3));
  std::set<std::string> finals;
  Model model{.initial = World(std::move(agents), std::make_unique<StartOnce>(3, timers)), .properties = {}, .check = {}, .examined = {}};
  model.check = [&finals](const World& world) {
    std::string state;
    world.AppendState(&state);
    finals.insert(state);
    return std::vector<Finding>{};
  };
  ExploreOptions options = Options(Strategy::kExhaustive, 1'000'000);
  options.reduction = reduction;
  const ExploreResult result = Explore(model, options);
  EXPECT_TRUE(result.complete);
  return {finals, result.states};
}

// The persistent-set search trusts the agents' claim: with a false one it reaches one final
// state of the 2^3 (each robot's two arrivals in either order). And it does not trust it when
// the driver may fire timers ahead of quiescence: then it is sleep sets with state matching.
TEST(ExplorerTest, PersistentSetsTrustTheClaimButNotWithTimerChoices) {
  const auto [sleep_finals, sleep_states] = FinalsOf(false, Reduction::kSleepSetsStateCache);
  EXPECT_EQ(sleep_finals.size(), 8u);
  const auto [trusted, trusted_states] = FinalsOf(false, Reduction::kPersistentStateCache);
  EXPECT_EQ(trusted.size(), 1u);
  EXPECT_LT(trusted_states, sleep_states);
  const auto [guarded, guarded_states] = FinalsOf(true, Reduction::kPersistentStateCache);
  EXPECT_EQ(guarded, FinalsOf(true, Reduction::kSleepSetsStateCache).first);
  EXPECT_EQ(guarded_states, FinalsOf(true, Reduction::kSleepSetsStateCache).second);
}

}  // namespace
}  // namespace cuvtrack::network
