#pragma once
/// @file
/// Who goes next: the scheduling strategies, the policies of single runs and the one place
/// that builds a policy for a strategy (MakePolicy, shared by `cuv explore` and the
/// closed-loop trial). Their random choices use the portable draws of draws.h.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <span>
#include <string_view>
#include <vector>

#include "harness/network/draws.h"
#include "harness/network/faults.h"
#include "harness/network/world.h"

namespace cuvtrack::network {

/// How schedules are chosen.
enum class Strategy : std::uint8_t { kLockstep, kRandom, kPct, kExhaustive };

/// "lockstep", "random", "pct", "exhaustive".
[[nodiscard]] std::string_view StrategyName(Strategy strategy);
/// The strategy with that name, or nullopt.
[[nodiscard]] std::optional<Strategy> StrategyFromName(std::string_view name);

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

/// Uniformly random among the enabled channels: the k-th of them, ascending, for a draw k in
/// [0, World::EnabledCount()), picked by World::NthEnabled without listing them.
class RandomPolicy final : public Policy {
 public:
  explicit RandomPolicy(std::uint64_t seed) : rng_(seed) {}
  [[nodiscard]] ChannelKey Choose(const World& world, std::span<const ChannelKey> enabled) override;
  /// Never: the world picks the k-th channel in O(log robots).
  [[nodiscard]] bool ReadsEnabled(const World& /*world*/) override { return false; }

 private:
  Mt19937Lazy rng_;
};

/// Probabilistic concurrency testing (Burckhardt et al., ASPLOS 2010), with channels in the
/// role of threads: each channel gets a random priority when first seen (all above d), the
/// highest-priority enabled channel runs, and at d − 1 random change points among the first
/// `expected_steps` steps the running channel drops to priority d − i. Finds every bug of
/// depth d with probability at least 1 / (n k^(d−1)). Follows the channels the world opens
/// (World::OpenedSince) instead of listing them before each step, with the same choices: new
/// channels get their priorities in ascending order, as when listed.
class PctPolicy final : public Policy {
 public:
  /// Throws std::invalid_argument when depth < 1 or expected_steps < 1.
  PctPolicy(std::uint64_t seed, int depth, std::int64_t expected_steps);
  [[nodiscard]] ChannelKey Choose(const World& world, std::span<const ChannelKey> enabled) override;
  /// Never: it lists the channels only when it cannot follow the world's openings.
  [[nodiscard]] bool ReadsEnabled(const World& /*world*/) override { return false; }

 private:
  struct Seen {
    std::uint64_t priority = 0;
    bool running = false;  // in running_
  };
  // Highest priority first; among equals the smallest channel, which the listing picked.
  struct HigherFirst {
    bool operator()(const std::pair<std::uint64_t, ChannelKey>& a, const std::pair<std::uint64_t, ChannelKey>& b) const {
      return a.first != b.first ? a.first > b.first : a.second < b.second;
    }
  };
  // Gives the channels opened since the last Choose a priority (when first seen) and a place
  // in running_.
  void CatchUp(const World& world);
  // Sets `channel`'s priority (it is running).
  void Reprioritize(const ChannelKey& channel, std::uint64_t priority);

  Mt19937Lazy rng_;
  int depth_;
  std::vector<std::int64_t> change_points_;  // ascending step indices
  std::map<ChannelKey, Seen> priority_;
  // The channels that may be in flight, by priority: one found empty at the top leaves, and
  // comes back when the world opens it again.
  std::set<std::pair<std::uint64_t, ChannelKey>, HigherFirst> running_;
  const World* world_ = nullptr;  // the world followed, and its OpenedCount() then
  std::uint64_t opened_ = 0;
  std::vector<ChannelKey> fresh_;  // scratch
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

/// The policy of one run under `strategy`: LockstepPolicy, RandomPolicy(seed) or
/// PctPolicy(seed, depth, expected_steps). Throws std::invalid_argument for kExhaustive (a
/// search, not a policy) and as PctPolicy does.
[[nodiscard]] std::unique_ptr<Policy> MakePolicy(Strategy strategy, std::uint64_t seed, int depth, std::int64_t expected_steps);

}  // namespace cuvtrack::network
