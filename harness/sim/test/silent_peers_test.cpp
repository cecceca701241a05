// The safety of the silent-peer rules, checked against the world: a silent robot stays inside
// the ball its neighbours grew for it, a gone robot's obstacle holds it and no survivor's CAR
// comes near it, and the copies of every particle agree again after a silence. Each property
// examines something, and fires on a robot that breaks its bound on purpose.
#include <algorithm>
#include <iostream>

#include <gtest/gtest.h>

#include "harness/network/scheduler.h"
#include "harness/sim/closed_loop.h"
#include "harness/sim/test/small_scenarios.h"

namespace cuvtrack::sim {
namespace {

// Faster robots make a silent robot's motion, and so any bound it breaks, larger.
TrialResult RunSilent(const std::string& spec, std::uint64_t seed, robot::SeededBug bug = robot::SeededBug::kNone) {
  return test::FaultyTrial(spec, seed, R"({"robots": {"max_speed": 2}, "duration": 8})", bug);
}

int Count(const TrialResult& r, const char* property) {
  int n = 0;
  for (const network::Finding& f : r.findings) n += f.property == property ? 1 : 0;
  return n;
}

void ExpectNoFinding(const TrialResult& r, const std::string& label) {
  for (const network::Finding& f : r.findings) ADD_FAILURE() << label << ": " << f.property << ": " << f.detail;
}

// A partition long enough for the cut-off robots to be declared gone, a crash, and lossy links
// without retransmission: every bound holds, and each property examined something.
TEST(SilentPeers, TheBoundsHoldUnderPartitionsCrashesAndLoss) {
  std::int64_t balls = 0, obstacles = 0, regathers = 0;
  for (const char* spec : {"partition=0+1@2-3", "partition=0+1@1-5", "crash=2@2", "crash=4@1", "drop=0.05"}) {
    for (std::uint64_t seed = 1; seed <= 2; ++seed) {
      const TrialResult r = RunSilent(spec, seed);
      ExpectNoFinding(r, std::string(spec) + ", seed " + std::to_string(seed));
      balls += r.silent_balls_checked;
      obstacles += r.gone_obstacles_checked;
      regathers += r.regathers_checked;
    }
  }
  EXPECT_GT(balls, 0);
  EXPECT_GT(obstacles, 0);
  EXPECT_GT(regathers, 0);
}

TEST(SilentPeers, ABallNotGrownWithAgeIsCaught) {
  int fired = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) fired += Count(RunSilent("partition=0+1@2-3", seed, robot::SeededBug::kStaleBallNotGrown), kSilentBounds);
  EXPECT_GT(fired, 0);
}

TEST(SilentPeers, AnObstacleBelowTheCrashBoundIsCaught) {
  int fired = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const TrialResult r = RunSilent("crash=2@2", seed, robot::SeededBug::kObstacleUnderBound);
    fired += Count(r, kSilentBounds) + Count(r, kGoneObstacleClear);
  }
  EXPECT_GT(fired, 0);
}

// Finding 35: a CAR from the Voronoi cell alone reaches into a gone robot's obstacle, which
// plans nothing and so is not kept behind the bisector by Prop. 2.
TEST(SilentPeers, ACarNotCutClearOfAGoneObstacleIsCaught) {
  int fired = 0;
  for (std::uint64_t seed = 1; seed <= 2; ++seed) {
    const TrialResult r = RunSilent("crash=4@1", seed, robot::SeededBug::kCarIgnoresObstacles);
    fired += Count(r, kGoneObstacleClear);
    const auto first = std::find_if(r.findings.begin(), r.findings.end(), [](const network::Finding& f) { return f.property == kGoneObstacleClear; });
    if (seed == 1 && first != r.findings.end()) std::cout << "finding 35, uncut CAR: " << first->detail << "\n";
  }
  EXPECT_GT(fired, 0);
}

TEST(SilentPeers, ASkippedRegatherIsCaught) {
  int fired = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) fired += Count(RunSilent("partition=0+1@2-3", seed, robot::SeededBug::kRegatherSkipped), kRegatherConverges);
  EXPECT_GT(fired, 0);
}

}  // namespace
}  // namespace cuvtrack::sim
