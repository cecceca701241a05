#pragma once
/// @file
/// The small team and models the robot tests share.

#include <algorithm>
#include <memory>
#include <optional>
#include <vector>

#include "core/agent/phd_agent.h"
#include "core/robot/robot_agent.h"
#include "harness/network/world.h"

namespace cuvtrack::robot::test {

/// E = [0, 12]².
inline const geometry::Polygon kSquare = {geometry::Vec2(0, 0), geometry::Vec2(12, 0), geometry::Vec2(12, 12), geometry::Vec2(0, 12)};

/// Four robots with sparse ids, listed out of order: nothing may rely on input order or
/// contiguous ids.
inline std::vector<geometry::RobotEstimate> Team() {
  return {{7, geometry::Vec2(2.5, 3.0), 0.3}, {2, geometry::Vec2(9.0, 2.0), 0.2}, {11, geometry::Vec2(6.0, 9.5), 0.4}, {4, geometry::Vec2(6.2, 5.1), 0.1}};
}

/// Robot `id` in kSquare with radio range `range`, every epoch's output kept.
inline RobotConfig Config(int id, double range = 1e300) {
  RobotConfig c;
  c.id = id;
  c.environment = std::make_shared<const geometry::Environment>(kSquare);
  c.b_buffer = 0.1;
  c.comm_range = range;
  c.max_rho = 0.4;
  c.record_history = true;
  return c;
}

/// A 1 m grid over kSquare, 4 m sensor range, dynamic targets.
inline std::shared_ptr<const agent::PhdContext> SmallFilter() {
  phd::PhdParams p;
  p.grid = phd::GridParams{.origin = geometry::Vec2::Zero(), .width = 12, .height = 12, .resolution = 1};
  p.sensor.range = 4;
  p.target = phd::DynamicTargetParams();
  return std::make_shared<const agent::PhdContext>(p);
}

/// Robots that stand still (truth = estimate) for `epochs` epochs, radio range `range`. When the
/// network falls quiet with an epoch unfinished and `timer_rounds` is set, up to that many
/// timer rounds go to the unfinished robots, then their deadlines; without it the next tick
/// comes at once (and is the timeout).
class TeamDriver final : public network::Driver {
 public:
  TeamDriver(std::vector<geometry::RobotEstimate> team, int epochs, double range, std::optional<int> timer_rounds)
      : team_(std::move(team)), epochs_(epochs), range_(range), rounds_(timer_rounds) {}
  [[nodiscard]] std::unique_ptr<network::Driver> Clone() const override { return std::make_unique<TeamDriver>(*this); }
  [[nodiscard]] std::vector<int> Reach(int sender) const override {
    const auto self = std::find_if(team_.begin(), team_.end(), [sender](const auto& r) { return r.id == sender; });
    std::vector<int> out;
    for (const auto& r : team_) {
      if (r.id != sender && (r.position - self->position).norm() <= range_) out.push_back(r.id);
    }
    std::sort(out.begin(), out.end());
    return out;
  }
  [[nodiscard]] std::vector<messages::Message> OnQuiet(const network::World& world) override {
    std::vector<messages::Message> out;
    if (epoch_ >= 0 && !beacon_timers_) {
      beacon_timers_ = true;  // beacon collection ends when the network first falls quiet
      for (const auto& r : team_) out.push_back(EncodeTimer(r.id, epoch_, 0));
      return out;
    }
    if (rounds_ && epoch_ >= 0 && round_ <= *rounds_) {
      for (const auto& r : team_) {
        if (static_cast<const RobotAgent&>(world.agent(r.id)).finished()) continue;
        out.push_back(round_ < *rounds_ ? EncodeTimer(r.id, epoch_, round_ + 1) : EncodeDeadline(r.id, epoch_));
      }
      if (!out.empty()) {
        ++round_;
        return out;
      }
    }
    round_ = 0;
    beacon_timers_ = false;
    if (++epoch_ >= epochs_) return {};
    for (const auto& r : team_) out.push_back(EncodeTick(r.id, TickInput{.epoch = epoch_, .estimate = r.position, .rho = r.rho}));
    return out;
  }
  void AppendState(std::string* out) const override {
    out->push_back(static_cast<char>(epoch_));
    out->push_back(static_cast<char>(round_));
    out->push_back(static_cast<char>(beacon_timers_ ? 1 : 0));
  }

 private:
  std::vector<geometry::RobotEstimate> team_;
  int epochs_;
  double range_;
  std::optional<int> rounds_;
  int epoch_ = -1;
  int round_ = 0;
  bool beacon_timers_ = false;
};

/// A world of robot agents (Config(id, range), tracking with `phd` when given) on a TeamDriver.
inline network::World MakeTeamWorld(const std::vector<geometry::RobotEstimate>& team, int epochs, double range,
                                    std::shared_ptr<const agent::PhdContext> phd, std::optional<int> timer_rounds) {
  std::vector<std::unique_ptr<agent::Agent>> agents;
  for (const auto& r : team) {
    RobotConfig c = Config(r.id, range);
    c.phd = phd;
    agents.push_back(std::make_unique<RobotAgent>(std::move(c)));
  }
  return network::World(std::move(agents), std::make_unique<TeamDriver>(team, epochs, range, timer_rounds));
}

/// Hands `robot` (id 0, not tracking) a whole epoch `epoch` at `self` in which it hears the
/// beacons and cells (kSquare) of `peers`, and its beacon timer: afterwards it expects them.
inline void HearEpoch(RobotAgent& robot, int epoch, geometry::Vec2 self, const std::vector<geometry::RobotEstimate>& peers) {
  (void)robot.OnTick(EncodeTick(robot.id(), TickInput{.epoch = epoch, .estimate = self, .rho = 0.2}));
  for (const auto& p : peers) {
    messages::Message beacon = agent::MakeMessage(messages::Kind::kBeacon, p.id, robot.id(), epoch);
    beacon.values = {p.position.x(), p.position.y(), p.rho};
    (void)robot.OnMessage(beacon);
  }
  (void)robot.OnTick(EncodeTimer(robot.id(), epoch, 0));
  for (const auto& p : peers) (void)robot.OnMessage(agent::MakeMessage(messages::Kind::kCell, p.id, robot.id(), epoch, {}, kSquare));
}

/// The robot agent `id` of a world of robot agents.
inline const RobotAgent& Robot(const network::World& world, int id) { return static_cast<const RobotAgent&>(world.agent(id)); }

}  // namespace cuvtrack::robot::test
