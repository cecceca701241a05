// Every in-loop check is checked: each property counts what it examined, a property that
// examined nothing where the run's world gave it something is a finding, and each fires on a
// robot that is unsafe on purpose (robot::SeededBug). Properties with their negative test
// elsewhere: deadlock_free (ClosedLoopFaults.ThePaperProtocolDeadlocksUnderOneDrop),
// epochs_progress (TimerChoices.FindARobotThatEndsCollectionOnAnyTimer), silent_bounds,
// gone_obstacle_clear and regather_converges (silent_peers_test.cpp).
#include <algorithm>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "harness/network/faults.h"
#include "harness/sim/closed_loop.h"
#include "harness/network/phd_model.h"
#include "harness/sim/loop_examined.h"
#include "harness/sim/silence_oracle.h"
#include "harness/sim/test/small_scenarios.h"

namespace cuvtrack::sim {
namespace {

using robot::SeededBug;

int Count(const TrialResult& r, const std::string& property) {
  return static_cast<int>(std::count_if(r.findings.begin(), r.findings.end(), [&](const network::Finding& f) { return f.property == property; }));
}

TrialResult Checked(const SimScenario& s, SeededBug bug = SeededBug::kNone) {
  TrialOptions options;
  options.record_frames = false;
  options.check_oracle = true;
  options.seeded_bug = bug;
  return RunTrial(s, options);
}

bool Contains(const std::vector<std::string>& names, const char* name) { return std::find(names.begin(), names.end(), name) != names.end(); }

TEST(LoopChecks, EveryPropertyReportsWhatItExamined) {
  const SimScenario s = test::SmallTracking();
  const TrialResult r = Checked(s);
  for (const network::Finding& f : r.findings) ADD_FAILURE() << f.property << ": " << f.detail;
  for (const std::string& p : LoopPropertyNames()) EXPECT_TRUE(r.examined.contains(p)) << p << " reports no count";
  const std::vector<std::string> must = PropertiesThatMustExamine(s, {}, StepCount(s));
  for (const std::string& p : must) EXPECT_GT(r.examined.at(p), 0) << p;
  // Without faults every robot plans in its CAR but for empty ones: at most every pair of
  // every epoch after the first, and most of them.
  const int n = s.robots.count, pairs = n * (n - 1) / 2 * StepCount(s);
  EXPECT_LE(r.examined.at(kCarSeparation), pairs);
  EXPECT_GT(2 * r.examined.at(kCarSeparation), pairs);
  // One cuv_coverage look per robot and epoch, steps 0 … T.
  EXPECT_EQ(r.examined.at(kCuvCoverage), n * (StepCount(s) + 1));
}

// Pairs of robots whose commands of the last epoch both came from a CAR (the frame of step t
// carries the mode of the command decided at t − 1; a held or CAR-less robot is in
// kNoSafeRegion), and the steps in which some robot was not.
std::pair<std::int64_t, int> PairsThatPlanned(const TrialResult& r) {
  std::int64_t pairs = 0;
  int held_steps = 0;
  for (std::size_t t = 1; t < r.frames.size(); ++t) {
    const std::vector<RobotFrame>& robots = r.frames[t].robots;
    const auto planned = [&](std::size_t k) { return robots[k].mode != control::MotionMode::kNoSafeRegion; };
    bool held = false;
    for (std::size_t a = 0; a < robots.size(); ++a) {
      held = held || !planned(a);
      for (std::size_t b = a + 1; b < robots.size(); ++b) pairs += planned(a) && planned(b) ? 1 : 0;
    }
    held_steps += held ? 1 : 0;
  }
  return {pairs, held_steps};
}

// Under loss without retransmission some robot holds in many epochs; the other pairs are still examined (a gate on the
// whole team's plans skipped those epochs, finding 20's check examined almost nothing here).
TEST(LoopChecks, CarSeparationExaminesEveryPairThatPlannedWhileOthersHold) {
  int held_steps = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const TrialResult r = test::FaultyTrial("drop=0.02", seed, R"({"retransmit": 0})");
    const auto [pairs, held] = PairsThatPlanned(r);
    held_steps += held;
    EXPECT_GT(pairs, 0) << "seed " << seed;
    EXPECT_GE(r.examined.at(kCarSeparation), pairs) << "seed " << seed;
  }
  EXPECT_GT(held_steps, 0) << "no robot held: this test would not tell a per-pair gate from a team-wide one";
}

TEST(LoopChecks, APropertyThatExaminedNothingIsAFinding) {
  const std::vector<std::string> must = {kCarSeparation, kSilenceBound};
  const std::vector<network::Finding> none = UnexaminedFindings(must, {{kCarSeparation, 0}});
  ASSERT_EQ(none.size(), 2u);
  EXPECT_EQ(none[0].property, kCarSeparation);
  EXPECT_NE(none[0].detail.find("robot_pairs"), std::string::npos) << none[0].detail;
  EXPECT_EQ(none[1].property, kSilenceBound);
  EXPECT_TRUE(UnexaminedFindings(must, {{kCarSeparation, 3}, {kSilenceBound, 1}}).empty());
}

TEST(LoopChecks, TheWorldAloneSaysWhatMustBeExamined) {
  const SimScenario s = test::SmallTracking();
  const std::vector<std::string> clean = PropertiesThatMustExamine(s, {}, 6);
  for (const char* p : {kCarSeparation, kCellsMatchCentralized, kCuvCoverage, network::kPhdMatchesCentralized, network::kNoDoubleCounting}) {
    EXPECT_TRUE(Contains(clean, p)) << p;
  }
  EXPECT_FALSE(Contains(clean, kSilenceBound));
  const std::vector<std::string> crash = PropertiesThatMustExamine(s, network::ParseFaultSpec("crash=2@2"), 8);
  for (const char* p : {kSilenceBound, kSilentBounds, kGoneObstacleClear, kCrashCoverage}) EXPECT_TRUE(Contains(crash, p)) << p;
  // A crash in the last epoch leaves nothing to bound for long; a lossy link promises nothing.
  EXPECT_FALSE(Contains(PropertiesThatMustExamine(s, network::ParseFaultSpec("crash=2@7"), 8), kGoneObstacleClear));
  EXPECT_FALSE(Contains(PropertiesThatMustExamine(s, network::ParseFaultSpec("drop=0.1"), 8), kCarSeparation));
}

// The silence bound, from the world's numbers: grown by age while stale, the larger of the
// crash bound and the last stale ball once gone.
TEST(LoopChecks, TheSilenceBoundGrowsWithAgeAndTakesTheLargerBoundWhenGone) {
  const SilenceModel m{.step = 2.0, .buffer = 0.5, .silent_epochs = 2};
  const geometry::RobotEstimate last{3, {1.0, 2.0}, 0.4};
  EXPECT_DOUBLE_EQ(SilenceBound(last, 1, m).rho, 0.4 + 2.5);
  EXPECT_DOUBLE_EQ(SilenceBound(last, 2, m).rho, 0.4 + 5.0);
  EXPECT_DOUBLE_EQ(SilenceBound(last, 5, m).rho, 0.4 + 5.0);  // ≥ 3·0.4 + 2
  const geometry::RobotEstimate fat{3, {1.0, 2.0}, 3.0};
  EXPECT_DOUBLE_EQ(SilenceBound(fat, 3, m).rho, 9.0 + 2.0);  // ≥ 3 + 5
  EXPECT_TRUE(BallHolds({0, {0.0, 0.0}, 2.0}, {0, {1.0, 0.0}, 1.0}));
  EXPECT_FALSE(BallHolds({0, {0.0, 0.0}, 2.0}, {0, {1.0, 0.0}, 1.01}));
}

// ---- negative tests: each property fires on a robot that is unsafe on purpose ----

// Jumpy localization (steps up to 0.9 m) between crowded robots, as scenarios/small_buffer.json,
// but short; the world keeps its buffer b, the robots build their CARs without it.
SimScenario Crowded() {
  nlohmann::json d = nlohmann::json::parse(R"({
    "environment": {"width": 40, "height": 40}, "duration": 6, "time_step": 0.1, "seed": 4, "method": "cuv",
    "task": "density", "robots": {"count": 40, "placement": "boundary", "sigma": 0.3, "max_speed": 5},
    "localization": {"correlation": 0.5}, "density": {"components": 8, "sigma": 3, "max_speed": 5}})");
  return ParseSimScenarioJson(d);
}

