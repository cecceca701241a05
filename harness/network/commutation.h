#pragma once
/// @file
/// Checking an agent's commutation rule (agent::Agent::Commutes) against what the agent does:
/// the explorer's commuting reductions trust the rule, and the checks here are how tests make
/// sure that trust is deserved.

#include "core/agent/agent.h"
#include "core/messages/message.h"

namespace cuvtrack::network {

/// What handling two messages in both orders showed at one agent state.
struct CommuteCheck {
  bool same_state = false;    ///< AppendState equal after a·b and after b·a.
  bool same_outboxes = false;  ///< Each message's outbox the same whichever came first.
  bool disjoint = false;       ///< The two outboxes share no receiver (a broadcast reaches all).
  /// Per receiver, the same messages in the same order after a·b as after b·a (a broadcast
  /// counted for every receiver): the world's channels end alike, whichever step sent what.
  bool same_channels = false;
  /// The commutation Agent::CommutesWithEveryPriorDelivery promises (with every message
  /// that can come first): the world after both orders is the same.
  [[nodiscard]] bool same_world() const { return same_state && same_channels; }
  /// The commutation Agent::Commutes promises: with all three, the two deliveries swap in any
  /// world without changing its state or who sent which message.
  [[nodiscard]] bool commutes() const { return same_state && same_outboxes && disjoint; }
};

/// Handles `a` then `b`, and `b` then `a`, on copies of `agent` (OnTick for a kStart, else
/// OnMessage) and compares. `agent` is not changed.
[[nodiscard]] CommuteCheck CheckCommutation(const agent::Agent& agent, const messages::Message& a, const messages::Message& b);

}  // namespace cuvtrack::network
