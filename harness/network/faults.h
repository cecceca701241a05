#pragma once
/// @file
/// Faults of the virtual network: what the `--faults` grammar configures (FaultSpec), its
/// parser and formatter, and the injector that turns a scheduled delivery into a fault.

#include <cstdint>
#include <map>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "harness/network/world.h"

namespace cuvtrack::network {

/// A set of robots cut off from the rest of the team for epochs [first, last], then healed:
/// no message crosses the cut while it holds (the radio does not reach across it either).
struct Partition {
  std::vector<int> robots;  ///< Ascending, distinct.
  int first = 0;            ///< First epoch cut off.
  int last = 0;             ///< Last epoch cut off (≥ first).
  [[nodiscard]] bool operator==(const Partition&) const = default;
};

/// Crash-stop: robot `robot` never acts from epoch `epoch` on (no tick, nothing sent or
/// received).
struct Crash {
  int robot = 0;
  int epoch = 0;
  [[nodiscard]] bool operator==(const Crash&) const = default;
};

/// Bursty loss after Gilbert and Elliott: every directed link between robots has its own
/// two-state Markov chain, Good and Bad. A delivery attempted on the link is lost with the
/// loss probability of the link's current state, then the chain makes one transition
/// (Good → Bad with probability good_to_bad, Bad → Good with bad_to_good). Chains start Good.
/// Stationary mean loss: π_B = PGB / (PGB + PBG), π_G = 1 − π_B, mean = π_G·LG + π_B·LB
/// (MeanLoss). With LG = 0 and LB = 1 a burst of losses lasts 1 / PBG deliveries on average.
struct BurstLoss {
  double good_to_bad = 0.0;  ///< PGB: per delivery on the link, Good → Bad.
  double bad_to_good = 0.0;  ///< PBG: per delivery on the link, Bad → Good.
  double loss_good = 0.0;    ///< LG: loss probability in Good.
  double loss_bad = 1.0;     ///< LB: loss probability in Bad.
  /// π_G·LG + π_B·LB with π_B = PGB / (PGB + PBG); LG when PGB = 0 (the chain never leaves Good).
  [[nodiscard]] double MeanLoss() const;
  [[nodiscard]] bool operator==(const BurstLoss&) const = default;
};

/// Delivery after the run has moved on: a message is parked (Action::kLate) and comes back
/// to the tail of its channel once a harness message of session ≥ its session + `epochs` is
/// queued (World::late_epochs). In a closed loop that is a tick `epochs` epochs later, so the
/// receiver gets it in a later epoch (and counts it stale); in a world without a driver no
/// later session comes and a late message is lost.
struct LateDelivery {
  double rate = 0.0;  ///< Probability per delivery, in [0, 1].
  int epochs = 1;     ///< K ≥ 1.
  [[nodiscard]] bool operator==(const LateDelivery&) const = default;
};

/// Faults, off by default. Grammar (comma-separated, each key at most once):
///   drop=P, dup=P, delay=P      rates per delivery, drop in [0, 1], dup and delay in [0, 0.99]
///                               (at 1 a run never ends); delay moves the head behind the
///                               other messages of its channel: bounded by that channel's length;
///   link=A>B:P+C>D:Q+…          the directed link A → B loses with probability P in [0, 1]
///                               instead of `drop` (B → A keeps `drop` unless listed too);
///                               A ≠ B, each link at most once;
///   burst=PGB:PBG               Gilbert–Elliott loss on every link (BurstLoss), switching
///                               probabilities per delivery on that link, each in [0, 1];
///   burst_loss=LG:LB            the chain's loss in Good and in Bad (default 0:1; needs burst);
///   late=P or late=P@K          else (not lost) the message is parked with probability P and
///                               delivered K ≥ 1 epochs later (LateDelivery; K = 1 by default);
///   partition=R+R+…@A-B         robots R cut off for epochs A … B (0 ≤ A ≤ B);
///   crash=R@E                   robot R crash-stops at epoch E ≥ 0;
///   seed=N                      the fault stream's seed (default: the run's).
/// The chain's loss and the link's i.i.d. rate p (its `link` rate, else `drop`) are
/// independent: a link loses with 1 − (1 − p)(1 − mean).
/// Reordering across channels is the schedule's business (random, pct): every channel is FIFO.
struct FaultSpec {
  double drop = 0.0;                   ///< i.i.d. loss rate of every link not in `links`.
  double duplicate = 0.0;              ///< `dup`.
  double delay = 0.0;                  ///< `delay`.
  std::map<ChannelKey, double> links;  ///< `link` rates, replacing `drop` on those links.
  std::optional<BurstLoss> burst;      ///< Gilbert–Elliott loss on every link, when set.
  std::optional<LateDelivery> late;    ///< Parking, when set.
  std::optional<Partition> partition;
  std::optional<Crash> crash;
  std::optional<std::uint64_t> seed;  ///< Defaults to the run's seed.

