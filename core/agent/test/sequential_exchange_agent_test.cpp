#include "core/agent/sequential_exchange_agent.h"

#include <gtest/gtest.h>

#include <string>

#include "core/agent/naive_blocking_agent.h"
#include "core/agent/test/agent_test_util.h"

namespace cuvtrack::agent {
namespace {

using messages::Kind;

std::vector<std::unique_ptr<Agent>> Team(SequentialVariant variant, const std::vector<std::vector<std::int32_t>>& sets) {
  std::vector<std::unique_ptr<Agent>> agents;
  for (std::size_t k = 0; k < sets.size(); ++k) {
    agents.push_back(std::make_unique<SequentialExchangeAgent>(
        SequentialConfig{.id = static_cast<int>(k), .exchange_set = sets[k], .variant = variant}));
  }
  return agents;
}

const SequentialExchangeAgent& As(const std::unique_ptr<Agent>& a) {
  return dynamic_cast<const SequentialExchangeAgent&>(*a);
}

TEST(SequentialExchangeAgentTest, SymmetricSetsCompleteUnderBothVariants) {
  for (const SequentialVariant variant : {SequentialVariant::kPaper, SequentialVariant::kFixed}) {
    auto agents = Team(variant, {{0, 1, 2}, {0, 1, 2}, {0, 1, 2}});
    testing::RunFifo(agents);
    for (const auto& a : agents) {
      EXPECT_TRUE(a->finished()) << "robot " << a->id();
      EXPECT_EQ(As(a).received().size(), 2u);
    }
  }
}

TEST(SequentialExchangeAgentTest, PaperWaitsForARequestThatNeverComes) {
  // 0 ∈ E_1 but 1 ∉ E_0: robot 1 waits at line 8 for robot 0's request forever.
  auto agents = Team(SequentialVariant::kPaper, {{0}, {0, 1}});
  testing::RunFifo(agents);
  EXPECT_TRUE(agents[0]->finished());
  EXPECT_FALSE(agents[1]->finished());
  EXPECT_EQ(agents[1]->waiting_for(), (std::vector<Wait>{{0, Kind::kRequest}}));
}

TEST(SequentialExchangeAgentTest, FixedCompletesWithAsymmetricSets) {
  auto agents = Team(SequentialVariant::kFixed, {{0}, {0, 1}, {1, 2}, {0, 1, 2, 3}});
  testing::RunFifo(agents);
  for (const auto& a : agents) {
    EXPECT_TRUE(a->finished()) << "robot " << a->id();
    EXPECT_TRUE(a->waiting_for().empty());
    std::vector<std::int32_t> others = As(a).exchange_set();
    ids::Erase(&others, a->id());
    EXPECT_EQ(As(a).received(), others);
  }
}

// AssignFrom makes an agent the state-for-state copy that Clone gives, keeping its own
// buffers, and refuses (changing nothing) an agent of another type.
TEST(SequentialExchangeAgentTest, AssignFromCopiesTheWholeStateOfTheSameType) {
  auto agents = Team(SequentialVariant::kFixed, {{0, 1, 2}, {0, 1, 2}, {0, 1, 2}});
  testing::RunFifo(agents);
  SequentialExchangeAgent reused(SequentialConfig{.id = 7, .exchange_set = {3, 7}, .variant = SequentialVariant::kPaper});
  (void)reused.OnStart();
  for (const auto& a : agents) {
    ASSERT_TRUE(reused.AssignFrom(*a));
    std::string got;
    std::string want;
    reused.AppendState(&got);
    a->Clone()->AppendState(&want);
    EXPECT_EQ(got, want) << "robot " << a->id();
    EXPECT_EQ(reused.id(), a->id());
    EXPECT_EQ(reused.received(), As(a).received());
  }
  std::string before;
  reused.AppendState(&before);
  NaiveBlockingAgent other(NaiveBlockingConfig{.id = 1, .targets = {0}});
  EXPECT_FALSE(reused.AssignFrom(other));
  EXPECT_FALSE(other.AssignFrom(reused));  // agents without AssignFrom are cloned instead
  std::string after;
  reused.AppendState(&after);
  EXPECT_EQ(before, after);
}

TEST(SequentialExchangeAgentTest, FixedAsksForTheTurnAndAnswersRequestsAtOnce) {
  SequentialExchangeAgent agent(SequentialConfig{.id = 2, .exchange_set = {0, 2}, .variant = SequentialVariant::kFixed});
  const Outbox start = agent.OnStart();
  ASSERT_EQ(start.size(), 1u);
  EXPECT_EQ(start[0].kind, Kind::kTurnQuery);
  EXPECT_EQ(start[0].to, 0);
  EXPECT_EQ(agent.waiting_for(), (std::vector<Wait>{{0, Kind::kTurnDone}}));
  const Outbox served = agent.OnMessage(MakeMessage(Kind::kRequest, 7, 2, 7));
  ASSERT_EQ(served.size(), 1u);
  EXPECT_EQ(served[0].kind, Kind::kReply);
  EXPECT_EQ(served[0].ids, (std::vector<std::int32_t>{2}));
  // A query before our turn is over is answered when it ends.
  EXPECT_TRUE(agent.OnMessage(MakeMessage(Kind::kTurnQuery, 5, 2, 5)).empty());
  const Outbox turn = agent.OnMessage(MakeMessage(Kind::kTurnDone, 0, 2, 0));
  ASSERT_EQ(turn.size(), 1u);
  EXPECT_EQ(turn[0].kind, Kind::kRequest);
  const Outbox end = agent.OnMessage(MakeMessage(Kind::kReply, 0, 2, 0, {0}));
  ASSERT_EQ(end.size(), 1u);
  EXPECT_EQ(end[0].kind, Kind::kTurnDone);
  EXPECT_EQ(end[0].to, 5);
  EXPECT_TRUE(agent.finished());
}

}  // namespace
}  // namespace cuvtrack::agent
