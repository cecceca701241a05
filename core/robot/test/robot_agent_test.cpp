#include "core/robot/robot_agent.h"

#include <algorithm>
#include <bit>

#include <set>
#include <tuple>

#include <gtest/gtest.h>

#include "core/geometry/diagram.h"
#include "harness/network/scheduler.h"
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

network::World MakeWorld(const std::vector<geometry::RobotEstimate>& team, int epochs, double range,
                         std::shared_ptr<const agent::PhdContext> phd = nullptr) {
  return test::MakeTeamWorld(team, epochs, range, std::move(phd), std::nullopt);
}

bool SamePolygon(const Polygon& a, const Polygon& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](const Vec2& p, const Vec2& q) {
           return std::bit_cast<std::uint64_t>(p.x()) == std::bit_cast<std::uint64_t>(q.x()) &&
                  std::bit_cast<std::uint64_t>(p.y()) == std::bit_cast<std::uint64_t>(q.y());
         });
}

TEST(RobotTick, RoundTripsAndRejectsMalformedPayloads) {
  const TickInput tick{.epoch = 3,
                       .estimate = Vec2(1.5, 2.5),
                       .rho = 0.25,
                       .scan = {phd::Measurement{2.0, 0.5}, phd::Measurement{1.0, -1.0}},
                       .density_means = {Vec2(4, 4)}};
  const Message m = EncodeTick(9, tick);
  EXPECT_EQ(m.kind, Kind::kStart);
  EXPECT_EQ(m.to, 9);
  EXPECT_EQ(m.session, 3);
  std::string error;
  const std::optional<TickInput> back = DecodeTick(m, &error);
  ASSERT_TRUE(back) << error;
  EXPECT_EQ(*back, tick);

  Message bad = m;
  bad.values[3] = 5;  // more measurements than the payload holds
  EXPECT_FALSE(DecodeTick(bad, &error));
  EXPECT_NE(error.find("measurement count"), std::string::npos) << error;
  bad = m;
  bad.values[2] = -1;
  EXPECT_FALSE(DecodeTick(bad, &error));
  bad = m;
  bad.values.pop_back();  // half a density mean
  EXPECT_FALSE(DecodeTick(bad, &error));
  bad = m;
  bad.values[3] = 0.5;
  EXPECT_FALSE(DecodeTick(bad, &error));
  EXPECT_THROW((void)EncodeTick(0, TickInput{.epoch = -1}), std::invalid_argument);
}

TEST(RobotAgent, OwnCellsEqualTheCentralizedDiagramBitForBit) {
  const std::vector<geometry::RobotEstimate> team = Team();
  network::World world = MakeWorld(team, 1, 100.0);
  network::DeliverInLockstep(world, 100000);
  const std::vector<geometry::RobotCells> central = geometry::ComputeDiagram(geometry::Environment(kSquare), team, 0.1);
  for (std::size_t k = 0; k < team.size(); ++k) {
    const RobotAgent& robot = Robot(world, team[k].id);
    ASSERT_TRUE(robot.finished());
    const EpochOutput& o = robot.last_output();
    EXPECT_TRUE(o.certified);
    EXPECT_TRUE(SamePolygon(o.cells.voronoi, central[k].voronoi)) << team[k].id;
    EXPECT_TRUE(SamePolygon(o.cells.cuv, central[k].cuv)) << team[k].id;
    ASSERT_EQ(o.cells.car.has_value(), central[k].car.has_value());
    if (o.cells.car) {
      EXPECT_TRUE(SamePolygon(*o.cells.car, *central[k].car));
    }
    EXPECT_EQ(o.cells.cuv_neighbors, central[k].cuv_neighbors);
    EXPECT_EQ(o.heard.size(), team.size() - 1);
    // Without a goal or weights the robot heads for its cell's centroid, inside its CAR.
    EXPECT_TRUE(o.command.velocity.allFinite());
  }
}

