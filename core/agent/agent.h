#pragma once
/// @file
/// The agent interface: a deterministic reactor (docs/design.md §5).
///
/// An agent consumes one event at a time (the start tick or a message) and returns the
/// messages it sends in response. It never blocks, sleeps, reads a clock, spawns a thread or
/// touches global state; "waiting for a reply" is explicit state reported by waiting_for().
/// Nothing here knows about the harness, so the same agents run in a ROS node.

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/messages/message.h"

namespace cuvtrack::agent {

/// Messages an agent sends in response to one event, in sending order.
using Outbox = std::vector<messages::Message>;

/// "I cannot proceed until `peer` sends me a message of `kind`."
struct Wait {
  int peer = 0;
  messages::Kind kind = messages::Kind::kReply;
  [[nodiscard]] bool operator==(const Wait&) const = default;
};

/// A robot's protocol logic. Implementations are value-like: Clone() copies the whole state.
class Agent {
 public:
  virtual ~Agent() = default;

  /// This robot's id.
  [[nodiscard]] virtual int id() const = 0;

  /// The start tick: begin the protocol.
  [[nodiscard]] virtual Outbox OnStart() = 0;

  /// A tick that carries what the robot senses (a kStart from the harness, session = epoch,
  /// payload as the agent defines it). Agents without inputs ignore the payload: OnStart().
  [[nodiscard]] virtual Outbox OnTick(const messages::Message& tick) {
    static_cast<void>(tick);
    return OnStart();
  }

  /// One message addressed to this robot. Throws std::invalid_argument when `message.to` is
  /// not this robot (misuse by the caller); unexpected but well-addressed messages are
  /// tolerated and ignored.
  [[nodiscard]] virtual Outbox OnMessage(const messages::Message& message) = 0;

  /// OnTick, appending the messages to `*out` instead of returning them: a host that reuses
  /// one outbox across events (its capacity kept) allocates none per event. By default the
  /// messages of OnTick, moved in.
  virtual void OnTickInto(const messages::Message& tick, Outbox* out) { AppendAll(OnTick(tick), out); }

  /// OnMessage, appending to `*out` (as OnTickInto). By default the messages of OnMessage,
  /// moved in; an agent that overrides it returns the same messages from both.
  virtual void OnMessageInto(const messages::Message& message, Outbox* out) { AppendAll(OnMessage(message), out); }

  /// Messages this robot is blocked on, ascending by peer; empty when it is not blocked.
  [[nodiscard]] virtual std::vector<Wait> waiting_for() const = 0;

  /// True when the robot has completed its part of the protocol (it may still answer others).
  [[nodiscard]] virtual bool finished() const = 0;

  /// The agent's commutation rule, for partial-order reduction: true only when, from every
  /// state this agent can reach, handling `a` and `b` (messages from different senders, each
  /// by OnMessage, or OnTick for a kStart) in either order leaves the same state
  /// (AppendState), each of the two sends the same messages whichever comes first, and the
  /// two send to no common robot (a broadcast reaches all): then swapping the two deliveries
  /// changes nothing in any world (network::CheckCommutation tests exactly this). A pure,
  /// symmetric function of the two messages and the agent's configuration; false by default.
  [[nodiscard]] virtual bool Commutes(const messages::Message& a, const messages::Message& b) const {
    static_cast<void>(a);
    static_cast<void>(b);
    return false;
  }

  /// False only when Commutes(a, b) is false for every b: a delivery of `a` is then ordered
  /// with every other delivery to this agent. False by default, as the default Commutes.
  [[nodiscard]] virtual bool MayCommute(const messages::Message& a) const {
    static_cast<void>(a);
    return false;
  }

  /// The agent's rule for persistent-set reduction: true only when delivering `m` (in flight
  /// to this agent, from a peer or the harness) now commutes with every delivery to this agent
  /// that can come before it: for every message a peer or the harness can deliver here while
  /// `m` is in flight, from every state this agent reaches through such deliveries, handling
  /// the two in either order leaves the same state (AppendState) and the same messages, in the
  /// same order, on every channel out of this agent (who of the two sent them does not
  /// matter). Then {deliver m} alone is a persistent set: a search may take it first and drop
  /// the other orders without losing a reachable quiescent state. `in_flight` holds every
  /// message in flight to this agent, `m` included; the claim may rest on the harness's
  /// discipline that its own messages (ticks, timers) are handed out only when nothing is in
  /// flight (World::Refill). Conservative: false when unsure, and by default.
  [[nodiscard]] virtual bool CommutesWithEveryPriorDelivery(const messages::Message& m,
                                                            std::span<const messages::Message* const> in_flight) const {
    static_cast<void>(m);
    static_cast<void>(in_flight);
    return false;
  }

  /// A deep copy.
  [[nodiscard]] virtual std::unique_ptr<Agent> Clone() const = 0;

  /// Makes this agent a copy of `other` (as Clone would give) when `other` is of this agent's
  /// type, keeping this one's buffers, and returns true; returns false, changing nothing, when
  /// it cannot. For a host that copies a team run after run (network::World reuses the agents
  /// of its previous run). False by default: the host clones instead.
  [[nodiscard]] virtual bool AssignFrom(const Agent& other) {
    static_cast<void>(other);
    return false;
  }

  /// Appends a canonical encoding of the complete state: two agents with equal encodings
  /// react identically to every future event.
  virtual void AppendState(std::string* out) const = 0;

 protected:
  Agent() = default;
  Agent(const Agent&) = default;
  Agent& operator=(const Agent&) = default;

  /// Moves the messages of `from` to the end of `*out`.
  static void AppendAll(Outbox from, Outbox* out) {
    if (out->empty()) {
      *out = std::move(from);
      return;
    }
    for (messages::Message& m : from) out->push_back(std::move(m));
  }
};

/// Sorted-vector id sets, the canonical representation of every set in agent state.
namespace ids {

/// True when the sorted `set` contains `id`.
[[nodiscard]] bool Contains(std::span<const std::int32_t> set, std::int32_t id);

/// Inserts `id` into the sorted `set` unless present; returns true when inserted.
bool Insert(std::vector<std::int32_t>* set, std::int32_t id);

/// Removes `id` from the sorted `set` if present; returns true when removed.
bool Erase(std::vector<std::int32_t>* set, std::int32_t id);

/// The sorted, duplicate-free copy of `values`.
[[nodiscard]] std::vector<std::int32_t> Canonical(std::vector<std::int32_t> values);

}  // namespace ids

/// Builds a message from this agent (`from`) to `to`; a helper for implementations.
[[nodiscard]] messages::Message MakeMessage(messages::Kind kind, int from, int to, int session,
                                            std::vector<std::int32_t> ids = {}, geometry::Polygon region = {});

/// Throws std::invalid_argument unless `message` is addressed to `self`.
void CheckAddressedTo(const messages::Message& message, int self);

}  // namespace cuvtrack::agent
