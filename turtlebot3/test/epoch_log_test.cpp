#include "turtlebot3/epoch_log.h"

#include <cmath>

#include <gtest/gtest.h>

namespace cuvtrack::tb3 {
namespace {

TEST(EpochLog, RobotRecordsRoundTripBitwise) {
  EpochRecord r;
  r.robot = 3;
  r.epoch = 17;
  r.tick_time = 18.0;
  r.pose_stamp = 18.0;
  r.scan_stamp = -1.0;
  r.estimate = geometry::Vec2(0.1 + 0.2, 1.0 / 3.0);
  r.rho = 0.099;
  r.certified = false;
  r.scan = {{1.25, -0.0}, {std::nextafter(2.0, 3.0), 3.1}};
  r.ids = {4, 8, 1599};
  r.weights = {1e-300, 0.25, 5e-324};
  const std::string line = FormatEpochRecord(r);
  const std::optional<EpochRecord> back = ParseEpochRecord(line);
  ASSERT_TRUE(back) << line;
  EXPECT_EQ(*back, r);
  EXPECT_TRUE(std::signbit(back->scan[0].bearing));
  EXPECT_FALSE(ParseWorldRecord(line));
}

TEST(EpochLog, WorldRecordsRoundTrip) {
  const WorldRecord w{5, 6.0, {{0.5, 0.25}, {3.0, 1.0 / 7.0}}, {{2.0, 2.0}}};
  const std::optional<WorldRecord> back = ParseWorldRecord(FormatWorldRecord(w));
  ASSERT_TRUE(back);
  EXPECT_EQ(*back, w);
}

TEST(EpochLog, MalformedLinesAreRejected) {
  const std::string good = FormatEpochRecord(EpochRecord{});
  EXPECT_TRUE(ParseEpochRecord(good));
  EXPECT_FALSE(ParseEpochRecord(good + " 7"));
  EXPECT_FALSE(ParseEpochRecord(good.substr(0, good.size() - 3)));
  EXPECT_FALSE(ParseEpochRecord("robot x"));
  EXPECT_FALSE(ParseEpochRecord(""));
  EXPECT_FALSE(ParseWorldRecord("world 1 time 0x1p+0 robots 2 0x1p+0"));
  EXPECT_FALSE(ParseWorldRecord("world 1 time 0x1p+0 robots -1 targets 0"));
}

}  // namespace
}  // namespace cuvtrack::tb3
