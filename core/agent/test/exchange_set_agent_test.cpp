#include "core/agent/exchange_set_agent.h"

#include <gtest/gtest.h>

#include "core/agent/test/agent_test_util.h"

namespace cuvtrack::agent {
namespace {

using geometry::Polygon;
using geometry::Vec2;
using messages::Kind;

Polygon Square(double x0, double y0, double side) {
  return {Vec2(x0, y0), Vec2(x0 + side, y0), Vec2(x0 + side, y0 + side), Vec2(x0, y0 + side)};
}

// A row of unit cells 0..4 along x, each overlapping its neighbours (cells [k, k+1.1]).
std::vector<std::unique_ptr<Agent>> Row(ExgVariant variant, const Polygon& region_of_0) {
  std::vector<std::unique_ptr<Agent>> agents;
  for (int k = 0; k < 5; ++k) {
    ExchangeSetConfig config;
    config.id = k;
    config.cell = {Vec2(k, 0), Vec2(k + 1.1, 0), Vec2(k + 1.1, 1), Vec2(k, 1)};
    if (k > 0) config.neighbors.push_back(k - 1);
    if (k < 4) config.neighbors.push_back(k + 1);
    config.variant = variant;
    if (k == 0) config.region = region_of_0;
    agents.push_back(std::make_unique<ExchangeSetAgent>(config));
  }
  return agents;
}

const ExchangeSetAgent& As(const std::unique_ptr<Agent>& a) { return dynamic_cast<const ExchangeSetAgent&>(*a); }

TEST(ExchangeSetAgentTest, ExactWalkFindsTheCellsMeetingS) {
  auto agents = Row(ExgVariant::kExact, Square(0.2, 0.2, 1.5));  // S spans x ∈ [0.2, 1.7]
  testing::RunFifo(agents);
  ASSERT_TRUE(As(agents[0]).result().has_value());
  EXPECT_EQ(*As(agents[0]).result(), (std::vector<std::int32_t>{0, 1}));
  for (const auto& a : agents) {
    EXPECT_TRUE(a->finished());
    EXPECT_TRUE(a->waiting_for().empty());
  }
}

TEST(ExchangeSetAgentTest, PaperRecursionWithCiGathersTooMuch) {
  // Alg. 3 line 8 recurses with C_1 = [1, 2.1] instead of S: robot 2 meets C_1, then 3 meets
  // C_2, and so on down the row, although only 0 and 1 meet S.
  auto agents = Row(ExgVariant::kPaper, Square(0.2, 0.2, 1.5));
  testing::RunFifo(agents);
  EXPECT_EQ(*As(agents[0]).result(), (std::vector<std::int32_t>{0, 1, 2, 3, 4}));
}

TEST(ExchangeSetAgentTest, WaitsForTheReturnOfTheVisitedNeighbour) {
  ExchangeSetConfig config;
  config.id = 0;
  config.cell = Square(0, 0, 1);
  config.neighbors = {1, 2};
  config.region = Square(0, 0, 2);
  ExchangeSetAgent agent(config);
  EXPECT_FALSE(agent.finished());
  const Outbox first = agent.OnStart();
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0].kind, Kind::kExgVisit);
  EXPECT_EQ(first[0].to, 1);
  EXPECT_EQ(first[0].ids, (std::vector<std::int32_t>{0}));
  EXPECT_EQ(agent.waiting_for(), (std::vector<Wait>{{1, Kind::kExgReturn}}));
  // A stale return from robot 2 is ignored.
  EXPECT_TRUE(agent.OnMessage(MakeMessage(Kind::kExgReturn, 2, 0, 0, {0, 2})).empty());
  const Outbox second = agent.OnMessage(MakeMessage(Kind::kExgReturn, 1, 0, 0, {0, 1, 2}));
  EXPECT_TRUE(second.empty());  // 2 is already in the set: nothing left to visit
  EXPECT_TRUE(agent.finished());
  EXPECT_EQ(*agent.result(), (std::vector<std::int32_t>{0, 1, 2}));
  EXPECT_THROW((void)agent.OnMessage(MakeMessage(Kind::kExgReturn, 1, 5, 0)), std::invalid_argument);
}

TEST(ExchangeSetAgentTest, CloneAndStateEncodingAgree) {
  ExchangeSetConfig config;
  config.id = 3;
  config.cell = Square(0, 0, 1);
  config.neighbors = {1};
  config.region = Square(0, 0, 1);
  ExchangeSetAgent agent(config);
  (void)agent.OnStart();
  const auto copy = agent.Clone();
  std::string a;
  std::string b;
  agent.AppendState(&a);
  copy->AppendState(&b);
  EXPECT_EQ(a, b);
  (void)agent.OnMessage(MakeMessage(Kind::kExgReturn, 1, 3, 3, {1, 3}));
  std::string c;
  agent.AppendState(&c);
  EXPECT_NE(a, c);
  EXPECT_THROW(ExchangeSetAgent(ExchangeSetConfig{.id = 1, .cell = {}, .neighbors = {1}, .region = {}, .variant = {}}),
               std::invalid_argument);
}

}  // namespace
}  // namespace cuvtrack::agent