  /// True when any fault is configured (any key but seed).
  [[nodiscard]] bool any() const {
    return drop > 0.0 || duplicate > 0.0 || delay > 0.0 || !links.empty() || burst || late || partition || crash;
  }
  /// The i.i.d. loss rate of a link: its `link` rate when listed, else `drop`.
  [[nodiscard]] double DropRate(const ChannelKey& link) const {
    const auto it = links.find(link);
    return it == links.end() ? drop : it->second;
  }
  /// True when robot `robot` has crashed by `epoch`.
  [[nodiscard]] bool Crashed(int robot, int epoch) const { return crash && crash->robot == robot && epoch >= crash->epoch; }
  /// True when a message of `epoch` from `from` to `to` (robots, not the harness) cannot pass:
  /// the partition separates them, or either has crashed.
  [[nodiscard]] bool Cut(int from, int to, int epoch) const;
  /// Same configuration, key for key (rates compared exactly).
  [[nodiscard]] bool operator==(const FaultSpec&) const = default;
};

/// Throws io::InputError(field, "crash=7@2: robot 7 does not exist (6 robots)") when a robot
/// that `spec` names (crash, partition, link) is not one of `team` (ascending ids).
void CheckFaultsNameTeam(const FaultSpec& spec, std::span<const int> team, const std::string& field = "faults");

/// The one parser of the `--faults` grammar, for the option and for the "faults" fields of
/// scenario files and trace headers alike. Throws io::InputError on `field` with a one-line
/// message naming the offending item (unknown or repeated key, bad number, rate outside
/// [0, 1], bad robot set or epoch span, burst_loss without burst, a malformed, looping or
/// repeated link, a late delay below one epoch).
[[nodiscard]] FaultSpec ParseFaultSpec(const std::string& text, const std::string& field = "--faults");

/// ParseFaultSpec, then CheckFaultsNameTeam: the faults of a team whose ids are known.
[[nodiscard]] FaultSpec ParseFaultSpec(const std::string& text, std::span<const int> team, const std::string& field);

/// The spec in its grammar (ParseFaultSpec(FormatFaultSpec(s)) == s: rates are written with 17
/// significant digits, which read back to the same double).
[[nodiscard]] std::string FormatFaultSpec(const FaultSpec& spec);

/// The seed of the fault stream of a run seeded `run_seed`: Mix64 of the spec's `seed` (else
/// `run_seed`) mixed with a constant of its own, so that the fault draws are independent of a
/// schedule drawn from the same seed. `cuv explore` gives its run k the seed + k; a trial runs once.
[[nodiscard]] std::uint64_t FaultStreamSeed(const FaultSpec& spec, std::uint64_t run_seed);

/// Tells `world` what it must know itself of `spec`: how long a parked message waits
/// (World::set_late_epochs). Whoever builds a world that runs under `spec` calls it. Throws
/// io::InputError on field "faults" when a `link` names a robot the world does not have.
void ConfigureWorld(const FaultSpec& spec, World* world);

/// Turns a chosen delivery into a fault: a drop when FaultSpec::Cut holds for the head
/// message (its session is the epoch); else a drop when the link's i.i.d. draw
/// (FaultSpec::DropRate) or its Gilbert–Elliott chain loses it (the chain steps on every
/// delivery attempted on the link that is not cut, whatever the other draw said); else late;
/// else dup; else delay (only when the channel holds another message to overtake it). Each
/// draw is made only for a positive probability, so a spec without link, burst and late
/// draws exactly what it drew before they existed. The chains are kept per link in an
/// ordered map. Harness messages (ticks, delivery reports) are never faulted.
class FaultInjector {
 public:
  FaultInjector(const FaultSpec& spec, std::uint64_t seed) : spec_(spec), rng_(seed) {}
  /// The action for delivering from `channel` now.
  [[nodiscard]] Action Decide(const World& world, const ChannelKey& channel);

 private:
  // True with probability p (one draw when 0 < p).
  [[nodiscard]] bool Chance(double p);
  // Whether the chain of `channel` loses this delivery; then advances it one transition.
  [[nodiscard]] bool BurstLoses(const ChannelKey& channel);

  FaultSpec spec_;
  std::mt19937_64 rng_;
  std::map<ChannelKey, bool> bad_;  // Gilbert–Elliott state per link: true = Bad (absent = Good)
};

}  // namespace cuvtrack::network
