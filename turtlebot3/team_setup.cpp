#include "turtlebot3/team_setup.h"

#include <stdexcept>

#include "harness/sim/recorded_run.h"

namespace cuvtrack::tb3 {

robot::RobotAgent MakeRobotAgent(const sim::SimScenario& scenario, int id) {
  if (id < 0 || id >= scenario.robots.count) throw std::invalid_argument("MakeRobotAgent: robot id outside the team");
  const std::vector<std::unique_ptr<agent::Agent>> agents = sim::MakeTeamAgents(scenario);
  return static_cast<const robot::RobotAgent&>(*agents[static_cast<std::size_t>(id)]);
}

}  // namespace cuvtrack::tb3
