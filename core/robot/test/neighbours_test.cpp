// Neighbour discovery without a delivery report: the expected set, the beacon timer, late
// beacons, the certification's guard, and the certificate withdrawn by a cell from a robot
// that went unheard.
#include <cmath>

#include <gtest/gtest.h>

#include "core/robot/robot_agent.h"
#include "core/robot/test/test_team.h"

namespace cuvtrack::robot {
namespace {

using geometry::Vec2;
using messages::Kind;
using messages::Message;
using test::Config;
using test::HearEpoch;
using test::kSquare;

Message BeaconOf(int from, int epoch, Vec2 at) {
  Message m = agent::MakeMessage(Kind::kBeacon, from, 0, epoch);
  m.values = {at.x(), at.y(), 0.2};
  return m;
}

Message TickAt(int epoch, Vec2 at) { return EncodeTick(0, TickInput{.epoch = epoch, .estimate = at, .rho = 0.2}); }

// X_i^t holds last epoch's neighbours that must still be in range: here r_comm = 9 m, v_max Δt
// = 2 m (the default controller), ρ = 0.2: robot 1 at 5 m is expected (5 + 0.2 + 2 + 0.2 ≤ 9),
// robot 3 at 7.5 m may have left range, so a missing beacon of 3 blocks nothing.
TEST(Neighbours, OnlyRobotsCertainToBeInRangeAreWaitedFor) {
  RobotAgent robot(Config(0, 9.0));
  HearEpoch(robot, 0, Vec2(2, 2), {{1, Vec2(2, 7), 0.2}, {3, Vec2(9.5, 2), 0.2}});
  ASSERT_TRUE(robot.finished());
  EXPECT_EQ(robot.last_output().heard, (std::vector<std::int32_t>{1, 3}));
  (void)robot.OnTick(TickAt(1, Vec2(2, 2)));
  (void)robot.OnTick(EncodeTimer(0, 1, 0));
  EXPECT_EQ(robot.waiting_for(), (std::vector<agent::Wait>{{1, Kind::kBeacon}})) << "3 is not certain to be in range";
  const agent::Outbox out = robot.OnMessage(BeaconOf(1, 1, Vec2(2, 7)));
  ASSERT_EQ(out.size(), 1u) << "the last expected beacon closes collection";
  EXPECT_EQ(out[0].kind, Kind::kCell);
  EXPECT_EQ(robot.waiting_for(), (std::vector<agent::Wait>{{1, Kind::kCell}}));
  // Robot 3's beacon, after collection closed, is late: counted, not used.
  (void)robot.OnMessage(BeaconOf(3, 1, Vec2(9.5, 2)));
  EXPECT_EQ(robot.late_beacons(), 1);
  (void)robot.OnMessage(agent::MakeMessage(Kind::kCell, 1, 0, 1, {}, kSquare));
  ASSERT_TRUE(robot.finished());
  EXPECT_EQ(robot.last_output().heard, (std::vector<std::int32_t>{1}));
}

// Before its beacon timer a robot keeps collecting, even with every expected beacon in; the
// timer of another epoch, or one that comes after collection, changes nothing.
TEST(Neighbours, TheBeaconTimerEndsCollection) {
  RobotAgent robot(Config(0, 100.0));
  (void)robot.OnTick(TickAt(0, Vec2(2, 2)));
  EXPECT_TRUE(robot.collecting_beacons());
  EXPECT_TRUE(robot.OnMessage(BeaconOf(1, 0, Vec2(8, 8))).empty());
  EXPECT_EQ(robot.beacons_heard(), 1u);
  EXPECT_TRUE(robot.OnTick(EncodeTimer(0, 1, 0)).empty());
  EXPECT_EQ(robot.ignored_ticks(), 1);
  EXPECT_EQ(robot.OnTick(EncodeTimer(0, 0, 0)).size(), 1u);
  EXPECT_FALSE(robot.collecting_beacons());
  EXPECT_TRUE(robot.OnTick(EncodeTimer(0, 0, 0)).empty());
  EXPECT_EQ(robot.ignored_ticks(), 2);
  EXPECT_EQ(robot.timer_rounds(), 0) << "the beacon timer is not a retransmission round";
}

// The guard: from epoch 1 on, a robot heard last epoch that can shape the cells must be one it
// waited for, so certification needs 2(ρ̄ + v_max Δt) more range than in epoch 0 (up to the
// diameter of E, which bounds every distance). Robot 0 boxed in by four robots 1 m away.
TEST(Neighbours, CertificationFromEpochOneNeedsTheGuard) {
  const double step = control::MotionParams{}.max_speed * control::MotionParams{}.time_step;
  const std::vector<geometry::RobotEstimate> box = {{1, Vec2(5, 6), 0.2}, {2, Vec2(7, 6), 0.2}, {3, Vec2(6, 5), 0.2}, {4, Vec2(6, 7), 0.2}};
  RobotAgent probe(Config(0));
  HearEpoch(probe, 0, Vec2(6, 6), box);
  const double first = probe.last_output().cells.discovery_radius + 0.2 + 0.4;  // needed + ρ_i + ρ̄
  const double later = first + 2.0 * (0.4 + step);
  ASSERT_LT(later, 12.0 * std::sqrt(2.0)) << "the guard must fit inside E for this test to show it";
  for (const double range : {first + 0.1, later + 0.1}) {
    RobotAgent robot(Config(0, range));
    HearEpoch(robot, 0, Vec2(6, 6), box);
    EXPECT_TRUE(robot.last_output().certified) << range;
    HearEpoch(robot, 1, Vec2(6, 6), box);
    EXPECT_EQ(robot.last_output().certified, range > later) << range;
  }
}

// A cell from a robot it did not hear: its beacon was lost, so the knowledge was incomplete.
TEST(Neighbours, ACellFromAnUnheardRobotWithdrawsTheCertificate) {
  RobotAgent robot(Config(0, 100.0));
  HearEpoch(robot, 0, Vec2(2, 2), {{1, Vec2(8, 8), 0.2}});
  ASSERT_TRUE(robot.finished());
  ASSERT_TRUE(robot.last_output().certified);
  (void)robot.OnMessage(agent::MakeMessage(Kind::kCell, 3, 0, 0, {}, kSquare));
  EXPECT_FALSE(robot.last_output().certified);
  EXPECT_FALSE(robot.outputs().back().certified);
}

}  // namespace
}  // namespace cuvtrack::robot