TEST(RobotAgent, TooShortARadioRangeIsReportedAsUncertified) {
  const std::vector<geometry::RobotEstimate> team = Team();
  network::World world = MakeWorld(team, 1, 4.0);  // robot 7 hears nobody
  network::DeliverInLockstep(world, 100000);
  const EpochOutput& lonely = Robot(world, 7).last_output();
  EXPECT_TRUE(lonely.heard.empty());
  EXPECT_FALSE(lonely.certified);
  // Its cell is then E itself (nobody cuts it): larger than the true cell, never silently used.
  EXPECT_EQ(lonely.cells.cuv.size(), 4u);
}

TEST(RobotAgent, AMessageOfALaterEpochWaitsForItsTick) {
  RobotAgent robot(Config(0, 100.0));
  const auto tick = [](int epoch, Vec2 p) { return EncodeTick(0, TickInput{.epoch = epoch, .estimate = p, .rho = 0.2}); };
  const auto beacon = [](int epoch, Vec2 p) {
    Message m = agent::MakeMessage(Kind::kBeacon, 1, 0, epoch);
    m.values = {p.x(), p.y(), 0.2};
    return m;
  };
  agent::Outbox out = robot.OnTick(tick(0, Vec2(2, 2)));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].kind, Kind::kBeacon);
  EXPECT_EQ(out[0].to, messages::kBroadcastId);
  EXPECT_TRUE(robot.OnMessage(beacon(0, Vec2(8, 8))).empty()) << "collection stays open until the beacon timer";
  EXPECT_TRUE(robot.waiting_for().empty()) << "in epoch 0 it expects nobody";
  out = robot.OnTick(EncodeTimer(0, 0, 0));
  ASSERT_EQ(out.size(), 1u);  // its cell, to the one robot it heard
  EXPECT_EQ(out[0].kind, Kind::kCell);
  EXPECT_EQ(robot.waiting_for(), (std::vector<agent::Wait>{{1, Kind::kCell}}));
  (void)robot.OnMessage(agent::MakeMessage(Kind::kCell, 1, 0, 0, {}, Polygon{Vec2(5, 0), Vec2(12, 0), Vec2(12, 12), Vec2(5, 12)}));
  ASSERT_TRUE(robot.finished());
  // Robot 1 is already in epoch 1: its beacon waits for robot 0's tick 1.
  (void)robot.OnMessage(beacon(1, Vec2(3, 9)));
  (void)robot.OnTick(tick(1, Vec2(2, 2)));
  EXPECT_TRUE(robot.waiting_for().empty()) << "robot 1 is expected, and its beacon is here";
  (void)robot.OnTick(EncodeTimer(0, 1, 0));
  EXPECT_EQ(robot.waiting_for(), (std::vector<agent::Wait>{{1, Kind::kCell}}));
  const std::vector<geometry::RobotEstimate> now = {{0, Vec2(2, 2), 0.2}, {1, Vec2(3, 9), 0.2}};
  (void)robot.OnMessage(agent::MakeMessage(Kind::kCell, 1, 0, 1, {}, kSquare));
  ASSERT_TRUE(robot.finished());
  const geometry::RobotCells expected = geometry::ComputeDiagram(geometry::Environment(kSquare), now, 0.1)[0];
  EXPECT_TRUE(SamePolygon(robot.last_output().cells.cuv, expected.cuv));
}

TEST(RobotAgent, MalformedPeerMessagesAreCountedNotTrusted) {
  RobotAgent robot(Config(0, 100.0));
  (void)robot.OnTick(EncodeTick(0, TickInput{.epoch = 0, .estimate = Vec2(2, 2), .rho = 0.2}));
  Message short_beacon = agent::MakeMessage(Kind::kBeacon, 1, 0, 0);
  short_beacon.values = {1.0};
  (void)robot.OnMessage(short_beacon);
  (void)robot.OnMessage(agent::MakeMessage(Kind::kExgVisit, 1, 0, 1, {5}));  // no (origin, graph) header
  (void)robot.OnMessage(agent::MakeMessage(Kind::kTurnQuery, 1, 0, 0));     // not a robot-protocol kind
  (void)robot.OnMessage(agent::MakeMessage(Kind::kRequest, 1, 0, 1, {3}));  // PHD while not tracking
  EXPECT_EQ(robot.rejected_messages(), 4);
  EXPECT_FALSE(robot.finished());
}

