// Retransmission: timers pull what a robot waits for, pulls are answered from the log of what
// it sent, and a run that loses one message of every kind ends exactly as the lossless one.
#include <algorithm>
#include <bit>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "core/robot/robot_agent.h"
#include "core/robot/test/test_team.h"
#include "harness/network/world.h"

namespace cuvtrack::robot {
namespace {

using geometry::Polygon;
using geometry::Vec2;
using messages::Kind;
using messages::Message;
using test::Config;
using test::kSquare;
using test::Robot;
using test::SmallFilter;
using test::Team;

// Everyone in range; `rounds` timer rounds before the deadlines.
network::World MakeWorld(int epochs, int rounds) { return test::MakeTeamWorld(Team(), epochs, 1e300, SmallFilter(), rounds); }

bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                    [](double x, double y) { return std::bit_cast<std::uint64_t>(x) == std::bit_cast<std::uint64_t>(y); });
}

// Runs in canonical order, dropping the first delivery of each robot-protocol kind in each
// epoch ≥ 1 (and, when `prompts_too`, the first repeat of each as well). Returns the drops.
std::int64_t RunDroppingOneOfEachKind(network::World& world, bool prompts_too) {
  std::set<std::tuple<int, int, int>> dropped;  // (session, kind, attempt)
  std::int64_t drops = 0;
  std::vector<network::ChannelKey> enabled;
  while (!world.Quiescent()) {
    world.Enabled(&enabled);
    const network::ChannelKey c = enabled.front();
    const Message& head = world.Head(c);
    bool drop = false;
    if (c.from != messages::kDriverId && head.session >= 1 && head.kind != Kind::kPull) {
      drop = dropped.insert({head.session, static_cast<int>(head.kind), 0}).second ||
             (prompts_too && dropped.insert({head.session, static_cast<int>(head.kind), 1}).second);
    }
    drops += drop ? 1 : 0;
    (void)world.Apply(network::Step{c, drop ? network::Action::kDrop : network::Action::kDeliver});
  }
  return drops;
}

void ExpectSameRun(const network::World& a, const network::World& b) {
  for (const auto& r : Team()) {
    const RobotAgent& x = Robot(a, r.id);
    const RobotAgent& y = Robot(b, r.id);
    ASSERT_TRUE(x.finished()) << "robot " << r.id;
    ASSERT_EQ(x.outputs().size(), y.outputs().size()) << "robot " << r.id;
    for (std::size_t t = 0; t < y.outputs().size(); ++t) {
      EXPECT_FALSE(x.outputs()[t].degraded.has_value()) << "robot " << r.id << ", epoch " << t;
      EXPECT_EQ(x.outputs()[t].heard, y.outputs()[t].heard) << "robot " << r.id << ", epoch " << t;
      EXPECT_EQ(x.outputs()[t].suppliers, y.outputs()[t].suppliers) << "robot " << r.id << ", epoch " << t;
      EXPECT_EQ(x.outputs()[t].scan_holders, y.outputs()[t].scan_holders) << "robot " << r.id << ", epoch " << t;
      EXPECT_EQ(x.outputs()[t].command.velocity, y.outputs()[t].command.velocity) << "robot " << r.id << ", epoch " << t;
    }
    EXPECT_EQ(x.phd()->particle_ids(), y.phd()->particle_ids()) << "robot " << r.id;
    EXPECT_TRUE(SameBits(x.phd()->particle_weights(), y.phd()->particle_weights())) << "robot " << r.id;
  }
}

TEST(RobotTimer, EncodesItsRoundAndIsToldApartFromTicksAndDeadlines) {
  const Message timer = EncodeTimer(3, 5, 2);
  EXPECT_EQ(timer.kind, Kind::kStart);
  EXPECT_EQ(timer.to, 3);
  EXPECT_EQ(timer.session, 5);
  EXPECT_EQ(StartKindOf(timer), StartKind::kTimer);
  EXPECT_EQ(StartKindOf(EncodeDeadline(3, 5)), StartKind::kDeadline);
  EXPECT_EQ(StartKindOf(EncodeTick(3, TickInput{.epoch = 5})), StartKind::kTick);
  EXPECT_THROW((void)EncodeTimer(3, -1, 1), std::invalid_argument);
  EXPECT_THROW((void)EncodeTimer(3, 0, -1), std::invalid_argument);
  EXPECT_EQ(StartKindOf(EncodeTimer(3, 0, 0)), StartKind::kTimer) << "round 0: the beacon timer";
}

