#include "onboard/team_file.h"

#include <bit>
#include <string>

#include <gtest/gtest.h>

namespace cuvtrack::onboard {
namespace {

TeamFile SmallTeam() {
  TeamFile t;
  t.time_step = 1.0;
  t.environment = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  t.b_buffer = 0.05;
  t.comm_range = 6.0;
  t.max_rho = 0.3;
  t.confidence_c = 3.0;
  t.gain = 1.0;
  t.max_speed = 0.2;
  t.robots = {{.arrival_tolerance = 0.01, .goal = std::nullopt}, {.arrival_tolerance = 0.1 / 3.0, .goal = geometry::Vec2(1.0 / 3.0, 2)}};
  phd::PhdParams p;
  p.grid.width = 10;
  p.grid.height = 10;
  p.sensor.bearing_sigma = 0.1 / 7.0;
  t.tracking = p;
  return t;
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::string ErrorOf(const std::string& text) {
  try {
    static_cast<void>(ParseTeamFile(text));
  } catch (const TeamFileError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(TeamFile, RoundTripsEveryValueBitForBit) {
  const TeamFile t = SmallTeam();
  const std::string text = FormatTeamFile(t);
  const TeamFile back = ParseTeamFile(text);
  EXPECT_EQ(FormatTeamFile(back), text);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(back.robots[1].arrival_tolerance), std::bit_cast<std::uint64_t>(0.1 / 3.0));
  ASSERT_TRUE(back.robots[1].goal.has_value());
  EXPECT_EQ(back.robots[1].goal->x(), 1.0 / 3.0);
  ASSERT_TRUE(back.tracking.has_value());
  EXPECT_EQ(back.tracking->sensor.bearing_sigma, 0.1 / 7.0);
  EXPECT_EQ(back.tracking->sensor.detection_table_probability, t.tracking->sensor.detection_table_probability);
  EXPECT_EQ(back.stale_beacon_epochs, kDefaultStaleBeaconEpochs);
}

TEST(TeamFile, ConfiguresEachRobotFromTheSharedValues) {
  const TeamFile t = SmallTeam();
  const TeamModels models = MakeTeamModels(t);
  const robot::RobotConfig c = MakeRobotConfig(t, models, 1);
  EXPECT_EQ(c.id, 1);
  EXPECT_EQ(c.comm_range, 6.0);
  EXPECT_EQ(c.motion.b_buffer, 0.05);
  EXPECT_EQ(c.motion.time_step, 1.0);
  EXPECT_EQ(c.motion.arrival_tolerance, 0.1 / 3.0);
  EXPECT_EQ(c.stale_beacon_epochs, kDefaultStaleBeaconEpochs);
  EXPECT_TRUE(c.degrade_on_deadline);
  EXPECT_EQ(c.phd.get(), models.phd.get());
  EXPECT_THROW(static_cast<void>(MakeRobotConfig(t, models, 2)), std::invalid_argument);
  EXPECT_EQ(MakeTeamRobots(t).size(), 2U);
}

TEST(TeamFile, RefusesMalformedFilesNamingTheField) {
  const std::string good = FormatTeamFile(SmallTeam());
  EXPECT_EQ(ErrorOf(good), "accepted");
  EXPECT_EQ(ErrorOf("{"), ErrorOf("{"));
  EXPECT_NE(ErrorOf("{").find("team file: not valid JSON"), std::string::npos);
  EXPECT_EQ(ErrorOf("[1]"), "team file: not a JSON object");
  EXPECT_EQ(ErrorOf(Replace(good, "\"b_buffer\":0.05", "\"b_buffer\":-1")), "b_buffer: must be >= 0");
  EXPECT_EQ(ErrorOf(Replace(good, "\"b_buffer\":0.05", "\"b_buffer\":\"x\"")), "b_buffer: not a number");
  EXPECT_EQ(ErrorOf(Replace(good, "\"b_buffer\":0.05,", "")), "b_buffer: missing");
  EXPECT_EQ(ErrorOf(Replace(good, "\"b_buffer\":0.05", "\"b_buffer\":0.05,\"bogus\":1")), "bogus: unknown key");
  EXPECT_EQ(ErrorOf(Replace(good, "\"b_buffer\":0.05", "\"b_buffer\":0.05,\"b_buffer\":0.05")), "b_buffer: repeated key");
  EXPECT_EQ(ErrorOf(Replace(good, "\"method\":\"cuv\"", "\"method\":\"voronoi\"")), "method: not \"cuv\" or \"baseline\"");
  EXPECT_EQ(ErrorOf(Replace(good, "\"cuv_team\":1", "\"cuv_team\":2")), "cuv_team: unsupported version");
  EXPECT_EQ(ErrorOf(Replace(good, "\"range\":6.0", "\"range\":0")), "tracking.sensor.range: must be > 0");
  EXPECT_EQ(ErrorOf(Replace(good, "\"stale_beacon_epochs\":2", "\"stale_beacon_epochs\":4294967298")),
            "silence.stale_beacon_epochs: must lie in [0, 1000]");
  EXPECT_EQ(ErrorOf(Replace(good, "\"goal\":null", "\"goal\":[1]")), "robots[0].goal: not a point [x, y]");
  EXPECT_EQ(ErrorOf(Replace(good, "[[0.0,0.0],[10.0,0.0],[10.0,10.0],[0.0,10.0]]", "[[0.0,0.0],[10.0,0.0]]")),
            "environment: not an array of at least 3 points");
}

// A key repeated inside a nested object is bad input too, not only at the top level.
TEST(TeamFile, RefusesARepeatedKeyInsideAnObject) {
  const std::string good = FormatTeamFile(SmallTeam());
  EXPECT_EQ(ErrorOf(Replace(good, "\"gain\":1.0", "\"gain\":1.0,\"gain\":2.0")), "gain: repeated key");
  EXPECT_EQ(ErrorOf(Replace(good, "\"retransmit\":", "\"retransmit\":true,\"retransmit\":")), "retransmit: repeated key");
}

}  // namespace
}  // namespace cuvtrack::onboard
