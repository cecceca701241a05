#pragma once
/// @file
/// Deadlock analysis: when nothing is in flight but robots still wait, who waits for whom.

#include <optional>
#include <vector>

#include "core/agent/agent.h"
#include "harness/network/world.h"

namespace cuvtrack::network {

/// One edge of the wait-for graph: `waiter` needs a `wait.kind` message from `wait.peer`.
struct WaitEdge {
  int waiter = 0;
  agent::Wait wait;
  [[nodiscard]] bool operator==(const WaitEdge&) const = default;
};

/// A stuck state.
struct Deadlock {
  /// A cycle of the wait-for graph, rotated to start at its smallest id (each waits for the
  /// next, the last for the first); empty when the waits end at robots that wait for no one
  /// (e.g. one that has finished and will never send what is awaited).
  std::vector<int> cycle;
  /// Every wait of every unfinished robot, ascending by waiter then peer.
  std::vector<WaitEdge> waits;
  /// Robots that have not finished, ascending.
  std::vector<int> unfinished;
  [[nodiscard]] bool operator==(const Deadlock&) const = default;
};

/// Builds the wait-for graph of `world` (Boost.Graph) and looks for a cycle by depth-first
/// search. Returns nullopt unless the world is quiescent and some robot has not finished.
[[nodiscard]] std::optional<Deadlock> FindDeadlock(const World& world);

}  // namespace cuvtrack::network
