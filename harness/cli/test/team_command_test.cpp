#include "harness/cli/team_command.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "harness/sim/recorded_run.h"
#include "onboard/team_file.h"

namespace cuvtrack::cli {
namespace {

const std::string kScenarios = std::string(CUV_EXAMPLES_DIR) + "/..";

void ExpectSameConfig(const robot::RobotConfig& a, const robot::RobotConfig& b) {
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.environment->polygon(), b.environment->polygon());
  EXPECT_EQ(a.method, b.method);
  EXPECT_EQ(a.b_buffer, b.b_buffer);
  EXPECT_EQ(a.comm_range, b.comm_range);
  EXPECT_EQ(a.max_rho, b.max_rho);
  EXPECT_EQ(a.motion.gain, b.motion.gain);
  EXPECT_EQ(a.motion.max_speed, b.motion.max_speed);
  EXPECT_EQ(a.motion.time_step, b.motion.time_step);
  EXPECT_EQ(a.motion.b_buffer, b.motion.b_buffer);
  EXPECT_EQ(a.motion.deadlock_step, b.motion.deadlock_step);
  EXPECT_EQ(a.motion.arrival_tolerance, b.motion.arrival_tolerance);
  EXPECT_EQ(a.goal, b.goal);
  ASSERT_EQ(a.phd == nullptr, b.phd == nullptr);
  if (a.phd) EXPECT_EQ(onboard::FormatTeamFile(onboard::TeamFile{.tracking = a.phd->params}), onboard::FormatTeamFile(onboard::TeamFile{.tracking = b.phd->params}));
  EXPECT_EQ(a.density_sigma, b.density_sigma);
  EXPECT_EQ(a.density_cutoff_sigmas, b.density_cutoff_sigmas);
  EXPECT_EQ(a.degrade_on_deadline, b.degrade_on_deadline);
  EXPECT_EQ(a.stale_beacon_epochs, b.stale_beacon_epochs);
  EXPECT_EQ(a.retransmit, b.retransmit);
}

// The robots of the team file are the robots `cuv run` simulates, value for value, for each task.
TEST(TeamCommand, WritesTheRobotsTheClosedLoopRuns) {
  for (const char* name : {"hardware_4x4.json", "fig7_antipodal.json", "fig9_coverage.json", "swarm_1000.json"}) {
    SCOPED_TRACE(name);
    const std::string path = kScenarios + "/" + name;
    std::ostringstream out, err;
    ASSERT_EQ(RunTeam(TeamOptions{.scenario_path = path}, out, err), kExitOk) << err.str();
    const std::vector<robot::RobotAgent> robots = onboard::MakeTeamRobots(onboard::ParseTeamFile(out.str()));
    const std::vector<std::unique_ptr<agent::Agent>> simulated = sim::MakeTeamAgents(sim::ReadSimScenario(path));
    ASSERT_EQ(robots.size(), simulated.size());
    for (std::size_t k = 0; k < robots.size(); ++k) {
      ExpectSameConfig(robots[k].config(), dynamic_cast<const robot::RobotAgent&>(*simulated[k]).config());
    }
  }
}

TEST(TeamCommand, WritesAtomicallyAndRefusesBadScenarios) {
  const std::filesystem::path out_path = std::filesystem::temp_directory_path() / "cuvtrack_team_command_test.json";
  std::ostringstream out, err;
  ASSERT_EQ(RunTeam(TeamOptions{.scenario_path = kScenarios + "/hardware_4x4.json", .out_path = out_path.string()}, out, err), kExitOk);
  EXPECT_TRUE(out.str().empty());
  EXPECT_EQ(onboard::ReadTeamFile(out_path.string()).team_size(), 4);
  std::filesystem::remove(out_path);
  std::ostringstream out2, err2;
  EXPECT_EQ(RunTeam(TeamOptions{.scenario_path = "/nonexistent.json"}, out2, err2), kExitBadInput);
  EXPECT_NE(err2.str().find("/nonexistent.json"), std::string::npos) << err2.str();
  EXPECT_TRUE(out2.str().empty());
}

}  // namespace
}  // namespace cuvtrack::cli
