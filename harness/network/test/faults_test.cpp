#include "harness/network/faults.h"

#include <gtest/gtest.h>

#include "harness/io/input_error.h"
#include "harness/network/run.h"
#include "harness/network/scheduler.h"
#include "harness/network/test/test_models.h"

namespace cuvtrack::network {
namespace {

TEST(FaultsTest, ParsesTheFaultGrammar) {
  const FaultSpec spec = ParseFaultSpec("drop=0.05,dup=0.01,delay=0.2");
  EXPECT_DOUBLE_EQ(spec.drop, 0.05);
  EXPECT_DOUBLE_EQ(spec.duplicate, 0.01);
  EXPECT_DOUBLE_EQ(spec.delay, 0.2);
  EXPECT_FALSE(spec.seed.has_value());
  EXPECT_EQ(ParseFaultSpec("seed=9").seed, 9u);
  EXPECT_FALSE(ParseFaultSpec("").any());
  EXPECT_THROW((void)ParseFaultSpec("drop=2"), std::invalid_argument);
  EXPECT_THROW((void)ParseFaultSpec("lose=0.1"), std::invalid_argument);
  // dup or delay at rate 1 never ends a run (issue 14: explore hung); 0.99 is the bound.
  EXPECT_THROW((void)ParseFaultSpec("dup=1"), io::InputError);
  EXPECT_THROW((void)ParseFaultSpec("delay=0.995"), io::InputError);
  EXPECT_DOUBLE_EQ(ParseFaultSpec("dup=0.99").duplicate, 0.99);
  EXPECT_DOUBLE_EQ(ParseFaultSpec("drop=1").drop, 1.0);
  EXPECT_THROW((void)ParseFaultSpec("drop=0x1"), io::InputError);
  EXPECT_THROW((void)ParseFaultSpec("drop=0.1,drop=0.1"), io::InputError);
  EXPECT_THROW((void)ParseFaultSpec("drop"), std::invalid_argument);
  EXPECT_THROW((void)ParseFaultSpec("drop=0.1x"), std::invalid_argument);
}

TEST(FaultsTest, ParsesPartitionAndCrash) {
  const FaultSpec spec = ParseFaultSpec("drop=0.05,partition=2+1@3-5,crash=4@2,seed=7");
  ASSERT_TRUE(spec.partition.has_value());
  EXPECT_EQ(spec.partition->robots, (std::vector<int>{1, 2}));
  EXPECT_EQ(spec.partition->first, 3);
  EXPECT_EQ(spec.partition->last, 5);
  ASSERT_TRUE(spec.crash.has_value());
  EXPECT_EQ(spec.crash->robot, 4);
  EXPECT_EQ(spec.crash->epoch, 2);
  EXPECT_EQ(FormatFaultSpec(spec), "drop=0.050000000000000003,partition=1+2@3-5,crash=4@2,seed=7");
  EXPECT_EQ(ParseFaultSpec(FormatFaultSpec(spec)).partition, spec.partition);
  EXPECT_TRUE(ParseFaultSpec("crash=0@0").any());
  // The cut: across the partition only while it holds, and everything to or from the crashed.
  EXPECT_TRUE(spec.Cut(1, 0, 3));
  EXPECT_TRUE(spec.Cut(0, 2, 5));
  EXPECT_FALSE(spec.Cut(1, 2, 4)) << "both inside";
  EXPECT_FALSE(spec.Cut(1, 0, 6)) << "healed";
  EXPECT_FALSE(spec.Cut(1, 0, 1)) << "not yet";
  EXPECT_FALSE(spec.Cut(4, 0, 1));
  EXPECT_TRUE(spec.Cut(4, 0, 2));
  EXPECT_TRUE(spec.Cut(0, 4, 9));
}

TEST(FaultsTest, RejectsBadFaultSpecsNamingTheProblem) {
  const auto message = [](const std::string& text) {
    try {
      (void)ParseFaultSpec(text);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message("drop=0.1,drop=0.2"), "--faults: key 'drop' given twice");
  EXPECT_EQ(message("drop= 0.1"), "--faults: drop ' 0.1' is not a number");
  EXPECT_EQ(message("drop=inf"), "--faults: drop 'inf' is not a number");
  EXPECT_EQ(message("drop=0x1"), "--faults: drop '0x1' is not a number");
  EXPECT_EQ(message("drop=0.1,"), "--faults: trailing ','");
  EXPECT_EQ(message("partition=1+2@5-3"), "--faults: partition '1+2@5-3' ends before it starts");
  EXPECT_EQ(message("partition=1+1@1-3"), "--faults: partition '1+1@1-3' repeats a robot");
  EXPECT_EQ(message("partition=1+2"), "--faults: partition '1+2' is not ROBOT+ROBOT...@FIRST-LAST");
  EXPECT_EQ(message("partition=1+x@1-2"), "--faults: partition robot 'x' is not a non-negative integer");
  EXPECT_EQ(message("crash=3"), "--faults: crash '3' is not ROBOT@EPOCH");
  EXPECT_EQ(message("crash=3@-1"), "--faults: crash epoch '-1' is not a non-negative integer");
  EXPECT_EQ(message("seed="), "--faults: seed '' is not an unsigned integer");
  EXPECT_EQ(message("loss=0.1"), "--faults: unknown key 'loss' (expected drop, dup, delay, partition, crash, seed)");
}

TEST(FaultsTest, InjectorDropsWhatCrossesTheCut) {
  const Model model = BuildModel(testing::LineScenario("sequential", {{0, 1, 2}, {0, 1, 2}, {0, 1, 2}}));
  FaultInjector faults(ParseFaultSpec("crash=1@0"), 3);
  RandomPolicy policy(5);
  const RunOutcome run = RunWithPolicy(model, policy, &faults, 10000);
  int drops = 0;
  for (const TraceEntry& e : run.trace) {
    const bool crashed = e.from == 1 || e.to == 1;
    if (e.from == messages::kHarnessId) {
      EXPECT_EQ(e.action, Action::kDeliver) << "harness messages are never faulted";
    } else {
      EXPECT_EQ(e.action, crashed ? Action::kDrop : Action::kDeliver) << e.from << ">" << e.to;
      drops += crashed ? 1 : 0;
    }
  }
  EXPECT_GT(drops, 0);
}

}  // namespace
}  // namespace cuvtrack::network
