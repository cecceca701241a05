// The closed loop under the fault model: drops, duplicates, delays, a partition and a crash.
// Every in-loop property is checked every epoch; none may fail, and a run never blocks.
#include <gtest/gtest.h>

#include "harness/network/explorer.h"
#include "harness/network/scheduler.h"
#include "harness/network/strict_json.h"
#include "harness/sim/closed_loop.h"
#include "harness/sim/test/small_scenarios.h"

namespace cuvtrack::sim {
namespace {

using test::FaultyTrial;
using test::SmallTracking;

void ExpectNoFinding(const TrialResult& r, const std::string& label) {
  for (const network::Finding& f : r.findings) ADD_FAILURE() << label << ": " << f.property << ": " << f.detail;
}

// Without retransmission every loss reaches the degraded path.
TEST(ClosedLoopFaults, LossyLinksDegradeEpochsAndKeepEveryClaim) {
  std::int64_t degraded = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const TrialResult r = FaultyTrial("drop=0.03,dup=0.03,delay=0.1", seed, R"({"retransmit": 0})");
    ExpectNoFinding(r, "seed " + std::to_string(seed));
    EXPECT_GT(r.fault_steps, 0);
    EXPECT_EQ(r.epochs_checked, 7);
    degraded += r.degraded_epochs;
  }
  EXPECT_GT(degraded, 0) << "the faults must reach the protocol, or this test checks nothing";
}

// With retransmission (the default) the same links lose nothing for good: the timer rounds pull
// every lost message again, no epoch degrades, and every claim holds, the PHD bit for bit.
TEST(ClosedLoopFaults, RetransmissionRecoversWhatLossyLinksLose) {
  std::int64_t degraded = 0;
  std::int64_t without = 0;
  std::int64_t resent = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const TrialResult r = FaultyTrial("drop=0.03,dup=0.03,delay=0.1", seed);
    ExpectNoFinding(r, "seed " + std::to_string(seed));
    EXPECT_EQ(r.epochs_checked, 7);
    degraded += r.degraded_epochs;
    resent += r.resent_messages;
    without += FaultyTrial("drop=0.03,dup=0.03,delay=0.1", seed, R"({"retransmit": 0})").degraded_epochs;
  }
  EXPECT_GT(resent, 0) << "the faults must reach the protocol, or this test checks nothing";
  EXPECT_GT(without, 0);
  EXPECT_EQ(degraded, 0) << "against " << without << " degraded robot-epochs without retransmission";
}

TEST(ClosedLoopFaults, TheSameSeedGivesTheSameRun) {
  const TrialResult a = FaultyTrial("drop=0.05,dup=0.02", 3);
  const TrialResult b = FaultyTrial("drop=0.05,dup=0.02", 3);
  EXPECT_EQ(a.ospa_series, b.ospa_series);
  EXPECT_EQ(a.fault_steps, b.fault_steps);
  EXPECT_EQ(a.degraded_epochs, b.degraded_epochs);
  EXPECT_EQ(a.metrics.deliveries, b.metrics.deliveries);
}

TEST(ClosedLoopFaults, ACrashedRobotStopsAndTheSurvivorsCoverItsRegion) {
  const TrialResult r = FaultyTrial("crash=2@2", 1);
  ExpectNoFinding(r, "crash");
  ASSERT_EQ(r.frames.size(), 7u);
  // It never moves again after its last command (epoch 1's moved it into frame 2).
  for (std::size_t t = 3; t < r.frames.size(); ++t) EXPECT_EQ(r.frames[t].robots[2].truth, r.frames[2].robots[2].truth) << t;
}

TEST(ClosedLoopFaults, APartitionHealsAndTheFilterReconverges) {
  const TrialResult r = FaultyTrial("partition=0+1@2-3", 1);
  ExpectNoFinding(r, "partition");
  EXPECT_GT(r.max_divergence, 0.0) << "the cut loses prior particles";
  // Epochs 2 and 3 are one episode: it either reconverged (and says after how many epochs) or
  // is still open at the end of the run.
  EXPECT_EQ(r.reconvergence_epochs.size() + static_cast<std::size_t>(r.unconverged), 1u);
  for (const int k : r.reconvergence_epochs) EXPECT_GE(k, 1);
}

TEST(ClosedLoopFaults, FaultsNamingAbsentRobotsAreBadInput) {
  // Set in the scenario past its parser (as a caller holding a FaultSpec could): the trial
  // still refuses them.
  SimScenario scenario = SmallTracking();
  scenario.faults = network::ParseFaultSpec("crash=9@1");
  EXPECT_THROW((void)RunTrial(scenario), network::ScenarioError);
  scenario.faults = network::ParseFaultSpec("partition=1+5@1-2");
  EXPECT_THROW((void)RunTrial(scenario), network::ScenarioError);
}

// The price of the paper's reliable-link assumption: as printed (timeout "wait"), one lost
// message stops the loop, and the shrunk schedule needs exactly that one drop.
TEST(ClosedLoopFaults, ThePaperProtocolDeadlocksUnderOneDrop) {
  network::ExploreOptions options;
  options.strategy = network::Strategy::kRandom;
  options.schedules = 5;
  options.faults = network::ParseFaultSpec("drop=0.002");
  // The protocol as printed: no deadline and no retransmission.
  const SimScenario paper = SmallTracking(R"({"timeout": "wait", "retransmit": 0})");
  const network::ExploreResult result = network::Explore(BuildClosedLoopModel(paper, 2, options.faults), options);
  ASSERT_FALSE(result.deadlocks.empty());
  const network::Report& r = result.deadlocks.front();
  ASSERT_EQ(r.faults.size(), 1u) << r.detail;
  EXPECT_EQ(r.faults.front().action, network::Action::kDrop);
  // The same drops with the degrading protocol: no deadlock, nothing violated.
  const network::ExploreResult degrading = network::Explore(BuildClosedLoopModel(SmallTracking(), 2, options.faults), options);
  EXPECT_TRUE(degrading.deadlocks.empty());
  for (const network::Report& v : degrading.violations) ADD_FAILURE() << v.property << ": " << v.detail;
  // Retransmission alone, still without a deadline, pulls the dropped message again.
  const network::ExploreResult repaired = network::Explore(BuildClosedLoopModel(SmallTracking(R"({"timeout": "wait"})"), 2, options.faults), options);
  EXPECT_TRUE(repaired.deadlocks.empty());
  for (const network::Report& v : repaired.violations) ADD_FAILURE() << v.property << ": " << v.detail;
}

}  // namespace
}  // namespace cuvtrack::sim
