#include "harness/sim/trial.h"

#include <string>

#include <gtest/gtest.h>

#include "harness/sim/test/small_scenarios.h"

namespace cuvtrack::sim {
namespace {

// Four robots for 8 steps (seed 3) of the shared small tracking scenario.
SimScenario SmallTracking(const std::string& extra = "{}") {
  nlohmann::json patch = nlohmann::json::parse(R"({"duration": 8, "seed": 3, "robots": {"count": 4}})");
  patch.merge_patch(nlohmann::json::parse(extra));
  return test::SmallTracking(patch.dump());
}

TEST(RunTrial, DistributedFilterInTheLoopMatchesTheCentralizedOracleBitwise) {
  TrialOptions options;
  options.check_oracle = true;
  const TrialResult r = RunTrial(SmallTracking(), options);
  ASSERT_TRUE(r.metrics.oracle_mismatches.has_value());
  EXPECT_EQ(*r.metrics.oracle_mismatches, 0);
  EXPECT_EQ(r.frames.size(), 9u);
  EXPECT_EQ(r.ospa_series.size(), 8u);
  ASSERT_TRUE(r.metrics.messages_per_robot_step.has_value());
  EXPECT_GT(*r.metrics.messages_per_robot_step, 0.0);
}

// A scenario's "faults" reach the trial (as a sweep axis over "faults" needs); the scenario is
// the one place they are held, so replacing them there (as `cuv run --faults` does) removes them.
TEST(RunTrial, TheScenariosFaultsApplyUnlessReplacedInTheScenario) {
  // Without retransmission, so that the drops reach the degraded path.
  SimScenario s = SmallTracking(R"({"faults": "drop=0.3", "retransmit": 0})");
  const TrialResult from_file = RunTrial(s);
  EXPECT_GT(from_file.degraded_epochs, 0);
  EXPECT_GT(from_file.fault_steps, 0);
  s.faults = network::FaultSpec{};
  const TrialResult replaced = RunTrial(s);
  EXPECT_EQ(replaced.degraded_epochs, 0);
  EXPECT_EQ(replaced.fault_steps, 0);
}

// "retransmit" reaches the robots: the same drops with timer rounds are pulled again.
TEST(RunTrial, TheScenariosRetransmitRoundsReachTheRobots) {
  const TrialResult none = RunTrial(SmallTracking(R"({"faults": "drop=0.3", "retransmit": 0})"));
  const TrialResult some = RunTrial(SmallTracking(R"({"faults": "drop=0.3", "retransmit": 32})"));
  EXPECT_EQ(none.timer_rounds, 0);
  EXPECT_EQ(none.pulls, 0);
  EXPECT_GT(some.timer_rounds, 0);
  EXPECT_GT(some.pulls, 0);
  EXPECT_GT(some.resent_messages, 0);
  EXPECT_LT(some.degraded_epochs, none.degraded_epochs);
}

// One run reports OSPA with both extractions; metrics.extraction picks which one ospa_mean is,
// and does not change the run itself.
TEST(RunTrial, OspaIsReportedWithBothExtractionsAndTheScenarioPicksTheMain) {
  const TrialMetrics maxima = RunTrial(SmallTracking()).metrics;
  const TrialMetrics rounded = RunTrial(SmallTracking(R"({"metrics": {"extraction": "rounded_mass"}})")).metrics;
  ASSERT_TRUE(maxima.ospa_mean_local_maxima && maxima.ospa_mean_rounded_mass && maxima.target_count_error_mean);
  EXPECT_EQ(*maxima.ospa_mean, *maxima.ospa_mean_local_maxima);
  EXPECT_EQ(*rounded.ospa_mean, *rounded.ospa_mean_rounded_mass);
  EXPECT_EQ(*rounded.ospa_mean_local_maxima, *maxima.ospa_mean_local_maxima);
  EXPECT_EQ(*rounded.ospa_mean_rounded_mass, *maxima.ospa_mean_rounded_mass);
  EXPECT_EQ(rounded.collisions.min_ball_gap, maxima.collisions.min_ball_gap);
  const nlohmann::json j = MetricsJson(SmallTracking(), maxima);
  EXPECT_TRUE(j.contains("ospa_mean_local_maxima") && j.contains("ospa_mean_rounded_mass") && j.contains("target_count_error_mean"));
}

TEST(RunTrial, SameSeedSameBytesOtherSeedOtherRun) {
  const SimScenario s = SmallTracking();
  const std::string a = MetricsJson(s, RunTrial(s).metrics).dump();
  const std::string b = MetricsJson(s, RunTrial(s).metrics).dump();
  EXPECT_EQ(a, b);
  SimScenario t = s;
  t.seed = 4;
  EXPECT_NE(MetricsJson(t, RunTrial(t).metrics).dump(), a);
}

TEST(RunTrial, TrueAndEstimatedPositionsStayWithinRho) {
  const TrialResult r = RunTrial(SmallTracking());
  for (const Frame& f : r.frames) {
    for (const RobotFrame& robot : f.robots) {
      ASSERT_LE((robot.truth - robot.estimate).norm(), robot.rho * (1 + 1e-12));
      ASSERT_TRUE(robot.truth.x() >= 0 && robot.truth.x() <= 16 && robot.truth.y() >= 0 && robot.truth.y() <= 12);
    }
  }
}

SimScenario Antipodal(const std::string& method) {
  nlohmann::json d = nlohmann::json::parse(R"({
    "environment": {"width": 20, "height": 20}, "duration": 60, "time_step": 0.1, "seed": 1,
    "task": "goals",
    "robots": {"placement": "explicit", "sigma": 0.1, "max_speed": 1,
               "positions": [[2, 10], [18, 10], [10, 2], [10, 18]],
               "goals": [[18, 10], [2, 10], [10, 18], [10, 2]]}})");
  d["method"] = method;
  return ParseSimScenarioJson(d);
}

TEST(RunTrial, AntipodalSwapWithCarReachesEveryGoalWithoutCollision) {
  const TrialResult r = RunTrial(Antipodal("cuv"));
  ASSERT_TRUE(r.metrics.reached_goals.has_value());
  EXPECT_EQ(*r.metrics.reached_goals, 4);
  EXPECT_EQ(r.metrics.collisions.ball_overlap_events, 0);
  EXPECT_GE(r.metrics.collisions.min_ball_gap, 0.0);
  EXPECT_GT(r.metrics.deadlock_avoidance_steps, 0);
}

TEST(RunTrial, AntipodalSwapWithoutUncertaintyAwarenessCollides) {
  // The baseline's cells ignore ρ: robots pass the centre with their balls overlapping.
  const TrialResult r = RunTrial(Antipodal("baseline"));
  EXPECT_GT(r.metrics.collisions.ball_overlap_events, 0);
}

}  // namespace
}  // namespace cuvtrack::sim
