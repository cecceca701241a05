// The closed loop under the link-level fault model (network/faults.h): bursty loss, lossy
// links in one direction, and messages that arrive epochs late. Every in-loop property is
// checked every epoch; none may fail, and a run never blocks.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "core/robot/robot_agent.h"
#include "harness/network/explorer.h"
#include "harness/network/faults.h"
#include "harness/network/run.h"
#include "harness/sim/closed_loop.h"
#include "harness/sim/test/small_scenarios.h"

namespace cuvtrack::sim {
namespace {

using test::FaultyTrial;
using test::SmallTracking;

TEST(NetworkFaults, BurstyAsymmetricAndLateLinksKeepEveryClaim) {
  const std::string spec = "burst=0.02:0.3,link=0>1:0.5+1>0:0,late=0.05@1";
  std::int64_t degraded = 0;
  std::int64_t resent = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    // Without retransmission the losses reach the degraded path; with it they are pulled again.
    const TrialResult without = FaultyTrial(spec, seed, R"({"retransmit": 0})");
    const TrialResult with = FaultyTrial(spec, seed);
    for (const TrialResult* r : {&without, &with}) {
      for (const network::Finding& f : r->findings) ADD_FAILURE() << "seed " << seed << ": " << f.property << ": " << f.detail;
      EXPECT_GT(r->fault_steps, 0);
      EXPECT_EQ(r->epochs_checked, 7);
    }
    degraded += without.degraded_epochs;
    resent += with.resent_messages;
  }
  EXPECT_GT(degraded, 0) << "the faults must reach the protocol, or this test checks nothing";
  EXPECT_GT(resent, 0);
  const TrialResult a = FaultyTrial(spec, 2);
  const TrialResult b = FaultyTrial(spec, 2);
  EXPECT_EQ(a.ospa_series, b.ospa_series);
  EXPECT_EQ(a.fault_steps, b.fault_steps);
  EXPECT_EQ(a.metrics.deliveries, b.metrics.deliveries);
}

// Late messages reach the robots in a later epoch, where they are counted stale, and the run
// replays step for step from its schedule (as `cuv replay` does from a trace).
TEST(NetworkFaults, LateMessagesArriveStaleAndReplay) {
  const network::FaultSpec spec = network::ParseFaultSpec("late=0.1@2");
  network::Model model = BuildClosedLoopModel(SmallTracking(), 4, spec);
  network::ConfigureWorld(spec, &model.initial);
  network::RandomPolicy policy(6);
  network::FaultInjector faults(spec, 6);
  const network::RunOutcome run = network::RunWithPolicy(model, policy, &faults, 1'000'000);
  EXPECT_FALSE(run.failed()) << network::DescribeFailure(run);
  int lates = 0;
  for (const network::TraceEntry& e : run.trace) lates += e.action == network::Action::kLate ? 1 : 0;
  EXPECT_GT(lates, 0);
  network::World world = model.initial;
  for (const network::Step& step : run.schedule) (void)world.Apply(step);
  std::int64_t stale = 0;
  for (const auto& agent : world.agents()) stale += dynamic_cast<const robot::RobotAgent&>(*agent).stale_messages();
  EXPECT_GT(stale, 0) << "a late message belongs to a past epoch";
  EXPECT_EQ(network::Replay(model, run.schedule, /*strict=*/true, 1'000'000).trace, run.trace);
}

}  // namespace
}  // namespace cuvtrack::sim