TEST(LoopChecks, ABufferTooSmallBreaksCarSeparation) {
  const TrialResult safe = Checked(Crowded());
  EXPECT_EQ(Count(safe, kCarSeparation), 0);
  const TrialResult r = Checked(Crowded(), SeededBug::kBufferTooSmall);
  EXPECT_GT(Count(r, kCarSeparation), 0);
  EXPECT_GT(Count(r, kCellsMatchCentralized), 0);
}

// Robot k > 0 gets the cell of the lowest id it knows, which its true position is not in.
TEST(LoopChecks, ACellOfAnotherRobotLeavesTheTruthOutside) {
  EXPECT_GT(Count(Checked(test::SmallTracking(), SeededBug::kCellOfLowestId), kCuvCoverage), 0);
}

TEST(LoopChecks, ADroppedSupplierBreaksTheExchangeAndTheLedger) {
  const TrialResult r = Checked(test::SmallTracking(), SeededBug::kSupplierDropped);
  for (const char* p : {kExchangeSetsComplete, network::kParticlesConserved, network::kPhdMatchesCentralized, kMassAccounted}) {
    EXPECT_GT(Count(r, p), 0) << p;
  }
}

TEST(LoopChecks, TwoDesignatedHoldersAreDoubleCounting) {
  const TrialResult r = Checked(test::SmallTracking(), SeededBug::kDesignatesOverlaps);
  EXPECT_GT(Count(r, network::kNoDoubleCounting), 0);
}