TEST(RobotAgent, RejectsAnEstimateOutsideTheEnvironmentAndBadConfig) {
  RobotAgent robot(Config(0, 100.0));
  EXPECT_THROW((void)robot.OnTick(EncodeTick(0, TickInput{.epoch = 0, .estimate = Vec2(13, 2), .rho = 0.2})), std::invalid_argument);
  RobotConfig c = Config(0, 100.0);
  c.comm_range = 0.0;
  EXPECT_THROW(RobotAgent{c}, std::invalid_argument);
  c = Config(0, 100.0);
  c.environment = nullptr;
  EXPECT_THROW(RobotAgent{c}, std::invalid_argument);
}

// The whole pipeline with the PHD filter: the team's particles and every robot's exchange sets
// are the same under any delivery order, bit for bit.
TEST(RobotAgent, TrackingIsTheSameUnderEveryDeliveryOrder) {
  const std::vector<geometry::RobotEstimate> team = Team();
  const auto phd = SmallFilter();
  network::World lockstep = MakeWorld(team, 3, 100.0, phd);
  network::DeliverInLockstep(lockstep, 1'000'000);
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    network::World world = MakeWorld(team, 3, 100.0, phd);
    network::RandomPolicy policy(seed);
    std::vector<network::ChannelKey> enabled;
    while (!world.Quiescent()) {
      world.Enabled(&enabled);
      world.Deliver(policy.Choose(world, enabled));
    }
    for (const auto& r : team) {
      const RobotAgent& a = Robot(world, r.id);
      const RobotAgent& b = Robot(lockstep, r.id);
      ASSERT_TRUE(a.finished()) << "seed " << seed << ", robot " << r.id;
      EXPECT_EQ(a.epoch(), 2);
      EXPECT_EQ(a.phd()->particle_ids(), b.phd()->particle_ids());
      EXPECT_TRUE(std::equal(a.phd()->particle_weights().begin(), a.phd()->particle_weights().end(),
                             b.phd()->particle_weights().begin(), b.phd()->particle_weights().end(),
                             [](double x, double y) { return std::bit_cast<std::uint64_t>(x) == std::bit_cast<std::uint64_t>(y); }));
      EXPECT_EQ(a.last_output().suppliers, b.last_output().suppliers);
      EXPECT_EQ(a.last_output().scan_holders, b.last_output().scan_holders);
      EXPECT_EQ(a.last_output().holder_scans, b.last_output().holder_scans);
      EXPECT_FALSE(a.last_output().scan_holders.empty());  // its own field of view meets its own cell
    }
  }
}