// Every kind a robot waits for is lost once per epoch, some twice (the first resend too): the
// timers pull each again, nobody degrades, and the team ends bit for bit as without loss.
TEST(Retransmission, OneLossOfEveryKindEndsAsTheLosslessRun) {
  network::World clean = MakeWorld(4, 8);
  std::vector<network::ChannelKey> enabled;
  while (!clean.Quiescent()) {
    clean.Enabled(&enabled);
    clean.Deliver(enabled.front());
  }
  for (const bool twice : {false, true}) {
    network::World lossy = MakeWorld(4, 8);
    const std::int64_t drops = RunDroppingOneOfEachKind(lossy, twice);
    EXPECT_GE(drops, 3 * 9) << "every kind of the robot protocol in each of epochs 1-3";
    ExpectSameRun(lossy, clean);
    std::int64_t pulls = 0;
    std::int64_t resent = 0;
    for (const auto& r : Team()) {
      pulls += Robot(lossy, r.id).pulls_sent();
      resent += Robot(lossy, r.id).resent_messages();
      EXPECT_EQ(Robot(clean, r.id).pulls_sent(), 0) << "a lossless run fires no timer";
      EXPECT_EQ(Robot(clean, r.id).timer_rounds(), 0);
    }
    EXPECT_GT(pulls, 0);
    EXPECT_GT(resent, 0);
  }
}

// The same losses without retransmission degrade epochs: the test above checks something.
TEST(Retransmission, WithoutItTheSameLossesDegradeEpochs) {
  network::World lossy = MakeWorld(4, 0);
  (void)RunDroppingOneOfEachKind(lossy, false);
  std::int64_t degraded = 0;
  for (const auto& r : Team()) degraded += Robot(lossy, r.id).degraded_epochs();
  EXPECT_GT(degraded, 0);
}

// Without retransmission, walks that never return leave a robot without a plan at its
// deadline: it still applies its own scan to its own particles (DegradedEpoch::local_scan), books
// no skipped scan, and the next epoch completes for everybody.
TEST(DegradedEpoch, AHeldStepAppliesTheOwnScan) {
  network::World world = MakeWorld(3, 0);
  std::vector<network::ChannelKey> enabled;
  while (!world.Quiescent()) {
    world.Enabled(&enabled);
    const network::ChannelKey c = enabled.front();
    const bool drop = world.Head(c).kind == Kind::kExgReturn && world.Head(c).session == 1;
    (void)world.Apply(network::Step{c, drop ? network::Action::kDrop : network::Action::kDeliver});
  }
  int held = 0;
  for (const auto& r : Team()) {
    const RobotAgent& a = Robot(world, r.id);
    ASSERT_EQ(a.outputs().size(), 3u);
    const std::optional<DegradedEpoch>& d = a.outputs()[1].degraded;
    if (d && d->held_plan) {
      ++held;
      EXPECT_TRUE(d->local_scan) << "robot " << r.id << ": its field of view meets its cell";
      EXPECT_EQ(d->skipped_scans, 0);
    }
    EXPECT_FALSE(a.outputs()[2].degraded.has_value()) << "robot " << r.id;
  }
  EXPECT_GT(held, 0);
}

TEST(Retransmission, ATimerPullsEachPeerItWaitsForOnce) {
  RobotAgent robot(Config(0));
  test::HearEpoch(robot, 0, Vec2(2, 2), {{1, Vec2(3, 9), 0.2}, {3, Vec2(9, 9), 0.2}});
  (void)robot.OnTick(EncodeTick(0, TickInput{.epoch = 1, .estimate = Vec2(2, 2), .rho = 0.2}));
  EXPECT_TRUE(robot.OnTick(EncodeTimer(0, 1, 0)).empty()) << "the beacon timer pulls nothing";
  const agent::Outbox first = robot.OnTick(EncodeTimer(0, 1, 1));
  ASSERT_EQ(first.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(first[k].kind, Kind::kPull);
    EXPECT_EQ(first[k].to, k == 0 ? 1 : 3);
    EXPECT_EQ(first[k].ids, (std::vector<std::int32_t>{static_cast<std::int32_t>(Kind::kBeacon)}));
    EXPECT_EQ(first[k].values, (std::vector<double>{1.0}));
  }
  // Each round's pull differs, so the receiver's duplicate filter keeps it.
  const agent::Outbox second = robot.OnTick(EncodeTimer(0, 1, 2));
  ASSERT_EQ(second.size(), 2u);
  EXPECT_NE(messages::ContentHash(first[0]), messages::ContentHash(second[0]));
  EXPECT_EQ(robot.pulls_sent(), 4);
  EXPECT_EQ(robot.timer_rounds(), 2);
  // Another epoch's timer is ignored and counted.
  EXPECT_TRUE(robot.OnTick(EncodeTimer(0, 2, 1)).empty());
  EXPECT_EQ(robot.ignored_ticks(), 1);
}

