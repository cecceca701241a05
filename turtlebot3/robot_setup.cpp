// MakeRobotBridge: the robot node's agent from its team file (nothing of the harness).
#include <stdexcept>

#include "onboard/team_file.h"
#include "turtlebot3/bridge_agent.h"
#include "turtlebot3/robot_bridge.h"

namespace cuvtrack::tb3 {

std::unique_ptr<RobotBridge> MakeRobotBridge(const BridgeSettings& settings) {
  const onboard::TeamFile team = onboard::ReadTeamFile(settings.config);
  const onboard::TeamModels models = onboard::MakeTeamModels(team);
  auto member = std::make_unique<BridgeAgent>();
  member->agent = std::make_unique<robot::RobotAgent>(onboard::MakeRobotConfig(team, models, settings.id));
  member->team_size = team.team_size();
  member->time_step = team.time_step;
  member->confidence = team.confidence_c;
  member->max_speed = team.max_speed;
  member->document = onboard::TeamFileJson(team);
  return std::make_unique<RobotBridge>(std::move(member), settings);
}

}  // namespace cuvtrack::tb3
