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
  // Nobody answered: Δt / kTimerRoundsPerEpoch after the tick the beacon timer ends beacon
  // collection, and the robot, which expects nobody in epoch 0, sends its cell to nobody.
  EXPECT_TRUE(bridge.OnTimer(2.05).radio.empty()) << "the beacon timer is not due yet";
  const BridgeOutput collected = bridge.OnTimer(2.1);
  ASSERT_EQ(collected.radio.size(), 1u);
  EXPECT_EQ(messages::Decode(collected.radio[0]).message->kind, messages::Kind::kCell);
  EXPECT_NE(bridge.Counters().find("timer_rounds 0"), std::string::npos) << "the beacon timer is no retransmission round";
  const BridgeOutput next = bridge.OnTimer(3.0);
  EXPECT_NE(bridge.Counters().find("skipped_ticks 1"), std::string::npos) << bridge.Counters();
  ASSERT_FALSE(next.radio.empty());
  EXPECT_EQ(messages::Decode(next.radio[0]).message->session, 1) << "epoch 0 finished: epoch 1 ticks on the clock";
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
