// The two ways a node's agent is set up: from a team file (the robot) and from a protocol
// scenario (cuvtrack_protocol_node), and the team file the robot-side tests run on.
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "harness/sim/scenario_team.h"
#include "onboard/team_file.h"
#include "turtlebot3/protocol_bridge.h"
#include "turtlebot3/robot_bridge.h"

namespace cuvtrack::tb3 {
namespace {

const std::string kScenario = std::string(CUVTRACK_SOURCE_DIR) + "/scenarios/hardware_4x4.json";
const std::string kTeamFile = std::string(CUVTRACK_TB3_TEST_DATA) + "/hardware_4x4_team.json";
const std::string kProtocolScenario = std::string(CUVTRACK_SOURCE_DIR) + "/scenarios/deadlock_sequential_paper.json";

std::string Text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The robot-side tests (tb3_robot_test, also on aarch64) read a copy of the team file: it must
// be what `cuv team scenarios/hardware_4x4.json` writes today.
TEST(NodeSetup, TheRobotTestsTeamFileIsTheScenariosTeamFile) {
  EXPECT_EQ(Text(kTeamFile), onboard::FormatTeamFile(sim::TeamFileOf(sim::ReadSimScenario(kScenario))))
      << "regenerate: cuv team scenarios/hardware_4x4.json --out turtlebot3/test/data/hardware_4x4_team.json";
}

TEST(NodeSetup, EachNodeRefusesTheOthersDocument) {
  BridgeSettings robot;
  robot.config = kScenario;  // a simulation scenario is no team file
  EXPECT_THROW(static_cast<void>(MakeRobotBridge(robot)), onboard::TeamFileError);
  BridgeSettings protocol;
  protocol.config = kTeamFile;  // a team file is no protocol scenario
  EXPECT_THROW(static_cast<void>(MakeProtocolBridge(protocol)), std::invalid_argument);
  protocol.config = kProtocolScenario;
  EXPECT_EQ(MakeProtocolBridge(protocol)->team_size(), 4);
  protocol.id = 4;
  EXPECT_THROW(static_cast<void>(MakeProtocolBridge(protocol)), std::invalid_argument);
}

}  // namespace
}  // namespace cuvtrack::tb3
