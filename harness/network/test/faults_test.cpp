#include "harness/network/faults.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "harness/io/input_error.h"
#include "harness/network/run.h"
#include "harness/network/scheduler.h"
#include "harness/network/test/test_models.h"

namespace cuvtrack::network {
namespace {

using messages::kHarnessId;

constexpr ChannelKey kLink01{0, 1};
constexpr ChannelKey kLink10{1, 0};

// Two robots that call each other's service: a request in flight on 0→1 and on 1→0.
// Decide does not change the world, so one world serves any number of decisions.
World TwoWayWorld() {
  const Model model = BuildModel(testing::LineScenario("naive_blocking", {{0, 1}, {0, 1}}));
  World world = model.initial;
  (void)world.Apply(Step{{kHarnessId, 0}, Action::kDeliver});
  (void)world.Apply(Step{{kHarnessId, 1}, Action::kDeliver});
  return world;
}

// `n` decisions for `link`, in order: true where the message is lost.
std::vector<bool> Losses(FaultInjector& faults, const World& world, const ChannelKey& link, int n) {
  std::vector<bool> lost;
  lost.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) lost.push_back(faults.Decide(world, link) == Action::kDrop);
  return lost;
}

double LossRate(const std::vector<bool>& lost) {
  double count = 0;
  for (const bool l : lost) count += l ? 1 : 0;
  return count / static_cast<double>(lost.size());
}

// Mean length of the runs of consecutive losses.
double MeanBurst(const std::vector<bool>& lost) {
  double losses = 0;
  double runs = 0;
  for (std::size_t k = 0; k < lost.size(); ++k) {
    losses += lost[k] ? 1 : 0;
    runs += lost[k] && (k == 0 || !lost[k - 1]) ? 1 : 0;
  }
  return losses / runs;
}

// Standard error of the loss rate over n deliveries of a stationary chain: the i.i.d. term
// plus the state's autocorrelation, (LB − LG)² π_G π_B λ^k at lag k with λ = 1 − PGB − PBG.
double BurstStandardError(const BurstLoss& b, int n) {
  const double m = b.MeanLoss();
  const double pi_bad = b.good_to_bad / (b.good_to_bad + b.bad_to_good);
  const double lambda = 1.0 - b.good_to_bad - b.bad_to_good;
  const double spread = b.loss_bad - b.loss_good;
  const double variance = m * (1.0 - m) + 2.0 * spread * spread * (1.0 - pi_bad) * pi_bad * lambda / (1.0 - lambda);
  return std::sqrt(variance / n);
}

// The injector before burst and link existed, verbatim: the reference for specs without them.
Action DecideAsBefore(const FaultSpec& spec, std::mt19937_64& rng, const World& world, const ChannelKey& channel) {
  if (!spec.any() || channel.from == messages::kHarnessId) return Action::kDeliver;
  if (spec.Cut(channel.from, channel.to, world.Head(channel).session)) return Action::kDrop;
  if (spec.drop > 0.0 && UnitDraw(rng) < spec.drop) return Action::kDrop;
  if (spec.duplicate > 0.0 && UnitDraw(rng) < spec.duplicate) return Action::kDuplicate;
  if (spec.delay > 0.0 && world.Pending(channel) > 1 && UnitDraw(rng) < spec.delay) return Action::kDelay;
  return Action::kDeliver;
}

std::string ErrorOf(const std::string& text) {
  try {
    (void)ParseFaultSpec(text);
  } catch (const io::InputError& e) {
    return std::string(e.what());
  }
  return std::string("accepted");
}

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
  const auto message = ErrorOf;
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
  EXPECT_EQ(message("loss=0.1"), "--faults: unknown key 'loss' (expected drop, dup, delay, link, burst, burst_loss, partition, crash, seed)");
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

TEST(FaultsTest, ParsesAndFormatsBurstLoss) {
  const FaultSpec plain = ParseFaultSpec("burst=0.25:0.5");
  ASSERT_TRUE(plain.burst.has_value());
  EXPECT_EQ(*plain.burst, (BurstLoss{.good_to_bad = 0.25, .bad_to_good = 0.5, .loss_good = 0.0, .loss_bad = 1.0}));
  EXPECT_TRUE(plain.any());
  EXPECT_EQ(FormatFaultSpec(plain), "burst=0.25:0.5") << "the default burst_loss is not written";
  const FaultSpec lossy = ParseFaultSpec("burst_loss=0.125:0.75,drop=0.5,burst=0.25:0.5,seed=3");
  EXPECT_EQ(lossy.burst->loss_good, 0.125);
  EXPECT_EQ(lossy.burst->loss_bad, 0.75);
  EXPECT_EQ(FormatFaultSpec(lossy), "drop=0.5,burst=0.25:0.5,burst_loss=0.125:0.75,seed=3");
  for (const char* text : {"burst=0.25:0.5", "burst=0.01:0.3,burst_loss=0.001:0.9,dup=0.1", "burst=0:0", "burst=1:1,burst_loss=1:0"}) {
    const FaultSpec spec = ParseFaultSpec(text);
    EXPECT_EQ(ParseFaultSpec(FormatFaultSpec(spec)), spec) << text;
  }
  // π_B = 1/3: mean = 2/3 · 0.125 + 1/3 · 0.75.
  EXPECT_DOUBLE_EQ(lossy.burst->MeanLoss(), 2.0 / 3.0 * 0.125 + 0.75 / 3.0);
  EXPECT_DOUBLE_EQ(ParseFaultSpec("burst=0:0.5,burst_loss=0.125:1").burst->MeanLoss(), 0.125) << "never leaves Good";
}

TEST(FaultsTest, RejectsBadBurstSpecsNamingTheItem) {
  EXPECT_EQ(ErrorOf("burst=0.1"), "--faults: burst '0.1' is not PGB:PBG");
  EXPECT_EQ(ErrorOf("burst=0.1:0.2:0.3"), "--faults: burst '0.1:0.2:0.3' is not PGB:PBG");
  EXPECT_EQ(ErrorOf("burst=0.1:1.5"), "--faults: burst PBG must be in [0, 1], got 1.5");
  EXPECT_EQ(ErrorOf("burst=-0.1:0.5"), "--faults: burst PGB must be in [0, 1], got -0.1");
  EXPECT_EQ(ErrorOf("burst=:0.5"), "--faults: burst PGB '' is not a number");
  EXPECT_EQ(ErrorOf("burst=0.1:0.5,burst_loss=0.2"), "--faults: burst_loss '0.2' is not LG:LB");
  EXPECT_EQ(ErrorOf("burst=0.1:0.5,burst_loss=0:2"), "--faults: burst_loss LB must be in [0, 1], got 2");
  EXPECT_EQ(ErrorOf("burst_loss=0:1"), "--faults: burst_loss needs burst");
  EXPECT_EQ(ErrorOf("burst=0.1:0.5,burst=0.1:0.5"), "--faults: key 'burst' given twice");
}

// PGB = 1, PBG = 0: the first delivery finds the chain Good (and delivered), every later one
// finds it Bad; each link has its own chain.
TEST(FaultsTest, EachLinkChainStartsGoodAndStepsPerDelivery) {
  const World world = TwoWayWorld();
  FaultInjector faults(ParseFaultSpec("burst=1:0"), 1);
  EXPECT_EQ(faults.Decide(world, kLink01), Action::kDeliver);
  EXPECT_EQ(faults.Decide(world, kLink01), Action::kDrop);
  EXPECT_EQ(faults.Decide(world, kLink01), Action::kDrop);
  EXPECT_EQ(faults.Decide(world, kLink10), Action::kDeliver) << "1→0 has a chain of its own";
  EXPECT_EQ(faults.Decide(world, kLink10), Action::kDrop);
  EXPECT_EQ(faults.Decide(world, {kHarnessId, 0}), Action::kDeliver) << "harness messages are never faulted";
}

TEST(FaultsTest, BurstLossMatchesTheStationaryMeanAndComesInBursts) {
  constexpr int kDeliveries = 200000;
  const World world = TwoWayWorld();
  const FaultSpec spec = ParseFaultSpec("burst=0.02:0.2");
  FaultInjector bursty(spec, 11);
  const std::vector<bool> lost = Losses(bursty, world, kLink01, kDeliveries);
  const double mean = spec.burst->MeanLoss();
  EXPECT_NEAR(LossRate(lost), mean, 4.0 * BurstStandardError(*spec.burst, kDeliveries));
  // With LG = 0 and LB = 1 a burst is a stay in Bad: geometric, mean 1 / PBG = 5.
  EXPECT_NEAR(MeanBurst(lost), 1.0 / 0.2, 0.4);
  // Independent losses at the same mean rate come in runs of 1 / (1 − mean) ≈ 1.1.
  FaultSpec iid;
  iid.drop = mean;
  FaultInjector independent(iid, 11);
  const std::vector<bool> iid_lost = Losses(independent, world, kLink01, kDeliveries);
  EXPECT_NEAR(LossRate(iid_lost), mean, 4.0 * std::sqrt(mean * (1.0 - mean) / kDeliveries));
  EXPECT_NEAR(MeanBurst(iid_lost), 1.0 / (1.0 - mean), 0.05);
  EXPECT_GT(MeanBurst(lost), 3.0 * MeanBurst(iid_lost));
}

TEST(FaultsTest, BurstLossWithLossInBothStatesMatchesItsMean) {
  constexpr int kDeliveries = 200000;
  const World world = TwoWayWorld();
  const FaultSpec spec = ParseFaultSpec("burst=0.05:0.1,burst_loss=0.01:0.6");
  FaultInjector faults(spec, 5);
  const double mean = spec.burst->MeanLoss();
  EXPECT_NEAR(LossRate(Losses(faults, world, kLink01, kDeliveries)), mean, 4.0 * BurstStandardError(*spec.burst, kDeliveries));
}

TEST(FaultsTest, SameSeedSameDecisions) {
  const World world = TwoWayWorld();
  const FaultSpec spec = ParseFaultSpec("drop=0.05,dup=0.05,burst=0.1:0.3,burst_loss=0.02:0.8");
  FaultInjector a(spec, 77);
  FaultInjector b(spec, 77);
  FaultInjector other(spec, 78);
  bool differs = false;
  for (int k = 0; k < 2000; ++k) {
    const ChannelKey& link = k % 3 == 0 ? kLink10 : kLink01;
    const Action x = a.Decide(world, link);
    EXPECT_EQ(x, b.Decide(world, link)) << k;
    differs = differs || x != other.Decide(world, link);
  }
  EXPECT_TRUE(differs) << "another seed, other decisions";
}

// Without the new keys the injector draws what it drew before them: same decisions as the
// verbatim old one, for every spec of the old grammar (a burst that can neither lose nor
// switch draws nothing either).
TEST(FaultsTest, WithoutNewKeysDecisionsAreThoseOfTheOldInjector) {
  const World world = TwoWayWorld();
  for (const char* text : {"drop=0.3", "drop=0.2,dup=0.1,delay=0.5", "dup=0.4,partition=1@0-0", "drop=1", "crash=1@3,drop=0.1"}) {
    const FaultSpec spec = ParseFaultSpec(text);
    FaultInjector faults(spec, 2024);
    std::mt19937_64 reference(2024);
    FaultSpec inert = spec;
    inert.burst = BurstLoss{.good_to_bad = 0.0, .bad_to_good = 0.0, .loss_good = 0.0, .loss_bad = 1.0};
    inert.links[ChannelKey{5, 6}] = 0.9;  // a link no message takes
    FaultInjector with_inert(inert, 2024);
    for (int k = 0; k < 5000; ++k) {
      const ChannelKey& link = k % 2 == 0 ? kLink01 : kLink10;
      const Action expected = DecideAsBefore(spec, reference, world, link);
      ASSERT_EQ(faults.Decide(world, link), expected) << text << " decision " << k;
      ASSERT_EQ(with_inert.Decide(world, link), expected) << text << " with burst=0:0 and link=5>6:0.9, decision " << k;
    }
  }
}

TEST(FaultsTest, ParsesAndFormatsLinks) {
  const FaultSpec spec = ParseFaultSpec("link=2>0:0.5+0>1:0.25,drop=0.125");
  EXPECT_EQ(spec.links, (std::map<ChannelKey, double>{{{0, 1}, 0.25}, {{2, 0}, 0.5}}));
  EXPECT_EQ(FormatFaultSpec(spec), "drop=0.125,link=0>1:0.25+2>0:0.5") << "links ascending";
  EXPECT_EQ(ParseFaultSpec(FormatFaultSpec(spec)), spec);
  EXPECT_EQ(spec.DropRate({0, 1}), 0.25);
  EXPECT_EQ(spec.DropRate({1, 0}), 0.125) << "the other direction keeps drop";
  EXPECT_EQ(spec.DropRate({2, 0}), 0.5);
  EXPECT_TRUE(ParseFaultSpec("link=0>1:0").any());
  const FaultSpec odd = ParseFaultSpec("link=3>1:0.1+1>3:0.30000000000000004,burst=0.5:0.5");
  EXPECT_EQ(ParseFaultSpec(FormatFaultSpec(odd)), odd);
}

TEST(FaultsTest, RejectsBadLinksNamingTheItem) {
  EXPECT_EQ(ErrorOf("link=0-1:0.3"), "--faults: link '0-1:0.3' is not FROM>TO:P");
  EXPECT_EQ(ErrorOf("link=0>1"), "--faults: link '0>1' is not FROM>TO:P");
  EXPECT_EQ(ErrorOf("link=0:0.1>1"), "--faults: link '0:0.1>1' is not FROM>TO:P");
  EXPECT_EQ(ErrorOf("link="), "--faults: link '' is not FROM>TO:P");
  EXPECT_EQ(ErrorOf("link=0>1:0.1+"), "--faults: link '' is not FROM>TO:P");
  EXPECT_EQ(ErrorOf("link=1>1:0.2"), "--faults: link '1>1' leads from a robot to itself");
  EXPECT_EQ(ErrorOf("link=0>1:0.2+2>0:0.1+0>1:0.3"), "--faults: link '0>1' given twice");
  EXPECT_EQ(ErrorOf("link=0>1:1.5"), "--faults: link 0>1 must be in [0, 1], got 1.5");
  EXPECT_EQ(ErrorOf("link=0>1:"), "--faults: link 0>1 '' is not a number");
  EXPECT_EQ(ErrorOf("link=0>x:0.1"), "--faults: link robot 'x' is not a non-negative integer");
  EXPECT_EQ(ErrorOf("link=-1>0:0.1"), "--faults: link robot '-1' is not a non-negative integer");
  EXPECT_EQ(ErrorOf("link=0>1:0.1,link=1>0:0.1"), "--faults: key 'link' given twice");
}

TEST(FaultsTest, LinkLossIsAsymmetric) {
  constexpr int kDeliveries = 100000;
  const World world = TwoWayWorld();
  const auto rate = [&](const std::string& text, const ChannelKey& link) {
    FaultInjector faults(ParseFaultSpec(text), 9);
    return LossRate(Losses(faults, world, link, kDeliveries));
  };
  const double tolerance = 4.0 * std::sqrt(0.25 / kDeliveries);
  EXPECT_NEAR(rate("link=0>1:0.3", kLink01), 0.3, tolerance);
  EXPECT_EQ(rate("link=0>1:0.3", kLink10), 0.0) << "1→0 is clean";
  EXPECT_NEAR(rate("drop=0.2,link=0>1:0.5", kLink10), 0.2, tolerance) << "an unlisted link keeps drop";
  EXPECT_NEAR(rate("drop=0.2,link=0>1:0.5", kLink01), 0.5, tolerance) << "a listed link's rate replaces drop";
  EXPECT_EQ(rate("drop=0.2,link=1>0:0", kLink10), 0.0);
  // Both links in one run: each keeps its own rate whatever the other does.
  FaultInjector both(ParseFaultSpec("link=0>1:0.4+1>0:0.1"), 4);
  std::vector<bool> forward;
  std::vector<bool> backward;
  for (int k = 0; k < kDeliveries; ++k) {
    forward.push_back(both.Decide(world, kLink01) == Action::kDrop);
    backward.push_back(both.Decide(world, kLink10) == Action::kDrop);
  }
  EXPECT_NEAR(LossRate(forward), 0.4, tolerance);
  EXPECT_NEAR(LossRate(backward), 0.1, tolerance);
}

// A link's i.i.d. rate and its chain lose independently: 1 − (1 − p)(1 − mean).
TEST(FaultsTest, LinkRateAndBurstCombineIndependently) {
  constexpr int kDeliveries = 200000;
  const World world = TwoWayWorld();
  const FaultSpec spec = ParseFaultSpec("link=0>1:0.25,burst=0.02:0.2");
  FaultInjector faults(spec, 21);
  const double expected = 1.0 - (1.0 - 0.25) * (1.0 - spec.burst->MeanLoss());
  EXPECT_NEAR(LossRate(Losses(faults, world, kLink01, kDeliveries)), expected, 4.0 * BurstStandardError(*spec.burst, kDeliveries));
  FaultInjector other_way(spec, 21);
  EXPECT_NEAR(LossRate(Losses(other_way, world, kLink10, kDeliveries)), spec.burst->MeanLoss(),
              4.0 * BurstStandardError(*spec.burst, kDeliveries));
}

}  // namespace
}  // namespace cuvtrack::network
