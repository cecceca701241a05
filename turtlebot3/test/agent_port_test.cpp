#include "turtlebot3/agent_port.h"

#include <bit>
#include <deque>
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "core/agent/agent.h"
#include "core/phd/phd_filter.h"
#include "harness/sim/closed_loop.h"
#include "harness/sim/sim_scenario.h"
#include "harness/sim/world_models.h"
#include "turtlebot3/team_setup.h"

namespace cuvtrack::tb3 {
namespace {

using geometry::Vec2;

sim::SimScenario Hardware() { return sim::ReadSimScenario(std::string(CUVTRACK_SOURCE_DIR) + "/scenarios/hardware_4x4.json"); }

// The team on one broadcast radio: every published message reaches every other port, in order.
struct Team {
  std::vector<AgentPort> ports;
  std::deque<std::pair<int, Bytes>> air;
  int finished = 0;
  void Take(int from, AgentPort::Result r) {
    finished += r.epoch_finished ? 1 : 0;
    for (Bytes& b : r.radio) air.emplace_back(from, std::move(b));
  }
  // Drains the air, fires every port's beacon timer of `epoch` (all beacons are in by then)
  // and drains again.
  void DrainWithBeaconTimers(int epoch) {
    Drain();
    for (std::size_t k = 0; k < ports.size(); ++k) Take(static_cast<int>(k), ports[k].Timer(epoch, 0));
    Drain();
  }
  void Drain() {
    while (!air.empty()) {
      const auto [from, bytes] = std::move(air.front());
      air.pop_front();
      for (std::size_t k = 0; k < ports.size(); ++k) {
        if (static_cast<int>(k) != from) Take(static_cast<int>(k), ports[k].Receive(bytes));
      }
    }
  }
};

// Ports wired by the radio finish every epoch, and the team's PHD is bitwise the centralized
// filter on the same scans: the beacon timers and the receiver filter are the network.
TEST(AgentPort, TeamOnOneRadioMatchesTheCentralizedFilter) {
  const sim::SimScenario s = Hardware();
  sim::InitialWorld w = sim::MakeInitialWorld(s);
  Team team;
  for (int k = 0; k < s.robots.count; ++k) team.ports.emplace_back(MakeRobotAgent(s, k), s.robots.count);
  sim::TargetTruth targets(s, w.target_rng);
  const phd::SensorModel sensor(s.filter.sensor, s.filter.grid.resolution);
  phd::PhdFilter central(s.filter);
  for (int epoch = 0; epoch < 4; ++epoch) {
    std::vector<phd::SensorScan> scans;
    team.finished = 0;
    for (int k = 0; k < s.robots.count; ++k) {
      robot::TickInput tick{.epoch = epoch, .estimate = sim::ClampToEnvironment(s, w.truth[k] + w.errors[k].error()), .rho = w.rho[k]};
      if (epoch > 0) tick.scan = sensor.Simulate(w.truth[k], targets.positions(), w.measurement_rng);
      scans.push_back({k, tick.estimate, tick.scan});
      ASSERT_TRUE(team.ports[k].ready_for_tick());
      team.Take(k, team.ports[k].Tick(tick));
    }
    team.DrainWithBeaconTimers(epoch);
    ASSERT_EQ(team.finished, s.robots.count) << "epoch " << epoch;
    if (epoch == 0) continue;
    central.Step(scans);
    std::vector<double> weights(central.weights().size(), -1.0);
    for (const AgentPort& p : team.ports) {
      EXPECT_EQ(p.decode_errors(), 0);
      EXPECT_EQ(p.agent_errors(), 0);
      const agent::PhdAgent& a = *p.agent().phd();
      for (std::size_t j = 0; j < a.particle_ids().size(); ++j) weights[a.particle_ids()[j]] = a.particle_weights()[j];
    }
    for (std::size_t j = 0; j < weights.size(); ++j) {
      ASSERT_EQ(std::bit_cast<std::uint64_t>(weights[j]), std::bit_cast<std::uint64_t>(central.weights()[j])) << "particle " << j;
    }
    for (int k = 0; k < s.robots.count; ++k) {
      w.truth[k] = sim::ClampToEnvironment(s, w.truth[k] + team.ports[k].agent().last_output().command.velocity * s.time_step);
      w.errors[k].Step(w.localization_rng);
    }
    targets.Step(w.target_rng);
  }
}

// A radio that loses every fifth publication: the ports' timers (AgentPort::Timer, as the
// bridge fires them while an epoch is stalled) pull the lost messages again, and every epoch
// finishes as on a lossless radio.
TEST(AgentPort, TimersRepairALossyRadio) {
  const sim::SimScenario s = Hardware();
  sim::InitialWorld w = sim::MakeInitialWorld(s);
  Team lossless;
  Team lossy;
  for (int k = 0; k < s.robots.count; ++k) {
    lossless.ports.emplace_back(MakeRobotAgent(s, k), s.robots.count);
    lossy.ports.emplace_back(MakeRobotAgent(s, k), s.robots.count);
  }
  std::int64_t published = 0;
  std::int64_t lost = 0;
  // Epoch 0 is lossless: before it a robot knows nobody, so a lost beacon of epoch 0 goes
  // unnoticed (docs/design.md, "Certified knowledge without a delivery report").
  int epoch = 0;
  const auto drain_losing = [&](Team& team) {
    while (!team.air.empty()) {
      const auto [from, bytes] = std::move(team.air.front());
      team.air.pop_front();
      if (epoch > 0 && ++published % 5 == 0) {
        ++lost;
        continue;
      }
      for (std::size_t k = 0; k < team.ports.size(); ++k) {
        if (static_cast<int>(k) != from) team.Take(static_cast<int>(k), team.ports[k].Receive(bytes));
      }
    }
  };
  for (; epoch < 4; ++epoch) {
    lossless.finished = 0;
    lossy.finished = 0;
    for (int k = 0; k < s.robots.count; ++k) {
      const robot::TickInput tick{.epoch = epoch, .estimate = sim::ClampToEnvironment(s, w.truth[k] + w.errors[k].error()), .rho = w.rho[k]};
      lossless.Take(k, lossless.ports[k].Tick(tick));
      lossy.Take(k, lossy.ports[k].Tick(tick));
    }
    lossless.DrainWithBeaconTimers(epoch);
    drain_losing(lossy);
    for (int k = 0; k < s.robots.count; ++k) lossy.Take(k, lossy.ports[k].Timer(epoch, 0));
    drain_losing(lossy);
    for (int round = 1; round <= 20 && lossy.finished < s.robots.count; ++round) {
      for (int k = 0; k < s.robots.count; ++k) {
        if (!lossy.ports[k].agent().finished()) lossy.Take(k, lossy.ports[k].Timer(epoch, round));
      }
      drain_losing(lossy);
    }
    ASSERT_EQ(lossy.finished, s.robots.count) << "epoch " << epoch;
    for (int k = 0; k < s.robots.count; ++k) {
      const robot::EpochOutput& a = lossy.ports[k].agent().last_output();
      const robot::EpochOutput& b = lossless.ports[k].agent().last_output();
      EXPECT_FALSE(a.degraded.has_value());
      EXPECT_EQ(a.heard, b.heard);
      EXPECT_EQ(a.command.velocity, b.command.velocity) << "robot " << k << ", epoch " << epoch;
    }
  }
  EXPECT_GT(lost, 0);
  std::int64_t pulls = 0;
  for (const AgentPort& p : lossy.ports) pulls += p.agent().pulls_sent();
  EXPECT_GT(pulls, 0);
  EXPECT_TRUE(lossy.ports[0].Timer(-1, 1).radio.empty());
  EXPECT_TRUE(lossy.ports[0].Timer(0, 0).radio.empty());
}

// Corrupted radio traffic (one byte of a real message changed) never escapes the port: it is
// undecodable, or decodes to something the agent counts or ignores.
TEST(AgentPort, CorruptedTrafficNeverThrows) {
  const sim::SimScenario s = Hardware();
  const sim::InitialWorld w = sim::MakeInitialWorld(s);
  Team team;
  for (int k = 0; k < s.robots.count; ++k) team.ports.emplace_back(MakeRobotAgent(s, k), s.robots.count);
  std::vector<Bytes> traffic;
  for (int k = 0; k < s.robots.count; ++k) {
    const robot::TickInput tick{.epoch = 0, .estimate = sim::ClampToEnvironment(s, w.truth[k] + w.errors[k].error()), .rho = w.rho[k]};
    const AgentPort::Result r = team.ports[k].Tick(tick);
    traffic.insert(traffic.end(), r.radio.begin(), r.radio.end());
    team.Take(k, r);
  }
  team.Drain();
  std::mt19937_64 rng(7);
  AgentPort& victim = team.ports[0];
  std::int64_t corrupted = 0;
  for (int round = 0; round < 200; ++round) {
    Bytes b = traffic[static_cast<std::size_t>(round) % traffic.size()];
    const std::size_t at = rng() % b.size();
    const auto value = static_cast<std::uint8_t>(rng());
    b[at] = value;
    corrupted += messages::Decode(b) ? 0 : 1;
    EXPECT_NO_THROW((void)victim.Receive(b));
  }
  EXPECT_EQ(victim.decode_errors(), corrupted);
  EXPECT_GT(corrupted, 0);
  EXPECT_EQ(victim.agent_errors(), 0);
}

TEST(AgentPort, BadInputIsCountedNotThrown) {
  const sim::SimScenario s = Hardware();
  AgentPort port(MakeRobotAgent(s, 1), s.robots.count);
  const Bytes garbage = {1, 2, 3};
  EXPECT_TRUE(port.Receive(garbage).radio.empty());
  EXPECT_EQ(port.decode_errors(), 1);
  // A unicast to robot 2 and the robot's own broadcast are not for robot 1.
  messages::Message other = agent::MakeMessage(messages::Kind::kCell, 0, 2, 0, {});
  (void)port.Receive(messages::Encode(other));
  other.from = 1;
  other.to = messages::kBroadcastId;
  (void)port.Receive(messages::Encode(other));
  EXPECT_EQ(port.received(), 0);
  // An estimate outside E.
  EXPECT_TRUE(port.Tick({.epoch = 0, .estimate = Vec2(-5.0, 1.0), .rho = 0.1}).radio.empty());
  EXPECT_TRUE(port.Tick({.epoch = 0, .estimate = Vec2(NAN, 1.0), .rho = 0.1}).radio.empty());
  EXPECT_EQ(port.bad_ticks(), 2);
  // A good tick broadcasts the beacon; the roster reach report stays inside the port.
  const AgentPort::Result r = port.Tick({.epoch = 0, .estimate = Vec2(1.0, 1.0), .rho = 0.1});
  ASSERT_EQ(r.radio.size(), 1u);
  const messages::DecodeResult beacon = messages::Decode(r.radio[0]);
  ASSERT_TRUE(beacon);
  EXPECT_EQ(beacon.message->kind, messages::Kind::kBeacon);
  EXPECT_EQ(beacon.message->to, messages::kBroadcastId);
  EXPECT_FALSE(port.ready_for_tick());
  EXPECT_THROW(AgentPort(MakeRobotAgent(s, 3), 3), std::invalid_argument);
}

}  // namespace
}  // namespace cuvtrack::tb3
