/// @file
/// PHD scenarios for `cuv explore`: parsing of the "phd" protocols and options, and the shipped
/// scenarios/phd_identity.json passing its properties.

#include <gtest/gtest.h>

#include "harness/network/explorer.h"
#include "harness/network/protocol_model.h"
#include "harness/network/scenario.h"

namespace cuvtrack::properties {
namespace {

constexpr const char* kMinimal = R"({
  "environment": [[0, 0], [8, 0], [8, 6], [0, 6]],
  "robots": [{"id": 0, "position": [2, 3], "rho": 0.3}, {"id": 1, "position": [6, 3], "rho": 0.2}],
  "protocol": "phd", "phd": {"epochs": 1, "targets": 2, "seed": 3, "sensor_range": 2.0}})";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  text.replace(text.find(from), from.size(), to);
  return text;
}

TEST(PhdScenario, ParsesOptionsAndDefaultsTheProperties) {
  const network::Scenario s = network::ParseScenario(kMinimal);
  EXPECT_EQ(s.protocol, network::Protocol::kPhd);
  ASSERT_TRUE(s.phd.has_value());
  EXPECT_EQ(s.phd->epochs, 1);
  EXPECT_EQ(s.phd->targets, 2);
  EXPECT_EQ(s.phd->sensor_range, 2.0);
  EXPECT_EQ(s.properties, (std::vector<std::string>{"deadlock_free", "no_double_counting", "particles_conserved",
                                                    "phd_matches_centralized"}));
  const network::PhdScenario phd = network::ToPhdScenario(s);
  EXPECT_EQ(phd.team.size(), 2u);
  EXPECT_EQ(phd.params.grid.width, 8.0);
  EXPECT_EQ(phd.params.grid.height, 6.0);
  EXPECT_EQ(phd.team[0][1].position, geometry::Vec2(6, 3));
}

TEST(PhdScenario, RejectsBadInputNamingTheField) {
  const auto error = [](const std::string& text) {
    try {
      (void)network::ParseScenario(text);
    } catch (const network::ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(error(Replace(kMinimal, "\"epochs\": 1", "\"epochs\": 0")), "phd.epochs: must be in [1, 100]");
  EXPECT_EQ(error(Replace(kMinimal, "\"seed\": 3", "\"speed\": 3")), "phd.speed: unknown key");
  EXPECT_EQ(error(Replace(kMinimal, "[8, 6]", "[8, 6.5]")), "environment: must be an axis-aligned rectangle for the PHD protocols");
  EXPECT_EQ(error(Replace(kMinimal, "\"sensor_range\": 2.0", "\"resolution\": 0.75")), "phd.resolution: must divide the environment's sides");
  EXPECT_EQ(error(Replace(kMinimal, "\"protocol\": \"phd\"", "\"protocol\": \"sequential\"")), "phd: only allowed with a phd protocol");
  EXPECT_EQ(error(Replace(kMinimal, "\"sensor_range\": 2.0", "\"resolution\": 0.01")),
            "phd.resolution: the grid must have at most 250000 particles");
  EXPECT_EQ(error(Replace(kMinimal, "\"sensor_range\": 2.0", "\"clutter_rate\": 1e9")), "phd.clutter_rate: must be in [0, 1000]");
  EXPECT_EQ(error(Replace(kMinimal, "\"sensor_range\": 2.0", "\"target_motion\": \"fly\"")).substr(0, 34),
            "phd.target_motion: unknown value \"");
  EXPECT_NE(error(Replace(kMinimal, "\"phd\": {", "\"properties\": [\"exchange_complete\"], \"phd\": {")).find("does not apply"),
            std::string::npos);
}

TEST(PhdScenario, ShippedIdentityScenarioPassesRandomSchedules) {
  const network::Scenario s = network::ReadScenario(std::string(CUV_SCENARIOS_DIR) + "/phd_identity.json");
  const network::Model model = network::BuildModel(s);
  network::ExploreOptions options;
  options.strategy = network::Strategy::kRandom;
  options.schedules = 50;
  const network::ExploreResult result = network::Explore(model, options);
  EXPECT_TRUE(result.violations.empty());
  EXPECT_TRUE(result.deadlocks.empty());
  EXPECT_EQ(result.schedules_run, 50u);
}

// Same seed ⇒ byte-identical trace and final state (docs/design.md §5).
TEST(PhdScenario, SameSeedGivesTheSameTraceAndState) {
  const network::Model model = network::BuildModel(network::ReadScenario(std::string(CUV_SCENARIOS_DIR) + "/phd_identity.json"));
  const auto run = [&model](std::uint64_t seed) {
    network::RandomPolicy policy(seed);
    network::World world = model.initial;
    std::vector<network::TraceEntry> trace;
    std::vector<network::ChannelKey> enabled;
    while (!world.Quiescent()) {
      world.Enabled(&enabled);
      trace.push_back(world.Apply(network::Step{policy.Choose(world, enabled), network::Action::kDeliver}));
    }
    std::string state;
    world.AppendState(&state);
    return std::make_pair(network::TraceHash(trace), state);
  };
  EXPECT_EQ(run(9), run(9));
  EXPECT_NE(run(9).first, run(10).first);
}

/// 50 random schedules of the identity scenario under Alg. 4/5 without a barrier.
network::ExploreResult ExplorePaperNoBarrier(bool shrink) {
  network::Scenario s = network::ReadScenario(std::string(CUV_SCENARIOS_DIR) + "/phd_identity.json");
  s.protocol = network::Protocol::kPhdPaperNoBarrier;
  network::ExploreOptions options;
  options.strategy = network::Strategy::kRandom;
  options.schedules = 50;
  options.shrink = shrink;
  return network::Explore(network::BuildModel(s), options);
}

TEST(PhdScenario, PaperProtocolsFailOnTheIdentityScenario) {
  EXPECT_FALSE(ExplorePaperNoBarrier(/*shrink=*/false).violations.empty());
}

// A report is filed under the property its (shrunk) run's detail describes: the paper's
// protocols break several properties at once, and a shrunk run may show another one first (a
// report once said particles_conserved over a detail about double counting).
TEST(PhdScenario, EveryReportIsFiledUnderThePropertyItsDetailDescribes) {
  const network::ExploreResult result = ExplorePaperNoBarrier(/*shrink=*/true);
  ASSERT_FALSE(result.violations.empty());
  for (const network::Report& report : result.violations) {
    ASSERT_FALSE(report.run.violations.empty()) << report.detail;
    EXPECT_EQ(report.property, report.run.violations.front().property) << report.detail;
    EXPECT_EQ(report.detail.rfind(report.property + ": ", 0), 0u) << report.property << " / " << report.detail;
  }
}

}  // namespace
}  // namespace cuvtrack::properties
