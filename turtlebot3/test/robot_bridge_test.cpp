#include "turtlebot3/robot_bridge.h"

#include <cmath>
#include <fstream>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "core/agent/agent.h"
#include "core/messages/message.h"
#include "core/messages/wire.h"
#include "onboard/team_file.h"
#include "turtlebot3/epoch_log.h"
#include "turtlebot3/marker_detection.h"
#include "turtlebot3/scan_render.h"

namespace cuvtrack::tb3 {
namespace {

// scenarios/hardware_4x4.json's team file, as `cuv team` writes it (setup_test.cpp keeps it so).
const std::string kTeamFile = std::string(CUVTRACK_TB3_TEST_DATA) + "/hardware_4x4_team.json";
constexpr std::array<double, 4> kFacingX = {0.0, 0.0, 0.0, 1.0};
constexpr std::array<double, 4> kCovariance = {0.001, 0.0, 0.0, 0.001};

BridgeSettings Settings(int id = 0) {
  BridgeSettings s;
  s.config = kTeamFile;
  s.id = id;
  return s;
}

bool Has(const RobotBridge& bridge, const std::string& counter) { return bridge.Counters().find(counter) != std::string::npos; }

std::vector<std::uint8_t> BeaconOf(int robot, int epoch, double x, double y) {
  messages::Message m = agent::MakeMessage(messages::Kind::kBeacon, robot, messages::kBroadcastId, epoch);
  m.values = {x, y, 0.1};
  return messages::Encode(m);
}

// Epoch k starts at t₀ + k Δt (t₀ = Δt = 1 s by default); the tick needs a valid, fresh pose
// and broadcasts the beacon with q̂ and ρ from it. Bad and stale poses are counted.
TEST(RobotBridge, TicksOnTheClockWithAFreshPose) {
  const std::unique_ptr<RobotBridge> bridge = MakeRobotBridge(Settings());
  EXPECT_EQ(bridge->team_size(), 4);
  EXPECT_TRUE(bridge->OnTimer(0.5).radio.empty());  // before t₀
  EXPECT_TRUE(bridge->OnTimer(1.0).radio.empty());  // epoch 0, but no pose yet: skipped
  EXPECT_FALSE(bridge->OnPose(1.0, NAN, 1.0, kFacingX, kCovariance));
  EXPECT_FALSE(bridge->OnPose(1.0, 1.0, 1.0, kFacingX, {0.001, 0.0, 0.0, -1.0}));
  EXPECT_TRUE(Has(*bridge, "bad_poses 2")) << bridge->Counters();
  EXPECT_TRUE(Has(*bridge, "skipped_ticks 1")) << bridge->Counters();
  ASSERT_TRUE(bridge->OnPose(1.2, 1.0, 1.0, kFacingX, kCovariance));
  const BridgeOutput out = bridge->OnTimer(1.2);
  ASSERT_EQ(out.radio.size(), 1u);
  const messages::DecodeResult beacon = messages::Decode(out.radio[0]);
  ASSERT_TRUE(beacon);
  EXPECT_EQ(beacon.message->kind, messages::Kind::kBeacon);
  EXPECT_EQ(beacon.message->session, 0);
  EXPECT_EQ(beacon.message->values[0], 1.0);
  EXPECT_DOUBLE_EQ(beacon.message->values[2], 3.0 * std::sqrt(0.001));  // ρ = c σ, c = 3, age 0
  // Nobody answered: Δt / kTimerRoundsPerEpoch after the tick the beacon timer ends beacon
  // collection, and the robot, which expects nobody in epoch 0, sends its cell to nobody.
  EXPECT_TRUE(bridge->OnTimer(1.25).radio.empty()) << "the beacon timer is not due yet";
  const BridgeOutput collected = bridge->OnTimer(1.3);
  ASSERT_EQ(collected.radio.size(), 1u);
  EXPECT_EQ(messages::Decode(collected.radio[0]).message->kind, messages::Kind::kCell);
  EXPECT_TRUE(collected.finished.has_value());
  // Epoch 1 is due at 2 s, but the pose of 1.2 s is older than Δt / 2: no tick.
  EXPECT_TRUE(bridge->OnTimer(2.0).radio.empty());
  EXPECT_TRUE(Has(*bridge, "stale_poses 1")) << bridge->Counters();
  ASSERT_TRUE(bridge->OnPose(2.1, 1.0, 1.0, kFacingX, kCovariance));
  const BridgeOutput next = bridge->OnTimer(2.3);
  ASSERT_FALSE(next.radio.empty());
  const messages::DecodeResult second = messages::Decode(next.radio[0]);
  EXPECT_EQ(second.message->session, 1);
  EXPECT_DOUBLE_EQ(second.message->values[2], 3.0 * std::sqrt(0.001) + 0.1 * 0.2) << "ρ grows by v_max · age";
  const BridgeOutput bad = bridge->OnRadio({0x43, 0x55});
  EXPECT_TRUE(bad.decode_error);
  EXPECT_EQ(bridge->decode_errors(), 1);
}

// A peer heard in epoch 0 that falls silent: epoch 1 waits for its beacon, pulls it on the
// retransmission rounds, and ends degraded at its deadline t₀ + (1 + f) Δt.
TEST(RobotBridge, EndsAStalledEpochDegradedAtItsDeadline) {
  const std::unique_ptr<RobotBridge> bridge = MakeRobotBridge(Settings());
  ASSERT_TRUE(bridge->OnPose(1.0, 1.0, 1.0, kFacingX, kCovariance));
  static_cast<void>(bridge->OnTimer(1.0));
  static_cast<void>(bridge->OnRadio(BeaconOf(1, 0, 1.5, 1.0)));
  static_cast<void>(bridge->OnTimer(1.1));  // the beacon timer: cells from robots 0 and 1
  // Robot 1's cell never comes: the deadline of epoch 0 ends it.
  EXPECT_FALSE(bridge->OnTimer(1.79).finished.has_value());
  EXPECT_TRUE(bridge->OnTimer(1.8).finished.has_value()) << bridge->Counters();
  EXPECT_TRUE(Has(*bridge, "deadlines 1")) << bridge->Counters();
  EXPECT_TRUE(Has(*bridge, "degraded 1")) << bridge->Counters();
  EXPECT_TRUE(bridge->OnTimer(1.9).radio.empty()) << "one deadline an epoch";
}

// Paused for 5 epochs: the robot ticks at the team's epoch, not the next one, and restarts its
// filter there; what arrives for its old epoch is counted.
TEST(RobotBridge, RejoinsAtTheTeamsEpochAfterAPause) {
  const std::unique_ptr<RobotBridge> bridge = MakeRobotBridge(Settings());
  ASSERT_TRUE(bridge->OnPose(1.0, 1.0, 1.0, kFacingX, kCovariance));
  static_cast<void>(bridge->OnTimer(1.0));
  ASSERT_TRUE(bridge->OnTimer(1.1).finished.has_value());
  ASSERT_TRUE(bridge->OnPose(2.0, 1.0, 1.0, kFacingX, kCovariance));
  static_cast<void>(bridge->OnTimer(2.0));
  ASSERT_TRUE(bridge->OnTimer(2.1).finished.has_value());
  ASSERT_TRUE(bridge->OnPose(7.0, 1.0, 1.0, kFacingX, kCovariance));
  const BridgeOutput back = bridge->OnTimer(7.0);
  ASSERT_FALSE(back.radio.empty());
  EXPECT_EQ(messages::Decode(back.radio[0]).message->session, 6);
  EXPECT_TRUE(Has(*bridge, "rejoins 1")) << bridge->Counters();
  static_cast<void>(bridge->OnRadio(BeaconOf(2, 1, 3.0, 3.0)));
  EXPECT_TRUE(Has(*bridge, "past_epoch_messages 1")) << bridge->Counters();
  EXPECT_TRUE(bridge->OnTimer(7.1).finished.has_value()) << "epoch 6 runs as a first epoch";
}

// cmd_vel repeats the epoch's arc until the epoch is over or localization stops; then zero.
TEST(RobotBridge, CommandsTheArcForOneEpochThenStops) {
  const std::unique_ptr<RobotBridge> bridge = MakeRobotBridge(Settings(3));
  EXPECT_EQ(bridge->CommandAt(1.0).linear, 0.0) << "no epoch finished yet";
  ASSERT_TRUE(bridge->OnPose(1.0, 3.0, 3.0, kFacingX, kCovariance));
  static_cast<void>(bridge->OnTimer(1.0));
  const BridgeOutput done = bridge->OnTimer(1.1);
  ASSERT_TRUE(done.finished.has_value());
  const BridgeTwist at = bridge->CommandAt(1.5);
  EXPECT_EQ(at.linear, done.finished->linear);
  EXPECT_EQ(at.angular, done.finished->angular);
  EXPECT_EQ(done.finished->tick_time, 1.0);
  EXPECT_TRUE(at.linear != 0.0 || at.angular != 0.0) << "robot 3 of hardware_4x4 moves in epoch 0";
  EXPECT_EQ(bridge->CommandAt(1.999).linear, at.linear);
  const BridgeTwist late = bridge->CommandAt(2.0);
  EXPECT_EQ(late.linear, 0.0) << "older than one epoch";
  EXPECT_EQ(late.angular, 0.0);
}

// A scan reaches the filter once, from epoch 1 on, measured from the base (not from the LiDAR,
// mounted 3.2 cm behind it) and turned to the world frame by the pose's heading.
// The epoch log shows what each tick carried: one marker 1 m ahead of a robot heading 0.6.
TEST(RobotBridge, HandsEachScanToOneEpochFromTheBaseInTheWorldFrame) {
  const double heading = 0.6;
  const geometry::Vec2 q(1.0, 1.0);
  const geometry::Vec2 ahead(std::cos(heading), std::sin(heading));
  BridgeSettings s = Settings();
  s.log = ::testing::TempDir() + "/robot_bridge_scan.log";
  const std::unique_ptr<RobotBridge> bridge = MakeRobotBridge(s);
  const std::array<double, 4> facing = {0.0, 0.0, std::sin(heading / 2), std::cos(heading / 2)};
  const LidarParams lidar = Lds01();
  const geometry::Vec2 sensor = q + kBurgerScanOffsetX * ahead;
  const RenderedScan scan = RenderScan(sensor, heading, 4.0, 4.0, std::vector<geometry::Vec2>{q + ahead}, lidar, 360);
  bridge->OnScan(0.95, scan.angle_min, scan.angle_increment, scan.ranges, scan.intensities);
  for (int epoch = 0; epoch < 3; ++epoch) {
    const double t = 1.0 + epoch;
    ASSERT_TRUE(bridge->OnPose(t, q.x(), q.y(), facing, kCovariance));
    ASSERT_FALSE(bridge->OnTimer(t).radio.empty()) << "epoch " << epoch << " ticks";
    ASSERT_TRUE(bridge->OnTimer(t + 0.1).finished.has_value()) << "epoch " << epoch << " finishes alone";
  }
  std::ifstream log(s.log);
  std::vector<EpochRecord> records;
  for (std::string line; std::getline(log, line);) {
    if (const std::optional<EpochRecord> r = ParseEpochRecord(line)) records.push_back(*r);
  }
  ASSERT_EQ(records.size(), 3u);
  EXPECT_TRUE(records[0].scan.empty()) << "the filter's first step is epoch 1";
  EXPECT_EQ(records[0].scan_stamp, -1.0);
  ASSERT_EQ(records[1].scan.size(), 1u);
  EXPECT_EQ(records[1].scan_stamp, 0.95);
  EXPECT_NEAR(records[1].scan[0].range, 1.0, 1e-5) << "from the base, not from the LiDAR";
  EXPECT_NEAR(phd::WrapAngle(records[1].scan[0].bearing - heading), 0.0, 1e-5) << "in the world frame";
  EXPECT_TRUE(records[2].scan.empty()) << "no newer scan came: the old one is not used again";
  EXPECT_EQ(records[2].scan_stamp, -1.0);
}

TEST(RobotBridge, RejectsBadConfiguration) {
  EXPECT_THROW(static_cast<void>(MakeRobotBridge(Settings(4))), std::invalid_argument);
  BridgeSettings lidar = Settings();
  lidar.lidar = "lds03";
  EXPECT_THROW(static_cast<void>(MakeRobotBridge(lidar)), std::invalid_argument);
  BridgeSettings deadline = Settings();
  deadline.deadline_fraction = 1.5;
  EXPECT_THROW(static_cast<void>(MakeRobotBridge(deadline)), std::invalid_argument);
  BridgeSettings missing = Settings();
  missing.config = "/nonexistent.json";
  try {
    static_cast<void>(MakeRobotBridge(missing));
    ADD_FAILURE() << "a missing team file was accepted";
  } catch (const onboard::TeamFileError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent.json: cannot be read: no such file");
  }
  BridgeSettings directory = Settings();
  directory.config = "/tmp";
  EXPECT_THROW(static_cast<void>(MakeRobotBridge(directory)), onboard::TeamFileError);
}

}  // namespace
}  // namespace cuvtrack::tb3
