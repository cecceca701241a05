#include "harness/network/scenario.h"

#include <random>

#include <gtest/gtest.h>

#include "core/phd/random.h"
#include "harness/network/draws.h"

namespace cuvtrack::network {
namespace {

const char* kValid = R"({"environment": [[0,0],[10,0],[10,10],[0,10]],
  "robots": [{"id": 0, "position": [2,3], "rho": 0.3, "sensor_range": 2},
             {"id": 1, "position": [7,3], "rho": 0.2, "sensor_range": 4}],
  "protocol": "sequential", "region": "sensor"})";

std::string ErrorOf(const std::string& text) {
  try {
    (void)ParseScenario(text);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "accepted";
}

std::string With(const std::string& from, const std::string& to) {
  std::string text = kValid;
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(ScenarioTest, ParsesAValidScenario) {
  const Scenario s = ParseScenario(kValid);
  ASSERT_EQ(s.robots.size(), 2u);
  EXPECT_EQ(s.protocol, Protocol::kSequential);
  EXPECT_EQ(s.region, RegionKind::kSensor);
  EXPECT_EQ(s.robots[1].sensor_range, 4.0);
  EXPECT_EQ(s.properties, (std::vector<std::string>{"deadlock_free", "exchange_complete"}));
  EXPECT_EQ(ProtocolName(s.protocol), "sequential");
}

TEST(ScenarioTest, ErrorsNameTheField) {
  EXPECT_EQ(ErrorOf("{").rfind("invalid JSON: ", 0), 0u);
  EXPECT_EQ(ErrorOf("[1]"), "the scenario is not a JSON object");
  EXPECT_EQ(ErrorOf(With("\"protocol\": \"sequential\"", "\"protocol\": \"gossip\"")).substr(0, 130),
            "protocol: unknown value \"gossip\" (expected one of find_exchange_set, find_exchange_set_paper, "
            "find_exchange_set_paper_fixed_region");
  EXPECT_EQ(ErrorOf(With("\"rho\": 0.2", "\"rho\": -1")), "robots[1].rho: must be >= 0");
  EXPECT_EQ(ErrorOf(With("\"rho\": 0.2", "\"rho\": 0.2, \"color\": 1")), "robots[1].color: unknown key");
  EXPECT_EQ(ErrorOf(With(", \"sensor_range\": 4", "")), "robots[1].sensor_range: missing (required with region \"sensor\")");
  EXPECT_EQ(ErrorOf(With("\"region\": \"sensor\"", "\"region\": \"sensor\", \"region\": \"cuv\"")), "region: duplicate key");
  EXPECT_EQ(ErrorOf(With("\"region\": \"sensor\"", "\"region\": \"expanded\"")), "expansion: missing (required with region \"expanded\")");
  EXPECT_EQ(ErrorOf(With("[7,3]", "[2,3]")).substr(0, 7), "robots:");
  EXPECT_EQ(ErrorOf(With("\"region\": \"sensor\"", "\"region\": \"sensor\", \"properties\": [\"exchange_set_exact\"]")),
            "properties[0]: \"exchange_set_exact\" does not apply to protocol sequential (expected exchange_complete or "
            "deadlock_free)");
  EXPECT_EQ(ErrorOf(With("\"region\": \"sensor\"", "\"region\": \"sensor\", \"exchange_sets\": [{\"id\": 0, \"set\": [5]}]")),
            "exchange_sets[0].set[0]: no robot 5");
}

// A key repeated inside a nested object is refused as at the top level, named by its path.
TEST(ScenarioTest, ADuplicateKeyInsideAnObjectIsNamedByItsPath) {
  EXPECT_EQ(ErrorOf(With("\"rho\": 0.2", "\"rho\": 0.2, \"rho\": 0.3")), "robots[1].rho: duplicate key");
  EXPECT_EQ(ErrorOf(With("\"rho\": 0.2", "\"rho\": 0.2, \"sensor_range\": 4")), "robots[1].sensor_range: duplicate key");
}

TEST(ScenarioTest, NumberOverflowIsBadInputNotACrash) {
  // Found by fuzz_scenario_parse: nlohmann throws out_of_range for literals beyond a double.
  EXPECT_THROW((void)ParseScenario("[1e400]"), ScenarioError);
}

TEST(ScenarioTest, GeneratorIsDeterministic) {
  const std::string text = R"({"environment": [[0,0],[10,0],[10,10],[0,10]],
    "generator": {"count": 8, "seed": 3, "rho": [0.1, 0.3], "sensor_range": [1, 2]},
    "protocol": "find_exchange_set"})";
  const Scenario a = ParseScenario(text);
  const Scenario b = ParseScenario(text);
  ASSERT_EQ(a.robots.size(), 8u);
  for (std::size_t k = 0; k < 8; ++k) {
    EXPECT_EQ(a.robots[k].position, b.robots[k].position);
    EXPECT_EQ(a.robots[k].id, static_cast<int>(k));
    EXPECT_GE(a.robots[k].rho, 0.1);
  }
}

// The first robot of a generated team comes from the first draws of the generator's stream,
// in the documented order (x, y, ρ, sensor range), on every compiler.
TEST(ScenarioTest, GeneratorDrawsInADefinedOrder) {
  const Scenario s = ParseScenario(R"({"environment": [[0,0],[10,0],[10,10],[0,10]],
    "generator": {"count": 2, "seed": 5, "rho": [0.1, 0.3], "sensor_range": [1, 2]},
    "protocol": "find_exchange_set"})");
  std::mt19937_64 rng(Mix64(5));
  const geometry::Vec2 position = phd::UniformInBox(rng, geometry::Vec2(0, 0), geometry::Vec2(10, 10));
  const double rho = phd::UniformReal(rng, 0.1, 0.3);
  const double sensor_range = phd::UniformReal(rng, 1.0, 2.0);
  ASSERT_EQ(s.robots.size(), 2u);
  EXPECT_EQ(s.robots[0].position, position);
  EXPECT_EQ(s.robots[0].rho, rho);
  EXPECT_EQ(s.robots[0].sensor_range, sensor_range);
}

TEST(ScenarioTest, ShippedScenariosParse) {
  for (const char* name : {"deadlock_naive.json", "deadlock_sequential.json", "exchange_set.json"}) {
    EXPECT_NO_THROW((void)ReadScenario(std::string(CUV_SCENARIOS_DIR) + "/" + name)) << name;
  }
  EXPECT_THROW((void)ReadScenario("/nonexistent.json"), ScenarioError);
}

}  // namespace
}  // namespace cuvtrack::network
