#pragma once
/// @file
/// Who goes next: scheduling policies for single runs, the fault injector, and the portable
/// random draws they use (std::uniform_int_distribution is implementation-defined, so output
/// that must be byte-identical everywhere never goes through it).

#include <cstdint>
#include <map>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "harness/network/world.h"

namespace cuvtrack::network {

/// SplitMix64 finaliser: derives independent seeds (seed of schedule k = Mix(seed + k)).
[[nodiscard]] std::uint64_t Mix64(std::uint64_t x);

/// Uniform integer in [0, bound) by rejecting the top partial block of 2^64, then taking
/// the remainder; the same numbers on every platform. Precondition: bound > 0.
[[nodiscard]] std::uint64_t BoundedDraw(std::mt19937_64& rng, std::uint64_t bound);

/// Uniform double in [0, 1) from the top 53 bits of one draw.
[[nodiscard]] double UnitDraw(std::mt19937_64& rng);

/// Chooses the channel to deliver from next. Policies are deterministic given their seed.
class Policy {
 public:
  virtual ~Policy() = default;
  /// One of `enabled` (ascending, never empty), or, when ReadsEnabled(world) said no, any
  /// channel with a message in flight (then `enabled` may be empty).
  [[nodiscard]] virtual ChannelKey Choose(const World& world, std::span<const ChannelKey> enabled) = 0;
  /// Whether the next Choose needs the list of enabled channels. Listing them costs
  /// O(channels) a step, and a closed loop of n robots in radio range has n² of them in
  /// flight after a beacon round: a policy that needs the list only now and then says so here.
  [[nodiscard]] virtual bool ReadsEnabled(const World& /*world*/) { return true; }
};

/// Rounds: the messages in flight when a round starts are delivered in canonical (channel,
/// FIFO) order; whatever they cause is delivered in the next round. Round 0 is the starts.
class LockstepPolicy final : public Policy {
 public:
  [[nodiscard]] ChannelKey Choose(const World& world, std::span<const ChannelKey> enabled) override;
  /// Only at the start of a round.
  [[nodiscard]] bool ReadsEnabled(const World& world) override;

 private:
  std::vector<ChannelKey> round_;  // remaining deliveries of this round, reversed
};

/// Delivers in LockstepPolicy's order until the network is quiet, without asking for the
/// enabled channels before every step: each round takes the channels enabled when it starts,
/// ascending, each once per message it then holds. O(messages · log channels) where a policy
/// loop is O(messages · channels), which matters for closed loops of 100 robots. Appends each
/// step's trace entry to `trace` when given; returns the steps applied. Throws
/// std::runtime_error after `max_steps` steps (a livelock).
std::int64_t DeliverInLockstep(World& world, std::int64_t max_steps, std::vector<TraceEntry>* trace = nullptr);

/// Uniformly random among the enabled channels.
class RandomPolicy final : public Policy {
 public:
  explicit RandomPolicy(std::uint64_t seed) : rng_(seed) {}
  [[nodiscard]] ChannelKey Choose(const World& world, std::span<const ChannelKey> enabled) override;

 private:
  std::mt19937_64 rng_;
};

/// Probabilistic concurrency testing (Burckhardt et al., ASPLOS 2010), with channels in the
/// role of threads: each channel gets a random priority when first seen (all above d), the
/// highest-priority enabled channel runs, and at d − 1 random change points among the first
/// `expected_steps` steps the running channel drops to priority d − i. Finds every bug of
/// depth d with probability at least 1 / (n k^(d−1)).
class PctPolicy final : public Policy {
 public:
  /// Throws std::invalid_argument when depth < 1 or expected_steps < 1.
  PctPolicy(std::uint64_t seed, int depth, std::int64_t expected_steps);
  [[nodiscard]] ChannelKey Choose(const World& world, std::span<const ChannelKey> enabled) override;

 private:
  std::mt19937_64 rng_;
  int depth_;
  std::vector<std::int64_t> change_points_;  // ascending step indices
  std::map<ChannelKey, std::uint64_t> priority_;
  std::int64_t step_ = 0;
};

/// Smallest enabled channel: the canonical completion of a partial schedule.
class FirstEnabledPolicy final : public Policy {
 public:
  [[nodiscard]] ChannelKey Choose(const World& world, std::span<const ChannelKey> /*enabled*/) override {
    return world.FirstEnabled();
  }
  [[nodiscard]] bool ReadsEnabled(const World& /*world*/) override { return false; }
};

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

/// Faults, off by default. Grammar (comma-separated, each key at most once):
///   drop=P, dup=P, delay=P      rates per delivery, drop in [0, 1], dup and delay in [0, 0.99]
///                               (at 1 a run never ends); delay moves the head behind the
///                               other messages of its channel: bounded by that channel's length;
///   partition=R+R+…@A-B         robots R cut off for epochs A … B (0 ≤ A ≤ B);
///   crash=R@E                   robot R crash-stops at epoch E ≥ 0;
///   seed=N                      the fault stream's seed (default: the run's).
/// Reordering across channels is the schedule's business (random, pct): every channel is FIFO.
struct FaultSpec {
  double drop = 0.0;
  double duplicate = 0.0;
  double delay = 0.0;
  std::optional<Partition> partition;
  std::optional<Crash> crash;
  std::optional<std::uint64_t> seed;  ///< Defaults to the run's seed.

  /// True when any fault is configured.
  [[nodiscard]] bool any() const { return drop > 0.0 || duplicate > 0.0 || delay > 0.0 || partition || crash; }
  /// True when robot `robot` has crashed by `epoch`.
  [[nodiscard]] bool Crashed(int robot, int epoch) const { return crash && crash->robot == robot && epoch >= crash->epoch; }
  /// True when a message of `epoch` from `from` to `to` (robots, not the harness) cannot pass:
  /// the partition separates them, or either has crashed.
  [[nodiscard]] bool Cut(int from, int to, int epoch) const;
};

/// Parses the `--faults` grammar. Throws std::invalid_argument with a one-line message
/// naming the offending item (unknown or repeated key, bad number, rate outside [0, 1], bad
/// robot set or epoch span).
[[nodiscard]] FaultSpec ParseFaultSpec(const std::string& text);

/// The spec in its grammar (ParseFaultSpec(FormatFaultSpec(s)) == s up to rate rounding).
[[nodiscard]] std::string FormatFaultSpec(const FaultSpec& spec);

/// Turns a chosen delivery into a fault: a drop when FaultSpec::Cut holds for the head
/// message (its session is the epoch), else by the configured rates, checked in the order
/// drop, dup, delay (delay only when the channel holds another message to overtake it).
/// Harness messages (ticks, delivery reports) are never faulted.
class FaultInjector {
 public:
  FaultInjector(const FaultSpec& spec, std::uint64_t seed) : spec_(spec), rng_(seed) {}
  /// The action for delivering from `channel` now.
  [[nodiscard]] Action Decide(const World& world, const ChannelKey& channel);

 private:
  FaultSpec spec_;
  std::mt19937_64 rng_;
};

}  // namespace cuvtrack::network
