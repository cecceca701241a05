#include "harness/network/scheduler.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace cuvtrack::network {

std::uint64_t Mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::uint64_t BoundedDraw(std::mt19937_64& rng, std::uint64_t bound) {
  // Reject the top partial block so every residue is equally likely.
  const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % bound;
  std::uint64_t x = rng();
  while (x >= limit) x = rng();
  return x % bound;
}

double UnitDraw(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

ChannelKey LockstepPolicy::Choose(const World& world, std::span<const ChannelKey> enabled) {
  while (!round_.empty() && !world.IsEnabled(round_.back())) round_.pop_back();  // faults may remove some
  if (round_.empty()) {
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

ChannelKey RandomPolicy::Choose(const World&, std::span<const ChannelKey> enabled) {
  return enabled[BoundedDraw(rng_, enabled.size())];
}

PctPolicy::PctPolicy(std::uint64_t seed, int depth, std::int64_t expected_steps) : rng_(seed), depth_(depth) {
  if (depth < 1) throw std::invalid_argument("PCT depth must be >= 1");
  if (expected_steps < 1) throw std::invalid_argument("PCT expected steps must be >= 1");
  for (int i = 1; i < depth; ++i) {
    change_points_.push_back(static_cast<std::int64_t>(BoundedDraw(rng_, static_cast<std::uint64_t>(expected_steps))));
  }
  std::sort(change_points_.begin(), change_points_.end());
}

ChannelKey PctPolicy::Choose(const World&, std::span<const ChannelKey> enabled) {
  const ChannelKey* best = nullptr;
  std::uint64_t best_priority = 0;
  for (const ChannelKey& c : enabled) {
    auto [it, inserted] = priority_.try_emplace(c, 0);
    // Fresh priorities live above every change-point priority (1 .. d − 1).
    if (inserted) it->second = static_cast<std::uint64_t>(depth_) + (rng_() >> 1);
    if (best == nullptr || it->second > best_priority) {
      best = &c;
      best_priority = it->second;
    }
  }
  for (std::size_t i = 0; i < change_points_.size(); ++i) {
    if (change_points_[i] == step_) {
      priority_[*best] = static_cast<std::uint64_t>(depth_) - 1 - i;  // d − (i + 1)
    }
  }
  ++step_;
  return *best;
}

FaultSpec ParseFaultSpec(const std::string& text) {
  FaultSpec spec;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos) throw std::invalid_argument("--faults: '" + item + "' is not KEY=VALUE");
    const std::string key = item.substr(0, eq);
    const std::string value = item.substr(eq + 1);
    if (key == "seed") {
      std::uint64_t seed = 0;
      const auto [ptr, ec] = std::from_chars(value.data(), value.data() + value.size(), seed);
      if (ec != std::errc() || ptr != value.data() + value.size()) throw std::invalid_argument("--faults: seed '" + value + "' is not an unsigned integer");
      spec.seed = seed;
      continue;
    }
    double* rate = key == "drop" ? &spec.drop : key == "dup" ? &spec.duplicate : key == "delay" ? &spec.delay : nullptr;
    if (rate == nullptr) throw std::invalid_argument("--faults: unknown key '" + key + "' (expected drop, dup, delay, seed)");
    std::size_t used = 0;
    double p = 0.0;
    try {
      p = std::stod(value, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != value.size() || !std::isfinite(p)) throw std::invalid_argument("--faults: " + key + " '" + value + "' is not a number");
    if (p < 0.0 || p > 1.0) throw std::invalid_argument("--faults: " + key + " must be in [0, 1], got " + value);
    *rate = p;
  }
  return spec;
}

Action FaultInjector::Decide(const World& world, const ChannelKey& channel) {
  if (!spec_.any() || channel.from == messages::kHarnessId) return Action::kDeliver;  // starts are not network traffic
  if (spec_.drop > 0.0 && UnitDraw(rng_) < spec_.drop) return Action::kDrop;
  if (spec_.duplicate > 0.0 && UnitDraw(rng_) < spec_.duplicate) return Action::kDuplicate;
  if (spec_.delay > 0.0 && world.Pending(channel) > 1 && UnitDraw(rng_) < spec_.delay) return Action::kDelay;
  return Action::kDeliver;
}

}  // namespace cuvtrack::network
