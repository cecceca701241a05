#include "turtlebot3/robot_bridge.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/messages/message.h"

namespace cuvtrack::tb3 {
namespace {

const std::string kScenario = std::string(CUVTRACK_SOURCE_DIR) + "/scenarios/hardware_4x4.json";
constexpr std::array<double, 4> kFacingX = {0.0, 0.0, 0.0, 1.0};
constexpr std::array<double, 4> kCovariance = {0.001, 0.0, 0.0, 0.001};

// The tick waits for a multiple of Δt, a valid pose and the end of the last epoch; then it
// broadcasts the beacon with q̂ and ρ from the pose. Bad poses and bytes are counted.
TEST(RobotBridge, TicksOnTheClockOnlyWithAPoseAndAFinishedEpoch) {
  RobotBridge bridge(kScenario, 0, "lds01", "");
  EXPECT_EQ(bridge.team_size(), 4);
  EXPECT_TRUE(bridge.OnTimer(0.5).radio.empty());  // sets the phase
  EXPECT_TRUE(bridge.OnTimer(1.0).radio.empty());  // due, but no pose yet: skipped
  EXPECT_FALSE(bridge.OnPose(1.0, NAN, 1.0, kFacingX, kCovariance));
  EXPECT_FALSE(bridge.OnPose(1.0, 1.0, 1.0, kFacingX, {0.001, 0.0, 0.0, -1.0}));
  EXPECT_NE(bridge.Counters().find("bad_poses 2"), std::string::npos) << bridge.Counters();
  EXPECT_NE(bridge.Counters().find("skipped_ticks 1"), std::string::npos) << bridge.Counters();
  ASSERT_TRUE(bridge.OnPose(2.0, 1.0, 1.0, kFacingX, kCovariance));
  const BridgeOutput out = bridge.OnTimer(2.0);
  ASSERT_EQ(out.radio.size(), 1u);
  const messages::DecodeResult beacon = messages::Decode(out.radio[0]);
  ASSERT_TRUE(beacon);
  EXPECT_EQ(beacon.message->kind, messages::Kind::kBeacon);
  EXPECT_EQ(beacon.message->session, 0);
  EXPECT_EQ(beacon.message->values[0], 1.0);
  EXPECT_EQ(beacon.message->values[1], 1.0);
  EXPECT_DOUBLE_EQ(beacon.message->values[2], 3.0 * std::sqrt(0.001));  // ρ = c σ, c = 3
  // Epoch 0 is unfinished (no peer answered): the next due tick is skipped, and the stalled
  // epoch pulls the beacons it waits for, one pull per peer, once per timer round.
  const BridgeOutput stalled = bridge.OnTimer(3.0);
  EXPECT_NE(bridge.Counters().find("skipped_ticks 2"), std::string::npos);
  ASSERT_EQ(stalled.radio.size(), 3u);
  for (const auto& bytes : stalled.radio) {
    const messages::DecodeResult pull = messages::Decode(bytes);
    ASSERT_TRUE(pull);
    EXPECT_EQ(pull.message->kind, messages::Kind::kPull);
    EXPECT_EQ(pull.message->session, 0);
  }
  // Round k is due k Δt / kTimerRoundsPerEpoch after the tick (2.0 s), one round per call: the
  // overdue rounds 2 … 9 follow, and then the epoch has no round left.
  for (int round = 2; round < kTimerRoundsPerEpoch; ++round) EXPECT_EQ(bridge.OnTimer(3.0 + 0.01 * round).radio.size(), 3u) << round;
  EXPECT_TRUE(bridge.OnTimer(3.5).radio.empty());
  EXPECT_NE(bridge.Counters().find("timer_rounds 9 pulls 27"), std::string::npos) << bridge.Counters();
  const BridgeOutput bad = bridge.OnRadio({0x43, 0x55});
  EXPECT_TRUE(bad.decode_error);
  EXPECT_EQ(bridge.decode_errors(), 1);
}

TEST(RobotBridge, RejectsBadConfiguration) {
  EXPECT_THROW(RobotBridge(kScenario, 4, "lds01", ""), std::invalid_argument);
  EXPECT_THROW(RobotBridge(kScenario, 0, "lds03", ""), std::invalid_argument);
  EXPECT_ANY_THROW(RobotBridge("/nonexistent.json", 0, "lds01", ""));
}

}  // namespace
}  // namespace cuvtrack::tb3
