#include "harness/network/scheduler.h"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>

namespace cuvtrack::network {
namespace {

constexpr std::array<std::string_view, 4> kStrategyNames = {"lockstep", "random", "pct", "exhaustive"};

}  // namespace

std::string_view StrategyName(Strategy strategy) { return kStrategyNames.at(static_cast<std::size_t>(strategy)); }

std::optional<Strategy> StrategyFromName(std::string_view name) {
  for (std::size_t k = 0; k < kStrategyNames.size(); ++k) {
    if (kStrategyNames[k] == name) return static_cast<Strategy>(k);
  }
  return std::nullopt;
}

bool LockstepPolicy::ReadsEnabled(const World& world) {
  while (!round_.empty() && !world.IsEnabled(round_.back())) round_.pop_back();  // faults may remove some
  return round_.empty();
}

ChannelKey LockstepPolicy::Choose(const World& world, std::span<const ChannelKey> enabled) {
  if (ReadsEnabled(world)) {
    for (auto it = enabled.rbegin(); it != enabled.rend(); ++it) {
      round_.insert(round_.end(), world.Pending(*it), *it);
    }
  }
  const ChannelKey next = round_.back();
  round_.pop_back();
  return next;
}

std::int64_t DeliverInLockstep(World& world, std::int64_t max_steps, std::vector<TraceEntry>* trace) {
  std::int64_t steps = 0;
  std::vector<ChannelKey> enabled;
  std::vector<ChannelKey> round;
  while (!world.Quiescent()) {
    world.Enabled(&enabled);
    round.clear();
    for (const ChannelKey& channel : enabled) round.insert(round.end(), world.Pending(channel), channel);
    for (const ChannelKey& channel : round) {
      if (steps == max_steps) throw std::runtime_error("lockstep delivery did not settle within " + std::to_string(max_steps) + " steps");
      if (trace != nullptr) {
        trace->push_back(world.Apply(Step{channel, Action::kDeliver}));
      } else {
        world.Deliver(channel);
      }
      ++steps;
    }
  }
  return steps;
}

ChannelKey RandomPolicy::Choose(const World& world, std::span<const ChannelKey> /*enabled*/) {
  // The same draw and the same channel as from the list (pinned traces depend on it).
  return world.NthEnabled(BoundedDraw(rng_, world.EnabledCount()));
}

PctPolicy::PctPolicy(std::uint64_t seed, int depth, std::int64_t expected_steps) : rng_(seed), depth_(depth) {
  if (depth < 1) throw std::invalid_argument("PCT depth must be >= 1");
  if (expected_steps < 1) throw std::invalid_argument("PCT expected steps must be >= 1");
  for (int i = 1; i < depth; ++i) {
    change_points_.push_back(static_cast<std::int64_t>(BoundedDraw(rng_, static_cast<std::uint64_t>(expected_steps))));
  }
  std::sort(change_points_.begin(), change_points_.end());
}

void PctPolicy::CatchUp(const World& world) {
  fresh_.clear();
  const std::optional<std::span<const ChannelKey>> opened = world_ == &world ? world.OpenedSince(opened_) : std::nullopt;
  if (opened) {
    for (const ChannelKey& c : *opened) {
      if (world.IsEnabled(c)) fresh_.push_back(c);
    }
    std::sort(fresh_.begin(), fresh_.end());
    fresh_.erase(std::unique(fresh_.begin(), fresh_.end()), fresh_.end());
  } else {
    // Another world, or one that forgot: start over from the list, as the listing did.
    for (const auto& entry : running_) priority_[entry.second].running = false;
    running_.clear();
    world.Enabled(&fresh_);
  }
  // Ascending, as the listing drew them.
  for (const ChannelKey& c : fresh_) {
    auto [it, inserted] = priority_.try_emplace(c);
    // Fresh priorities live above every change-point priority (1 .. d − 1).
    if (inserted) it->second.priority = static_cast<std::uint64_t>(depth_) + (rng_() >> 1);
    if (!it->second.running) {
      running_.emplace(it->second.priority, c);
      it->second.running = true;
    }
  }
  world_ = &world;
  opened_ = world.OpenedCount();
}

void PctPolicy::Reprioritize(const ChannelKey& channel, std::uint64_t priority) {
  Seen& seen = priority_.at(channel);
  running_.erase({seen.priority, channel});
  seen.priority = priority;
  running_.emplace(priority, channel);
}

ChannelKey PctPolicy::Choose(const World& world, std::span<const ChannelKey> /*enabled*/) {
  CatchUp(world);
  while (!running_.empty() && !world.IsEnabled(running_.begin()->second)) {
    priority_.at(running_.begin()->second).running = false;
    running_.erase(running_.begin());
  }
  if (running_.empty()) throw std::logic_error("PctPolicy: nothing is in flight");
  const ChannelKey best = running_.begin()->second;
  for (std::size_t i = 0; i < change_points_.size(); ++i) {
    if (change_points_[i] == step_) Reprioritize(best, static_cast<std::uint64_t>(depth_) - 1 - i);  // d − (i + 1)
  }
  ++step_;
  return best;
}

std::unique_ptr<Policy> MakePolicy(Strategy strategy, std::uint64_t seed, int depth, std::int64_t expected_steps) {
  switch (strategy) {
    case Strategy::kLockstep:
      return std::make_unique<LockstepPolicy>();
    case Strategy::kRandom:
      return std::make_unique<RandomPolicy>(seed);
    case Strategy::kPct:
      return std::make_unique<PctPolicy>(seed, depth, expected_steps);
    case Strategy::kExhaustive:
      break;
  }
  throw std::invalid_argument("a single run is lockstep, random or pct, not " + std::string(StrategyName(strategy)));
}

}  // namespace cuvtrack::network
