#pragma once
/// @file
/// Faults of the virtual network: what the `--faults` grammar configures (FaultSpec), its
/// parser and formatter, and the injector that turns a scheduled delivery into a fault.

#include <cstdint>
#include <optional>
#include <random>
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
