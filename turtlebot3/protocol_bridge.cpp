#include "turtlebot3/protocol_bridge.h"

#include <stdexcept>

#include "harness/network/strict_json.h"
#include "harness/sim/recorded_run.h"
#include "turtlebot3/bridge_agent.h"

namespace cuvtrack::tb3 {

std::unique_ptr<RobotBridge> MakeProtocolBridge(const BridgeSettings& settings) {
  nlohmann::json document;
  std::vector<std::unique_ptr<agent::Agent>> team;
  try {
    document = network::ParseStrictJson(network::ReadTextFile(settings.config));
    if (document.is_object() && (document.contains("task") || document.contains("cuv_team"))) {
      throw std::invalid_argument("a robot team, not a protocol scenario: run cuvtrack_node with its team file (cuv team)");
    }
    team = sim::MakeTeamAgents(document);
  } catch (const std::exception& e) {
    throw std::invalid_argument(settings.config + ": " + e.what());
  }
  if (settings.id < 0 || settings.id >= static_cast<int>(team.size())) throw std::invalid_argument("robot id outside the team");
  auto member = std::make_unique<BridgeAgent>();
  member->team_size = static_cast<int>(team.size());
  member->agent = std::move(team[static_cast<std::size_t>(settings.id)]);
  member->document = std::move(document);
  return std::make_unique<RobotBridge>(std::move(member), settings);
}

}  // namespace cuvtrack::tb3
