#include "harness/network/scheduler.h"

#include <gtest/gtest.h>

#include "harness/network/run.h"
#include "harness/network/test/test_models.h"

namespace cuvtrack::network {
namespace {

TEST(SchedulerTest, BoundedDrawIsInRangeAndPinned) {
  std::mt19937_64 rng(7);
  std::vector<int> counts(5, 0);
  for (int k = 0; k < 5000; ++k) ++counts[BoundedDraw(rng, 5)];
  for (const int c : counts) EXPECT_GT(c, 800);
  std::mt19937_64 a;  // default seed 5489: the standard fixes every output
  EXPECT_EQ(BoundedDraw(a, 1000), 14514284786278117030ULL % 1000);
  std::mt19937_64 b(3);
  const double u = UnitDraw(b);
  EXPECT_GE(u, 0.0);
  EXPECT_LT(u, 1.0);
  EXPECT_EQ(Mix64(0), 0xe220a8397b1dcdafULL);
}

TEST(SchedulerTest, LockstepDeliversRoundsInCanonicalOrder) {
  const Model model = BuildModel(testing::LineScenario("sequential", {{0, 1, 2}, {0, 1, 2}, {0, 1, 2}}));
  LockstepPolicy policy;
  const RunOutcome run = RunWithPolicy(model, policy, nullptr, 10000);
  ASSERT_GE(run.trace.size(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(run.trace[k].to, k);  // round 0: the starts
  EXPECT_FALSE(run.failed());
  LockstepPolicy again;
  EXPECT_EQ(RunWithPolicy(model, again, nullptr, 10000).trace, run.trace);
}

TEST(SchedulerTest, DeliverInLockstepFollowsTheLockstepPolicy) {
  const Model model = BuildModel(testing::LineScenario("sequential", {{0, 1, 2}, {0, 1}, {1, 2}}));
  LockstepPolicy policy;
  const RunOutcome run = RunWithPolicy(model, policy, nullptr, 10000);
  World world = model.initial;
  std::vector<TraceEntry> trace;
  const std::int64_t steps = DeliverInLockstep(world, 10000, &trace);
  EXPECT_EQ(steps, static_cast<std::int64_t>(run.trace.size()));
  EXPECT_EQ(trace, run.trace);
  World again = model.initial;
  EXPECT_THROW(static_cast<void>(DeliverInLockstep(again, 2)), std::runtime_error);
}

TEST(SchedulerTest, RandomAndPctAreDeterministicPerSeed) {
  const Model model = BuildModel(testing::LineScenario("sequential", {{0, 1, 2}, {0, 1, 2}, {1, 2}}));
  RandomPolicy r1(5);
  RandomPolicy r2(5);
  EXPECT_EQ(RunWithPolicy(model, r1, nullptr, 10000).trace, RunWithPolicy(model, r2, nullptr, 10000).trace);
  PctPolicy p1(5, 3, 30);
  PctPolicy p2(5, 3, 30);
  EXPECT_EQ(RunWithPolicy(model, p1, nullptr, 10000).trace, RunWithPolicy(model, p2, nullptr, 10000).trace);
  EXPECT_THROW(PctPolicy(1, 0, 10), std::invalid_argument);
}

TEST(SchedulerTest, ParsesTheFaultGrammar) {
  const FaultSpec spec = ParseFaultSpec("drop=0.05,dup=0.01,delay=0.2");
  EXPECT_DOUBLE_EQ(spec.drop, 0.05);
  EXPECT_DOUBLE_EQ(spec.duplicate, 0.01);
  EXPECT_DOUBLE_EQ(spec.delay, 0.2);
  EXPECT_FALSE(spec.seed.has_value());
  EXPECT_EQ(ParseFaultSpec("seed=9").seed, 9u);
  EXPECT_FALSE(ParseFaultSpec("").any());
  EXPECT_THROW((void)ParseFaultSpec("drop=2"), std::invalid_argument);
  EXPECT_THROW((void)ParseFaultSpec("lose=0.1"), std::invalid_argument);
  EXPECT_THROW((void)ParseFaultSpec("drop"), std::invalid_argument);
  EXPECT_THROW((void)ParseFaultSpec("drop=0.1x"), std::invalid_argument);
}

}  // namespace
}  // namespace cuvtrack::network