TEST(RobotAgent, ALostBeaconEndsTheEpochDegradedAtItsDeadline) {
  const auto tick = [](int epoch) { return EncodeTick(0, TickInput{.epoch = epoch, .estimate = Vec2(2, 2), .rho = 0.2}); };
  Message beacon = agent::MakeMessage(Kind::kBeacon, 3, 0, 1);
  beacon.values = {9.0, 9.0, 0.2};
  RobotAgent robot(Config(0, 100.0));
  test::HearEpoch(robot, 0, Vec2(2, 2), {{1, Vec2(3, 9), 0.2}, {3, Vec2(9, 9), 0.2}});
  ASSERT_TRUE(robot.finished());
  (void)robot.OnTick(tick(1));
  (void)robot.OnMessage(beacon);  // robot 1's beacon is lost
  (void)robot.OnTick(EncodeTimer(0, 1, 0));
  ASSERT_FALSE(robot.finished()) << "robot 1, heard in epoch 0, is certain to be in range";
  EXPECT_EQ(robot.waiting_for(), (std::vector<agent::Wait>{{1, Kind::kBeacon}}));
  (void)robot.OnTick(EncodeDeadline(0, 2));  // not its epoch: ignored
  EXPECT_EQ(robot.ignored_ticks(), 1);
  ASSERT_FALSE(robot.finished());
  const agent::Outbox out = robot.OnTick(EncodeDeadline(0, 1));
  EXPECT_TRUE(out.empty()) << "nobody learns the cells of a degraded epoch";
  ASSERT_TRUE(robot.finished());
  const EpochOutput& o = robot.last_output();
  ASSERT_TRUE(o.degraded.has_value());
  EXPECT_EQ(o.degraded->stage, "beacons");
  EXPECT_EQ(o.degraded->silent_peers, (std::vector<std::int32_t>{1}));
  EXPECT_FALSE(o.certified);
  EXPECT_EQ(o.heard, (std::vector<std::int32_t>{3}));
  EXPECT_EQ(o.command.velocity, Vec2::Zero()) << "a degraded robot holds";
  EXPECT_EQ(robot.degraded_epochs(), 1);
  // The cells it kept are those of the beacons that came.
  const std::vector<geometry::RobotEstimate> heard = {{0, Vec2(2, 2), 0.2}, {3, Vec2(9, 9), 0.2}};
  EXPECT_TRUE(SamePolygon(o.cells.cuv, geometry::ComputeDiagram(geometry::Environment(kSquare), heard, 0.1)[0].cuv));
  // A late copy of the lost beacon changes nothing; the next tick starts epoch 2.
  Message late = beacon;
  late.from = 1;
  (void)robot.OnMessage(late);
  EXPECT_EQ(robot.late_beacons(), 1);
  (void)robot.OnTick(tick(2));
  EXPECT_EQ(robot.epoch(), 2);
}

TEST(RobotAgent, TheNextTickIsTheTimeoutButNotForThePaperProtocol) {
  const auto tick = [](int epoch) { return EncodeTick(0, TickInput{.epoch = epoch, .estimate = Vec2(2, 2), .rho = 0.2}); };
  for (const bool degrade : {true, false}) {
    RobotConfig c = Config(0, 100.0);
    c.degrade_on_deadline = degrade;
    RobotAgent robot(c);
    test::HearEpoch(robot, 0, Vec2(2, 2), {{1, Vec2(3, 9), 0.2}});
    (void)robot.OnTick(tick(1));
    (void)robot.OnTick(EncodeTimer(0, 1, 0));
    (void)robot.OnTick(EncodeDeadline(0, 1));
    EXPECT_EQ(robot.finished(), degrade);
    (void)robot.OnTick(tick(2));
    EXPECT_EQ(robot.epoch(), degrade ? 2 : 1) << "as printed, the robot waits for robot 1 forever";
    EXPECT_EQ(robot.ignored_ticks(), degrade ? 0 : 2);
  }
  // Without a deadline, the tick itself ends the epoch degraded.
  RobotAgent robot(Config(0, 100.0));
  test::HearEpoch(robot, 0, Vec2(2, 2), {{1, Vec2(3, 9), 0.2}});
  (void)robot.OnTick(tick(1));
  (void)robot.OnTick(tick(2));
  EXPECT_EQ(robot.epoch(), 2);
  ASSERT_EQ(robot.outputs().size(), 2u);
  EXPECT_TRUE(robot.outputs()[1].degraded.has_value());
}

