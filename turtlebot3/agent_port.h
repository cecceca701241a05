#pragma once
/// @file
/// A robot::RobotAgent behind a radio of wire bytes: what cuvtrack_node does between its ROS
/// topics and the agent, with no ROS type in it (so it is tested without a master, and the
/// node holds no algorithm of its own).
///
/// The radio is one broadcast channel every robot hears (the /cuvtrack/radio topic). A message
/// is its messages::Encode bytes. A receiver keeps a broadcast (to = kBroadcastId, addressed to
/// itself on arrival) and a unicast to itself, and drops its own messages and unicasts to
/// others. Like a broadcast radio, it tells its agent nothing of who heard a beacon: the agent
/// learns its neighbours from what it hears, and its beacon timer (Timer round 0, which the
/// node fires some time after the tick) ends beacon collection.
///
/// Bad input never escapes: undecodable bytes are counted (decode_errors), a tick the agent
/// rejects (an estimate outside E) is counted (bad_ticks), and so is a message the agent
/// produced that cannot be encoded (encode_errors), and so is a message on which the agent
/// threw (agent_errors).
///
/// The agent is a robot::RobotAgent (the robot's whole pipeline) or any other agent::Agent of
/// the harness's protocol scenarios (harness/network/README.md), which gets one start event
/// (Start) and then only messages. Every event handed to the agent is reported, in order, to
/// an EventObserver (the flight recorder, flight_recorder.h).

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "core/robot/robot_agent.h"

namespace cuvtrack::tb3 {

/// Wire bytes for the radio.
using Bytes = std::vector<std::uint8_t>;

class AgentPort;

/// Told of every event the port hands to its agent, right after the agent handled it.
class EventObserver {
 public:
  virtual ~EventObserver() = default;
  /// `input`: the message as the agent got it (to = its id); `sent`: the wire bytes it sent in
  /// response, in order; `epoch_finished`: the event finished the agent's epoch.
  virtual void OnEvent(const messages::Message& input, std::span<const Bytes> sent, const AgentPort& port, bool epoch_finished) = 0;

 protected:
  EventObserver() = default;
  EventObserver(const EventObserver&) = default;
  EventObserver& operator=(const EventObserver&) = default;
};

class AgentPort {
 public:
  /// What a call produced.
  struct Result {
    std::vector<Bytes> radio;     ///< To publish, in order.
    bool epoch_finished = false;  ///< The agent finished its current epoch during the call.
  };

  /// Throws std::invalid_argument unless 0 ≤ agent.id() < team_size.
  AgentPort(robot::RobotAgent agent, int team_size);
  /// Any agent (a protocol scenario's). Throws std::invalid_argument as above or on null.
  AgentPort(std::unique_ptr<agent::Agent> agent, int team_size);

  /// Hands the agent its tick (robot::EncodeTick).
  [[nodiscard]] Result Tick(const robot::TickInput& tick);
  /// Hands the agent timer `round` of `epoch` (robot::EncodeTimer): round 0 ends beacon
  /// collection, later rounds make a stalled robot pull what it waits for. Nothing for a bad
  /// epoch or round.
  [[nodiscard]] Result Timer(int epoch, int round);
  /// Hands the agent the deadline of `epoch` (robot::EncodeDeadline): an unfinished epoch ends
  /// degraded with what arrived. Nothing for a negative epoch.
  [[nodiscard]] Result Deadline(int epoch);
  /// Hands the agent the driver's start event (agent::MakeMessage(kStart, kDriverId, id, id),
  /// as network::World queues it) once; later calls do nothing.
  [[nodiscard]] Result Start();
  /// Hands the agent what the radio carried, if it is for it.
  [[nodiscard]] Result Receive(std::span<const std::uint8_t> bytes);

  /// The robot agent. Throws std::logic_error when the port holds another kind of agent.
  [[nodiscard]] const robot::RobotAgent& agent() const;
  /// The robot agent, or null for a protocol scenario's agent.
  [[nodiscard]] const robot::RobotAgent* robot_agent() const { return robot_; }
  /// The agent, whatever its kind.
  [[nodiscard]] const agent::Agent& base_agent() const { return *agent_; }
  /// True when the agent may take the next tick (none yet, or the current epoch is done).
  [[nodiscard]] bool ready_for_tick() const;
  /// Reports every later event to `observer` (null: none); the observer must outlive the port.
  void set_observer(EventObserver* observer) { observer_ = observer; }
  [[nodiscard]] std::int64_t decode_errors() const { return decode_errors_; }
  [[nodiscard]] std::int64_t bad_ticks() const { return bad_ticks_; }
  [[nodiscard]] std::int64_t encode_errors() const { return encode_errors_; }
  /// Messages on which the agent threw (counted, never propagated).
  [[nodiscard]] std::int64_t agent_errors() const { return agent_errors_; }
  [[nodiscard]] std::int64_t received() const { return received_; }
  /// Received messages of an epoch the robot had already left (handed over; it ignores them).
  [[nodiscard]] std::int64_t past_epoch_messages() const { return past_epoch_messages_; }
  [[nodiscard]] int team_size() const { return team_size_; }

 private:
  Result Run(const messages::Message& input, bool tick);
  // True (once per epoch) when the agent's current epoch is done and was not reported yet.
  bool TakeEpochFinished();

  std::unique_ptr<agent::Agent> agent_;
  const robot::RobotAgent* robot_ = nullptr;  // agent_ when it is one
  EventObserver* observer_ = nullptr;
  bool started_ = false;
  int team_size_;
  std::int64_t decode_errors_ = 0;
  std::int64_t bad_ticks_ = 0;
  std::int64_t encode_errors_ = 0;
  std::int64_t agent_errors_ = 0;
  std::int64_t received_ = 0;
  std::int64_t past_epoch_messages_ = 0;
  int reported_epoch_ = -1;
};

}  // namespace cuvtrack::tb3