// A node's clock may fire a round after the epoch finished: nothing is waited for, so the
// round is ignored and counted as such, never as a round acted on.
// A robot that stays stalled for many rounds keeps a log of what it sent, not of its pulls:
// its memory must not grow with the length of an outage.
TEST(Retransmission, TheLogDoesNotGrowWithTimerRounds) {
  RobotAgent robot(Config(0));
  test::HearEpoch(robot, 0, Vec2(2, 2), {{1, Vec2(3, 9), 0.2}, {3, Vec2(9, 9), 0.2}});
  (void)robot.OnTick(EncodeTick(0, TickInput{.epoch = 1, .estimate = Vec2(2, 2), .rho = 0.2}));
  (void)robot.OnTick(EncodeTimer(0, 1, 0));
  const std::size_t logged = robot.logged_messages();
  EXPECT_GT(logged, 0u) << "the epoch's beacon is logged";
  for (int round = 1; round <= 50; ++round) {
    ASSERT_EQ(robot.OnTick(EncodeTimer(0, 1, round)).size(), 2u) << "round " << round;
  }
  EXPECT_EQ(robot.pulls_sent(), 100);
  EXPECT_EQ(robot.logged_messages(), logged);
}

TEST(Retransmission, ATimerAfterTheEpochFinishedIsIgnored) {
  RobotAgent robot(Config(0));
  test::HearEpoch(robot, 0, Vec2(2, 2), {{1, Vec2(3, 9), 0.2}});
  ASSERT_TRUE(robot.finished());
  EXPECT_TRUE(robot.OnTick(EncodeTimer(0, 0, 1)).empty());
  EXPECT_EQ(robot.timer_rounds(), 0);
  EXPECT_EQ(robot.ignored_ticks(), 1);
}

TEST(Retransmission, APullIsAnsweredFromTheLogOfThisEpoch) {
  RobotAgent robot(Config(0));
  (void)robot.OnTick(EncodeTick(0, TickInput{.epoch = 0, .estimate = Vec2(2, 2), .rho = 0.2}));
  Message beacon = agent::MakeMessage(Kind::kBeacon, 1, 0, 0);
  beacon.values = {8.0, 8.0, 0.2};
  (void)robot.OnMessage(beacon);
  const agent::Outbox cell = robot.OnTick(EncodeTimer(0, 0, 0));
  ASSERT_EQ(cell.size(), 1u);
  Message pull = agent::MakeMessage(Kind::kPull, 1, 0, 0, {static_cast<std::int32_t>(Kind::kBeacon), static_cast<std::int32_t>(Kind::kCell)});
  pull.values = {1.0};
  const agent::Outbox again = robot.OnMessage(pull);
  ASSERT_EQ(again.size(), 2u);
  EXPECT_EQ(again[0].kind, Kind::kBeacon);
  EXPECT_EQ(again[1].kind, Kind::kCell);
  for (const Message& m : again) EXPECT_EQ(m.to, 1) << "a broadcast goes again as the copy the puller would have got";
  EXPECT_EQ(again[1].region, cell[0].region);
  EXPECT_EQ(robot.resent_messages(), 2);
  // Malformed pulls are counted, never trusted.
  Message no_kinds = pull;
  no_kinds.ids.clear();
  no_kinds.values = {2.0};
  Message bad_kind = pull;
  bad_kind.ids = {static_cast<std::int32_t>(Kind::kStart)};
  bad_kind.values = {3.0};
  Message no_round = pull;
  no_round.values.clear();
  for (const Message& m : {no_kinds, bad_kind, no_round}) EXPECT_TRUE(robot.OnMessage(m).empty());
  EXPECT_EQ(robot.rejected_messages(), 3);
}

TEST(Retransmission, SwitchedOffTimersAndPullsAreIgnored) {
  RobotConfig c = Config(0);
  c.retransmit = false;
  RobotAgent robot(c);
  test::HearEpoch(robot, 0, Vec2(2, 2), {{1, Vec2(3, 9), 0.2}});
  (void)robot.OnTick(EncodeTick(0, TickInput{.epoch = 1, .estimate = Vec2(2, 2), .rho = 0.2}));
  (void)robot.OnTick(EncodeTimer(0, 1, 0));
  EXPECT_EQ(robot.waiting_for(), (std::vector<agent::Wait>{{1, messages::Kind::kBeacon}}));
  EXPECT_TRUE(robot.OnTick(EncodeTimer(0, 1, 1)).empty());
  Message pull = agent::MakeMessage(Kind::kPull, 1, 0, 1, {static_cast<std::int32_t>(Kind::kBeacon)});
  pull.values = {1.0};
  EXPECT_TRUE(robot.OnMessage(pull).empty()) << "nothing logged, nothing to resend";
  EXPECT_EQ(robot.timer_rounds(), 0);
}

}  // namespace
}  // namespace cuvtrack::robot