// One lost prior request in the middle of a tracking run: the requester ends that epoch
// degraded, books the supplier as silent, and the next epoch completes for everybody.
TEST(RobotAgent, ALostPhdRequestDegradesOneEpochAndNeverBlocks) {
  const std::vector<geometry::RobotEstimate> team = Team();
  network::World world = MakeWorld(team, 3, 100.0, SmallFilter());
  std::optional<network::TraceEntry> dropped;
  std::vector<network::ChannelKey> enabled;
  while (!world.Quiescent()) {
    world.Enabled(&enabled);
    const network::ChannelKey c = enabled.front();
    const Message& head = world.Head(c);
    const bool drop = !dropped && head.kind == Kind::kRequest && head.session == 1;
    const network::TraceEntry e = world.Apply(network::Step{c, drop ? network::Action::kDrop : network::Action::kDeliver});
    if (drop) dropped = e;
  }
  ASSERT_TRUE(dropped.has_value());
  for (const auto& r : team) {
    const RobotAgent& a = Robot(world, r.id);
    ASSERT_TRUE(a.finished()) << "robot " << r.id;
    ASSERT_EQ(a.outputs().size(), 3u);
    // Others may degrade too, by waiting on a robot that waits (a chain ending at the lost
    // request); each names whom it waited for.
    if (a.outputs()[1].degraded) {
      EXPECT_FALSE(a.outputs()[1].degraded->silent_peers.empty()) << "robot " << r.id;
    }
    EXPECT_FALSE(a.outputs()[2].degraded.has_value()) << "robot " << r.id;
  }
  const EpochOutput& o = Robot(world, dropped->from).outputs()[1];
  ASSERT_TRUE(o.degraded.has_value());
  EXPECT_EQ(o.degraded->stage, "phd");
  EXPECT_EQ(o.degraded->silent_peers, (std::vector<std::int32_t>{dropped->to}));
  EXPECT_EQ(o.degraded->silent_suppliers, 1);
  EXPECT_GT(o.degraded->missing_particles, 0);
}

// Found by robot_loop_faults.json under random fault schedules: a duplicated walk visit or
// return ended a FindExgSet walk early with a set missing robots. Repeats are now dropped, so
// a run in which every walk message arrives twice finds exactly the fault-free sets.
TEST(RobotAgent, DuplicatedMessagesChangeNothing) {
  const std::vector<geometry::RobotEstimate> team = Team();
  const auto phd = SmallFilter();
  network::World clean = MakeWorld(team, 3, 100.0, phd);
  network::DeliverInLockstep(clean, 1'000'000);
  network::World doubled = MakeWorld(team, 3, 100.0, phd);
  std::vector<network::ChannelKey> enabled;
  std::set<std::tuple<int, int, std::uint64_t>> copied;  // (from, to, payload hash): each message once
  while (!doubled.Quiescent()) {
    doubled.Enabled(&enabled);
    const network::ChannelKey c = enabled.back();  // another order than lockstep's, too
    const bool twice = c.from != messages::kDriverId && copied.insert({c.from, c.to, messages::PayloadHash(doubled.Head(c))}).second;
    (void)doubled.Apply(network::Step{c, twice ? network::Action::kDuplicate : network::Action::kDeliver});
  }
  std::int64_t repeats = 0;
  for (const auto& r : team) {
    const RobotAgent& a = Robot(doubled, r.id);
    const RobotAgent& b = Robot(clean, r.id);
    ASSERT_TRUE(a.finished()) << "robot " << r.id;
    repeats += a.duplicate_messages();
    for (std::size_t t = 0; t < b.outputs().size(); ++t) {
      EXPECT_EQ(a.outputs()[t].suppliers, b.outputs()[t].suppliers) << "robot " << r.id << ", epoch " << t;
      EXPECT_EQ(a.outputs()[t].scan_holders, b.outputs()[t].scan_holders) << "robot " << r.id << ", epoch " << t;
      EXPECT_FALSE(a.outputs()[t].degraded.has_value());
    }
    EXPECT_EQ(a.phd()->particle_weights(), b.phd()->particle_weights()) << "robot " << r.id;
  }
  EXPECT_GT(repeats, 0);
}

}  // namespace
}  // namespace cuvtrack::robot
