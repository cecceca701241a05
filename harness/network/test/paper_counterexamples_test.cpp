/// @file
/// Counterexamples to the paper's communication algorithms, kept as regression tests with
/// explicit numbers (docs/findings.md). Environment: the 10 m square.

#include <gtest/gtest.h>

#include "core/agent/exchange_set_agent.h"
#include "harness/network/explorer.h"
#include "harness/network/protocol_model.h"
#include "harness/network/test/test_models.h"

namespace cuvtrack::network {
namespace {

struct Robot {
  double x, y, rho, sensor_range;
};

Scenario Team(const std::string& protocol, const std::string& region, const std::vector<Robot>& robots) {
  nlohmann::json doc;
  doc["environment"] = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  doc["protocol"] = protocol;
  doc["region"] = region;
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t k = 0; k < robots.size(); ++k) {
    list.push_back({{"id", k}, {"position", {robots[k].x, robots[k].y}}, {"rho", robots[k].rho}, {"sensor_range", robots[k].sensor_range}});
  }
  doc["robots"] = list;
  return ParseScenarioJson(doc);
}

// Every robot's FindExgSet result after one run (the result does not depend on the schedule).
std::vector<std::vector<std::int32_t>> Results(const Scenario& scenario) {
  const Model model = BuildModel(scenario);
  FirstEnabledPolicy first;
  World world = model.initial;
  while (!world.Quiescent()) (void)world.Apply(Step{world.Enabled().front(), Action::kDeliver});
  std::vector<std::vector<std::int32_t>> results;
  for (const auto& a : world.agents()) results.push_back(*dynamic_cast<const agent::ExchangeSetAgent&>(*a).result());
  return results;
}

// Thm. 1 is false even for S = C_r: robot 2's CUV cell meets C_0, but robot 2 is a Voronoi
// neighbour only of robot 4, whose cell misses C_0, so a walk over Voronoi neighbours
// meeting S never reaches it. Alg. 3 as printed (line 8 recursing with C_i) also adds robot 4,
// whose cell meets C_3 but not C_0.
const std::vector<Robot> kThm1Cuv = {{1.75, 2.25, 1.5, 0}, {4.75, 3.5, 1.1, 0}, {8.25, 8, 0.65, 0}, {5.75, 6, 0.1, 0}, {7, 7, 0.05, 0}};

TEST(PaperCounterexamples, Theorem1MissesARobotForSEqualsTheCuvCell) {
  const Scenario exact = Team("find_exchange_set", "cuv", kThm1Cuv);
  const ProtocolSetup setup = ComputeSetup(exact);
  ASSERT_EQ(setup.exchange_sets[0], (std::vector<std::int32_t>{0, 1, 2, 3}));  // brute force
  EXPECT_EQ(setup.team.voronoi_neighbors[2], (std::vector<std::int32_t>{4}));
  EXPECT_FALSE(agent::RegionMeetsCell(setup.regions[0], setup.team.cuv[4]));
  EXPECT_EQ(Results(exact)[0], (std::vector<std::int32_t>{0, 1, 2, 3}));
  EXPECT_EQ(Results(Team("find_exchange_set_paper_fixed_region", "cuv", kThm1Cuv))[0], (std::vector<std::int32_t>{0, 1, 3}));
  EXPECT_EQ(Results(Team("find_exchange_set_paper", "cuv", kThm1Cuv))[0], (std::vector<std::int32_t>{0, 1, 2, 3, 4}));
}

// With a sensor disc, three robots suffice: robot 2's large ball (ρ = 1.35) gives it a CUV cell
// that reaches robot 0's disc (radius 2.75), but robot 0's only Voronoi neighbour is robot 1,
// whose cell misses the disc, so the walk stops at once.
const std::vector<Robot> kThm1Sensor = {{8, 1.5, 1.1, 2.75}, {2.25, 6.5, 0.1, 1.75}, {0.75, 7.25, 1.35, 4}};

TEST(PaperCounterexamples, Theorem1MissesARobotWithThreeRobotsAndASensorDisc) {
  const Scenario exact = Team("find_exchange_set", "sensor", kThm1Sensor);
  const ProtocolSetup setup = ComputeSetup(exact);
  ASSERT_EQ(setup.exchange_sets[0], (std::vector<std::int32_t>{0, 2}));
  EXPECT_EQ(setup.team.voronoi_neighbors[0], (std::vector<std::int32_t>{1}));
  EXPECT_EQ(Results(exact)[0], (std::vector<std::int32_t>{0, 2}));
  EXPECT_EQ(Results(Team("find_exchange_set_paper_fixed_region", "sensor", kThm1Sensor))[0], (std::vector<std::int32_t>{0}));
  EXPECT_EQ(Results(Team("find_exchange_set_paper", "sensor", kThm1Sensor))[0], (std::vector<std::int32_t>{0}));
  // The exact protocol agrees with brute force for every robot.
  EXPECT_EQ(Results(exact), setup.exchange_sets);
}

// Alg. 7 line 8 with asymmetric exchange sets: 0 ∈ E_1 but 1 ∉ E_0, so robot 1 waits for a
// request robot 0 never sends. Every schedule deadlocks; the shrunk one is empty (the
// canonical order fails), the run has two steps.
TEST(PaperCounterexamples, Algorithm7WaitsForever) {
  const Model model = BuildModel(testing::LineScenario("sequential_paper", {{0}, {0, 1}}));
  ExploreOptions options;
  options.strategy = Strategy::kExhaustive;
  const ExploreResult result = Explore(model, options);
  EXPECT_TRUE(result.complete);
  ASSERT_EQ(result.deadlocks.size(), 1u);
  const Report& report = result.deadlocks.front();
  EXPECT_TRUE(report.choices.empty());
  EXPECT_EQ(report.run.trace.size(), 2u);
  EXPECT_EQ(report.detail, "deadlock: no cycle; robots 1 wait for robots that will never send (1 waits for request from 0)");
  // The shipped protocol on the same sets: every interleaving completes.
  const ExploreResult fixed = Explore(BuildModel(testing::LineScenario("sequential", {{0}, {0, 1}})), options);
  EXPECT_TRUE(fixed.complete);
  EXPECT_TRUE(fixed.deadlocks.empty());
  EXPECT_TRUE(fixed.violations.empty());
}

// Alg. 7 can also deadlock through a robot holding a request while it waits: E_0 = E_2 =
// {0,1,2}, E_1 = {1,2}. Robot 1 never answers robot 0 (0 ∉ E_1), so robot 0's turn never
// ends and robot 2, whose request 0 holds, waits too.
TEST(PaperCounterexamples, Algorithm7HoldsARequestForever) {
  const Model model = BuildModel(testing::LineScenario("sequential_paper", {{0, 1, 2}, {1, 2}, {0, 1, 2}}));
  ExploreOptions options;
  options.strategy = Strategy::kExhaustive;
  const ExploreResult result = Explore(model, options);
  EXPECT_TRUE(result.complete);
  ASSERT_FALSE(result.deadlocks.empty());
  EXPECT_NE(result.deadlocks.front().detail.find("0 waits for reply from 1"), std::string::npos) << result.deadlocks.front().detail;
}

}  // namespace
}  // namespace cuvtrack::network
