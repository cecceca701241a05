#include "turtlebot3/team_setup.h"

#include <memory>
#include <stdexcept>

#include "harness/sim/closed_loop.h"

namespace cuvtrack::tb3 {

robot::RobotAgent MakeRobotAgent(const sim::SimScenario& scenario, int id) {
  if (id < 0 || id >= scenario.robots.count) throw std::invalid_argument("MakeRobotAgent: robot id outside the team");
  const sim::ClosedLoop loop(std::make_shared<const sim::SimScenario>(scenario), sim::LoopOptions{.record_frames = false, .checks = {}, .steps = std::nullopt, .progress = {}});
  const std::vector<std::unique_ptr<agent::Agent>> agents = loop.MakeAgents();
  return static_cast<const robot::RobotAgent&>(*agents[static_cast<std::size_t>(id)]);
}

}  // namespace cuvtrack::tb3