// Faster robots make a silent robot's motion, and so any bound a robot breaks, larger.
TrialResult Silent(const std::string& spec, std::uint64_t seed, SeededBug bug = SeededBug::kNone) {
  return test::FaultyTrial(spec, seed, R"({"robots": {"max_speed": 2}, "duration": 8})", bug);
}

TEST(LoopChecks, TheSilenceBoundHoldsAndExaminesUnderPartitionsAndCrashes) {
  std::int64_t examined = 0;
  for (const char* spec : {"partition=0+1@2-3", "partition=0+1@1-5", "crash=2@2", "crash=4@1", "drop=0.05"}) {
    for (std::uint64_t seed = 1; seed <= 2; ++seed) {
      const TrialResult r = Silent(spec, seed);
      for (const network::Finding& f : r.findings) ADD_FAILURE() << spec << ", seed " << seed << ": " << f.property << ": " << f.detail;
      examined += r.examined.at(kSilenceBound);
    }
  }
  EXPECT_GT(examined, 0);
}

// How often `property` fired in the runs of `spec` with seeds 1 … `seeds`, every robot `bug`.
int Fired(const char* spec, int seeds, SeededBug bug, const char* property) {
  int fired = 0;
  for (int seed = 1; seed <= seeds; ++seed) fired += Count(Silent(spec, static_cast<std::uint64_t>(seed), bug), property);
  return fired;
}

// The same runs without the bug hold the bound (TheSilenceBoundHoldsAndExamines…).
TEST(LoopChecks, ABallGrownByOneEpochInsteadOfItsAgeIsCaught) {
  EXPECT_GT(Fired("partition=0+1@2-3", 2, SeededBug::kStaleBallOneEpochGrowth, kSilenceBound), 0);
}

TEST(LoopChecks, AnObstacleOfTheSmallerBoundIsCaught) { EXPECT_GT(Fired("crash=2@2", 2, SeededBug::kObstacleSmallerBound, kSilenceBound), 0); }

// A survivor that forgets the crashed robot keeps no ball for it: the silence bound names the
// missing ball, and gone_obstacle_clear, which looks only at the obstacles a robot reports,
// examines none where the crash promised some, and says so.
TEST(LoopChecks, AForgottenGoneRobotIsCaught) {
  EXPECT_GT(Fired("crash=2@2", 2, SeededBug::kGoneForgotten, kSilenceBound), 0);
  const TrialResult r = Silent("crash=2@2", 1, SeededBug::kGoneForgotten);
  EXPECT_EQ(r.examined.at(kGoneObstacleClear), 0);
  ASSERT_EQ(Count(r, kGoneObstacleClear), 1);
  const auto vacuous = std::find_if(r.findings.begin(), r.findings.end(), [](const network::Finding& f) { return f.property == kGoneObstacleClear; });
  EXPECT_NE(vacuous->detail.find("examined no gone_obstacles"), std::string::npos) << vacuous->detail;
}

// The crashed robot's obstacle carved out of what the survivors own: their cells no longer
// tile E, and none holds where the crashed robot stands.
TEST(LoopChecks, ASilentRobotShapingWhatTheSurvivorsOwnIsCaught) {
  EXPECT_GT(Fired("crash=2@2", 2, SeededBug::kSilentOwnsRegion, kCrashCoverage), 0);
}

// Copies of particles apart after a silence must agree again within kRegatherEpochs complete
// epochs. A robot that asks only whether the last robot it heard was silent before misses the
// others heard again; the unclean flag in their beacons hides it after a partition (the cut-off
// robots know they were cut), so it shows under loss, where a beacon lost one way leaves a robot
// that knows nothing of it. The same runs with the correct flag converge.
TEST(LoopChecks, ARegatherFlagFromTheLastRobotHeardIsCaught) {
  for (const char* spec : {"drop=0.2", "drop=0.3"}) {
    EXPECT_GT(Fired(spec, 30, SeededBug::kRegatherLastHeardOnly, kRegatherConverges), 0) << spec;
    EXPECT_EQ(Fired(spec, 30, SeededBug::kNone, kRegatherConverges), 0) << spec;
  }
}

}  // namespace
}  // namespace cuvtrack::sim
