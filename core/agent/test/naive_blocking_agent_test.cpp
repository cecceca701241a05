#include "core/agent/naive_blocking_agent.h"

#include <gtest/gtest.h>

#include "core/agent/test/agent_test_util.h"

namespace cuvtrack::agent {
namespace {

using messages::Kind;

TEST(NaiveBlockingAgentTest, TwoRobotsCallingEachOtherDeadlock) {
  std::vector<std::unique_ptr<Agent>> agents;
  agents.push_back(std::make_unique<NaiveBlockingAgent>(NaiveBlockingConfig{.id = 0, .targets = {1}}));
  agents.push_back(std::make_unique<NaiveBlockingAgent>(NaiveBlockingConfig{.id = 1, .targets = {0}}));
  testing::RunFifo(agents);  // both start (and call) before any request is delivered
  EXPECT_EQ(agents[0]->waiting_for(), (std::vector<Wait>{{1, Kind::kReply}}));
  EXPECT_EQ(agents[1]->waiting_for(), (std::vector<Wait>{{0, Kind::kReply}}));
  EXPECT_FALSE(agents[0]->finished());
}

TEST(NaiveBlockingAgentTest, ServesAtOnceWhenNotBlocked) {
  NaiveBlockingAgent agent(NaiveBlockingConfig{.id = 3, .targets = {1, 3}});
  EXPECT_EQ(agent.targets(), (std::vector<std::int32_t>{1}));
  const Outbox before = agent.OnMessage(MakeMessage(Kind::kRequest, 1, 3, 1));
  ASSERT_EQ(before.size(), 1u);
  EXPECT_EQ(before[0].kind, Kind::kReply);
  const Outbox call = agent.OnStart();
  ASSERT_EQ(call.size(), 1u);
  EXPECT_EQ(call[0].to, 1);
  EXPECT_TRUE(agent.OnMessage(MakeMessage(Kind::kRequest, 2, 3, 2)).empty());  // queued
  const Outbox after = agent.OnMessage(MakeMessage(Kind::kReply, 1, 3, 1, {1}));
  ASSERT_EQ(after.size(), 1u);
  EXPECT_EQ(after[0].to, 2);
  EXPECT_TRUE(agent.finished());
  EXPECT_EQ(agent.received(), (std::vector<std::int32_t>{1}));
}

}  // namespace
}  // namespace cuvtrack::agent
