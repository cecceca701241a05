#pragma once
/// @file
/// The small team and models the robot tests share.

#include <memory>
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

/// The robot agent `id` of a world of robot agents.
inline const RobotAgent& Robot(const network::World& world, int id) { return static_cast<const RobotAgent&>(world.agent(id)); }

}  // namespace cuvtrack::robot::test
