#include "harness/network/faults.h"

#include <gtest/gtest.h>

#include <memory>
#include <utility>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "core/agent/agent.h"
#include "core/phd/random.h"
#include "core/messages/wire.h"
#include "harness/io/input_error.h"
#include "harness/network/run.h"
#include "harness/network/scheduler.h"
#include "harness/network/test/test_models.h"
#include "harness/network/explorer.h"
#include "harness/network/trace.h"

namespace cuvtrack::network {
namespace {

using messages::kDriverId;

constexpr ChannelKey kLink01{0, 1};
constexpr ChannelKey kLink10{1, 0};

// Two robots that call each other's service: a request in flight on 0→1 and on 1→0.
// Decide does not change the world, so one world serves any number of decisions.
World TwoWayWorld() {
  const Model model = BuildModel(testing::LineScenario("naive_blocking", {{0, 1}, {0, 1}}));
  World world = model.initial;
  (void)world.Apply(Step{{kDriverId, 0}, Action::kDeliver});
  (void)world.Apply(Step{{kDriverId, 1}, Action::kDeliver});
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
  if (!spec.any() || channel.from == messages::kDriverId) return Action::kDeliver;
  if (spec.Cut(channel.from, channel.to, world.Head(channel).session)) return Action::kDrop;
  if (spec.drop > 0.0 && phd::UniformUnit(rng) < spec.drop) return Action::kDrop;
  if (spec.duplicate > 0.0 && phd::UniformUnit(rng) < spec.duplicate) return Action::kDuplicate;
  if (spec.delay > 0.0 && world.Pending(channel) > 1 && phd::UniformUnit(rng) < spec.delay) return Action::kDelay;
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
  EXPECT_EQ(message("partition=1+x@1-2"), "--faults: partition robot 'x' is not a decimal integer in [0, 999999999]");
  EXPECT_EQ(message("crash=3"), "--faults: crash '3' is not ROBOT@EPOCH");
  EXPECT_EQ(message("crash=3@-1"), "--faults: crash epoch '-1' is not a decimal integer in [0, 999999999]");
  EXPECT_EQ(message("seed="), "--faults: seed '' is not a decimal integer in [0, 2^64 - 1]");
  // Strict lists and strict decimals (issue 29): no empty robot, no leading zero, no prefix.
  EXPECT_EQ(message("partition=1+2+@1-2"), "--faults: partition robot '' is not a decimal integer in [0, 999999999]");
  EXPECT_EQ(message("partition=1++2@1-2"), "--faults: partition robot '' is not a decimal integer in [0, 999999999]");
  EXPECT_EQ(message("partition=+1@1-2"), "--faults: partition robot '' is not a decimal integer in [0, 999999999]");
  EXPECT_EQ(message("partition=@1-2"), "--faults: partition '@1-2' names no robot");
  EXPECT_EQ(message("partition=1+2@01-2"), "--faults: partition first epoch '01' is not a decimal integer in [0, 999999999]");
  EXPECT_EQ(message("crash=010@1"), "--faults: crash robot '010' is not a decimal integer in [0, 999999999]");
  EXPECT_EQ(message("seed=010"), "--faults: seed '010' is not a decimal integer in [0, 2^64 - 1]");
  EXPECT_EQ(message("seed=0x10"), "--faults: seed '0x10' is not a decimal integer in [0, 2^64 - 1]");
  EXPECT_EQ(message("seed=18446744073709551616"), "--faults: seed '18446744073709551616' is not a decimal integer in [0, 2^64 - 1]");
  EXPECT_EQ(message("loss=0.1"),
            "--faults: unknown key 'loss' (expected drop, dup, delay, link, burst, burst_loss, late, partition, crash, seed)");
}

TEST(FaultsTest, InjectorDropsWhatCrossesTheCut) {
  const Model model = BuildModel(testing::LineScenario("sequential", {{0, 1, 2}, {0, 1, 2}, {0, 1, 2}}));
  FaultInjector faults(ParseFaultSpec("crash=1@0"), 3);
  RandomPolicy policy(5);
  const RunOutcome run = RunWithPolicy(model, policy, &faults, 10000);
  int drops = 0;
  for (const TraceEntry& e : run.trace) {
    const bool crashed = e.from == 1 || e.to == 1;
    if (e.from == messages::kDriverId) {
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
  EXPECT_EQ(faults.Decide(world, {kDriverId, 0}), Action::kDeliver) << "harness messages are never faulted";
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
  EXPECT_EQ(ErrorOf("link=0>x:0.1"), "--faults: link robot 'x' is not a decimal integer in [0, 999999999]");
  EXPECT_EQ(ErrorOf("link=-1>0:0.1"), "--faults: link robot '-1' is not a decimal integer in [0, 999999999]");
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

// ---- late delivery --------------------------------------------------------------------

// On each tick (session = epoch) sends one request to every other robot; notes the session
// of every message it receives and the epoch it was in then.
class EpochAgent final : public agent::Agent {
 public:
  EpochAgent(int id, int team) : id_(id), team_(team) {}
  [[nodiscard]] int id() const override { return id_; }
  [[nodiscard]] agent::Outbox OnStart() override { return {}; }
  [[nodiscard]] agent::Outbox OnTick(const messages::Message& tick) override {
    epoch_ = tick.session;
    agent::Outbox out;
    for (int k = 0; k < team_; ++k) {
      if (k != id_) out.push_back(agent::MakeMessage(messages::Kind::kRequest, id_, k, epoch_));
    }
    return out;
  }
  [[nodiscard]] agent::Outbox OnMessage(const messages::Message& message) override {
    received.emplace_back(message.session, epoch_);
    return {};
  }
  [[nodiscard]] std::vector<agent::Wait> waiting_for() const override { return {}; }
  [[nodiscard]] bool finished() const override { return true; }
  [[nodiscard]] std::unique_ptr<agent::Agent> Clone() const override { return std::make_unique<EpochAgent>(*this); }
  void AppendState(std::string* out) const override {
    messages::ByteWriter w(out);
    w.I32(epoch_);
    for (const auto& [session, epoch] : received) {
      w.I32(session);
      w.I32(epoch);
    }
  }
  std::vector<std::pair<int, int>> received;  // (session, epoch at receipt)

 private:
  int id_;
  int team_;
  int epoch_ = -1;
};

// Ticks every robot once per epoch, epochs 0 … epochs − 1, whenever the network is quiet.
class EpochDriver final : public Driver {
 public:
  EpochDriver(int team, int epochs) : team_(team), epochs_(epochs) {}
  [[nodiscard]] std::unique_ptr<Driver> Clone() const override { return std::make_unique<EpochDriver>(*this); }
  [[nodiscard]] std::vector<int> Reach(int sender) const override {
    std::vector<int> others;
    for (int k = 0; k < team_; ++k) {
      if (k != sender) others.push_back(k);
    }
    return others;
  }
  [[nodiscard]] std::vector<messages::Message> OnQuiet(const World& /*world*/) override {
    std::vector<messages::Message> ticks;
    if (next_ == epochs_) return ticks;
    for (int k = 0; k < team_; ++k) ticks.push_back(agent::MakeMessage(messages::Kind::kStart, kDriverId, k, next_));
    ++next_;
    return ticks;
  }
  void AppendState(std::string* out) const override { messages::ByteWriter(out).I32(next_); }

 private:
  int team_;
  int epochs_;
  int next_ = 0;
};

World EpochWorld(int team, int epochs, int late_epochs = 1) {
  std::vector<std::unique_ptr<agent::Agent>> agents;
  for (int k = 0; k < team; ++k) agents.push_back(std::make_unique<EpochAgent>(k, team));
  World world(std::move(agents), std::make_unique<EpochDriver>(team, epochs));
  world.set_late_epochs(late_epochs);
  return world;
}

const EpochAgent& AgentOf(const World& world, int id) { return dynamic_cast<const EpochAgent&>(world.agent(id)); }

void Deliver(World* world, const ChannelKey& channel) { (void)world->Apply(Step{channel, Action::kDeliver}); }

TEST(FaultsTest, ParsesAndFormatsLate) {
  const FaultSpec once = ParseFaultSpec("late=0.25");
  ASSERT_TRUE(once.late.has_value());
  EXPECT_EQ(*once.late, (LateDelivery{.rate = 0.25, .epochs = 1}));
  EXPECT_TRUE(once.any());
  EXPECT_EQ(FormatFaultSpec(once), "late=0.25@1");
  const FaultSpec later = ParseFaultSpec("drop=0.5,late=0.125@3,crash=1@2");
  EXPECT_EQ(later.late->epochs, 3);
  EXPECT_EQ(FormatFaultSpec(later), "drop=0.5,late=0.125@3,crash=1@2");
  for (const FaultSpec& spec : {once, later, ParseFaultSpec("late=0.1@7,link=1>0:0.2,burst=0.1:0.5,burst_loss=0:0.5,seed=4")}) {
    EXPECT_EQ(ParseFaultSpec(FormatFaultSpec(spec)), spec) << FormatFaultSpec(spec);
  }
  EXPECT_EQ(ErrorOf("late=1.5"), "--faults: late must be in [0, 1], got 1.5");
  EXPECT_EQ(ErrorOf("late=@2"), "--faults: late '' is not a number");
  EXPECT_EQ(ErrorOf("late=0.1@0"), "--faults: late '0.1@0' must wait at least 1 epoch");
  EXPECT_EQ(ErrorOf("late=0.1@x"), "--faults: late epochs 'x' is not a decimal integer in [0, 999999999]");
  EXPECT_EQ(ErrorOf("late=0.1@"), "--faults: late epochs '' is not a decimal integer in [0, 999999999]");
  World world = EpochWorld(2, 1);
  ConfigureWorld(later, &world);
  EXPECT_EQ(world.late_epochs(), 3);
  ConfigureWorld(FaultSpec{}, &world);
  EXPECT_EQ(world.late_epochs(), 1);
  EXPECT_THROW(world.set_late_epochs(0), std::invalid_argument);
  try {
    ConfigureWorld(ParseFaultSpec("link=0>1:0.1+1>2:0.5"), &world);
    ADD_FAILURE() << "robot 2 is not in the team";
  } catch (const io::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "faults: link 1>2: robot 2 does not exist (2 robots)");
  }
}

// A message parked in epoch 0 with K = 2 stays out of flight through epoch 1 and comes back,
// behind whatever its channel holds, when the ticks of epoch 2 are queued.
TEST(FaultsTest, AParkedMessageComesBackKEpochsLater) {
  World world = EpochWorld(2, 4, 2);
  Deliver(&world, {kDriverId, 0});
  Deliver(&world, {kDriverId, 1});
  const TraceEntry late = world.Apply(Step{kLink01, Action::kLate});
  EXPECT_EQ(late.action, Action::kLate);
  EXPECT_EQ(late.session, 0);
  EXPECT_EQ(world.Parked(), 1u);
  EXPECT_FALSE(world.IsEnabled(kLink01));
  Deliver(&world, kLink10);  // quiet: the ticks of epoch 1 (session 1 < 0 + 2)
  EXPECT_EQ(world.Parked(), 1u);
  Deliver(&world, {kDriverId, 0});
  Deliver(&world, {kDriverId, 1});
  Deliver(&world, kLink01);
  Deliver(&world, kLink10);  // quiet again: the ticks of epoch 2 release it
  EXPECT_EQ(world.Parked(), 0u);
  ASSERT_TRUE(world.IsEnabled(kLink01));
  EXPECT_EQ(world.Head(kLink01).session, 0);
  EXPECT_EQ(messages::PayloadHash(world.Head(kLink01)), late.hash);
  Deliver(&world, {kDriverId, 0});  // robot 0's request of epoch 2 queues behind it
  Deliver(&world, {kDriverId, 1});
  EXPECT_EQ(world.Pending(kLink01), 2u);
  Deliver(&world, kLink01);
  EXPECT_EQ(AgentOf(world, 1).received.back(), (std::pair<int, int>{0, 2})) << "session 0, received in epoch 2";
  Deliver(&world, kLink01);
  EXPECT_EQ(AgentOf(world, 1).received.back(), (std::pair<int, int>{2, 2}));
}

TEST(FaultsTest, AParkedMessageIsPartOfTheStateAndOfCopies) {
  World world = EpochWorld(2, 3);
  Deliver(&world, {kDriverId, 0});
  Deliver(&world, {kDriverId, 1});
  World dropped = world;
  (void)world.Apply(Step{kLink01, Action::kLate});
  (void)dropped.Apply(Step{kLink01, Action::kDrop});
  std::string parked_state;
  std::string dropped_state;
  world.AppendState(&parked_state);
  dropped.AppendState(&dropped_state);
  EXPECT_NE(parked_state, dropped_state) << "equal encodings must mean equal futures";
  World copy = world;
  EXPECT_EQ(copy.Parked(), 1u);
  while (!world.Quiescent()) Deliver(&world, world.FirstEnabled());
  while (!copy.Quiescent()) Deliver(&copy, copy.FirstEnabled());
  EXPECT_EQ(AgentOf(copy, 1).received, AgentOf(world, 1).received);
  EXPECT_EQ(AgentOf(world, 1).received.size(), 3u) << "epochs 0 (late, in 1), 1 and 2";
}

// The ticks of a later epoch never come: the run ends and the parked message is never delivered.
TEST(FaultsTest, AMessageParkedInTheLastEpochIsNeverDelivered) {
  World world = EpochWorld(2, 1);
  Deliver(&world, {kDriverId, 0});
  Deliver(&world, {kDriverId, 1});
  (void)world.Apply(Step{kLink01, Action::kLate});
  Deliver(&world, kLink10);
  EXPECT_TRUE(world.Quiescent());
  EXPECT_EQ(world.Parked(), 1u);
  EXPECT_TRUE(AgentOf(world, 1).received.empty());
}

TEST(FaultsTest, InjectorParksWhatIsNotLost) {
  const World world = TwoWayWorld();
  FaultInjector always(ParseFaultSpec("late=1"), 1);
  EXPECT_EQ(always.Decide(world, kLink01), Action::kLate);
  EXPECT_EQ(always.Decide(world, {kDriverId, 0}), Action::kDeliver) << "harness messages are never faulted";
  FaultInjector lost_first(ParseFaultSpec("drop=1,late=1"), 1);
  EXPECT_EQ(lost_first.Decide(world, kLink01), Action::kDrop);
  FaultInjector parked_first(ParseFaultSpec("late=1,dup=0.5"), 1);
  EXPECT_EQ(parked_first.Decide(world, kLink01), Action::kLate);
}

// Late steps are trace steps like the other faults: the run, written as a trace and read
// back, replays step for step, and every late message reaches its receiver K epochs on.
TEST(FaultsTest, ARunWithLateStepsReplaysFromItsTrace) {
  constexpr int kTeam = 3;
  constexpr int kEpochs = 6;
  const FaultSpec spec = ParseFaultSpec("late=0.2@2,drop=0.05");
  Model model{.initial = EpochWorld(kTeam, kEpochs), .properties = {}, .check = nullptr};
  ConfigureWorld(spec, &model.initial);
  RandomPolicy policy(8);
  FaultInjector faults(spec, 8);
  const RunOutcome run = RunWithPolicy(model, policy, &faults, 100000);
  EXPECT_FALSE(run.failed());
  int lates = 0;
  for (const TraceEntry& e : run.trace) lates += e.action == Action::kLate ? 1 : 0;
  ASSERT_GT(lates, 3);
  const TraceFile file = ParseTrace(FormatTrace(nlohmann::json{{"faults", FormatFaultSpec(spec)}}, run.trace));
  EXPECT_EQ(file.entries, run.trace);
  EXPECT_NE(FormatSchedule(file.Schedule()).find("late("), std::string::npos);
  const RunOutcome replayed = Replay(model, file.Schedule(), /*strict=*/true, 100000);
  EXPECT_EQ(replayed.trace, run.trace);
  // Rebuilt from the spec the header records, as `cuv replay` does.
  Model rebuilt{.initial = EpochWorld(kTeam, kEpochs), .properties = {}, .check = nullptr};
  ConfigureWorld(ParseFaultSpec(file.header["faults"].get<std::string>()), &rebuilt.initial);
  EXPECT_EQ(Replay(rebuilt, file.Schedule(), /*strict=*/true, 100000).trace, run.trace);
  // What arrived late was released with the ticks of epoch session + 2; a receiver whose own
  // tick of that epoch is still in flight is one epoch behind.
  const auto late_arrivals = [&](const RunOutcome& outcome, int min_lag) {
    World world = model.initial;
    for (const Step& step : outcome.schedule) (void)world.Apply(step);
    int count = 0;
    for (int k = 0; k < kTeam; ++k) {
      for (const auto& [session, epoch] : AgentOf(world, k).received) {
        if (epoch <= session) continue;  // on time, or before the receiver's own tick
        EXPECT_GE(epoch, session + min_lag) << "session " << session;
        ++count;
      }
    }
    return count;
  };
  EXPECT_GT(late_arrivals(run, 1), 0);
  // Lockstep hands out the ticks (channels from the harness come first) before anything else.
  LockstepPolicy lockstep;
  FaultInjector lockstep_faults(spec, 8);
  EXPECT_GT(late_arrivals(RunWithPolicy(model, lockstep, &lockstep_faults, 100000), 2), 0);
}

// The shrinker treats a late step like any other fault: it keeps the one a failure needs
// (here: "robot 1 got a message in a later epoch than it was sent in") and drops the rest.
TEST(FaultsTest, ShrinkingKeepsTheLateStepAFailureNeeds) {
  const auto robot_1_on_time = [](const World& w) {
    std::vector<Finding> findings;
    for (const auto& [session, epoch] : AgentOf(w, 1).received) {
      if (epoch != session) findings.push_back(Finding{"on_time", "robot 1 got a message of epoch " + std::to_string(session) + " late"});
    }
    return findings;
  };
  const Model model{.initial = EpochWorld(2, 3), .properties = {"on_time"}, .check = robot_1_on_time};
  const FaultSpec spec = ParseFaultSpec("late=0.3,dup=0.2");
  RunOutcome run;
  for (std::uint64_t seed = 0; !run.failed() && seed < 50; ++seed) {
    FaultInjector faults(spec, seed);
    RandomPolicy policy(seed);
    run = RunWithPolicy(model, policy, &faults, 10000);
  }
  ASSERT_TRUE(run.failed());
  const std::vector<Step> shrunk = Shrink(model, run, 10000);
  std::vector<Step> faults;
  for (const Step& s : shrunk) {
    if (s.action != Action::kDeliver) faults.push_back(s);
  }
  EXPECT_EQ(faults, (std::vector<Step>{Step{kLink01, Action::kLate}})) << FormatSchedule(shrunk);
  EXPECT_FALSE(Replay(model, shrunk, /*strict=*/false, 10000).violations.empty());
}

}  // namespace
}  // namespace cuvtrack::network
