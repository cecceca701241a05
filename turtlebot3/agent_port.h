#pragma once
/// @file
/// A robot::RobotAgent behind a radio of wire bytes: what cuvtrack_node does between its ROS
/// topics and the agent, with no ROS type in it (so it is tested without a master, and the
/// node holds no algorithm of its own).
///
/// The radio is one broadcast channel every robot hears (the /cuvtrack/radio topic). A message
/// is its messages::Encode bytes. A receiver keeps a broadcast (to = kBroadcastId, addressed to
/// itself on arrival) and a unicast to itself, and drops its own messages and unicasts to
/// others. The link layer's delivery report of a beacon (kReach, harness/network/world.h) is the
/// team roster without the sender: in the hardware setting (docs/design.md, Sec. 6 of the
/// paper: 4 robots in 4 m × 4 m, one Wi-Fi network) every robot hears every other one, and
/// ROS delivers a published message to every connected subscriber over TCP in order. The port
/// hands that report to its own agent at once.
///
/// Bad input never escapes: undecodable bytes are counted (decode_errors), a tick the agent
/// rejects (an estimate outside E) is counted (bad_ticks), and so is a message the agent
/// produced that cannot be encoded (encode_errors), and so is a message on which the agent
/// threw (agent_errors).

#include <cstdint>
#include <span>
#include <vector>

#include "core/robot/robot_agent.h"

namespace cuvtrack::tb3 {

/// Wire bytes for the radio.
using Bytes = std::vector<std::uint8_t>;

/// The kReach report of `robot`'s beacon of `epoch` in a team 0 … team_size − 1.
[[nodiscard]] messages::Message RosterReach(int robot, int team_size, int epoch);

class AgentPort {
 public:
  /// What a call produced.
  struct Result {
    std::vector<Bytes> radio;     ///< To publish, in order.
    bool epoch_finished = false;  ///< The agent finished its current epoch during the call.
  };

  /// Throws std::invalid_argument unless 0 ≤ agent.id() < team_size.
  AgentPort(robot::RobotAgent agent, int team_size);

  /// Hands the agent its tick (robot::EncodeTick).
  [[nodiscard]] Result Tick(const robot::TickInput& tick);
  /// Hands the agent what the radio carried, if it is for it.
  [[nodiscard]] Result Receive(std::span<const std::uint8_t> bytes);

  [[nodiscard]] const robot::RobotAgent& agent() const { return agent_; }
  /// True when the agent may take the next tick (none yet, or the current epoch is done).
  [[nodiscard]] bool ready_for_tick() const { return agent_.epoch() < 0 || agent_.epoch_done(); }
  [[nodiscard]] std::int64_t decode_errors() const { return decode_errors_; }
  [[nodiscard]] std::int64_t bad_ticks() const { return bad_ticks_; }
  [[nodiscard]] std::int64_t encode_errors() const { return encode_errors_; }
  /// Messages on which the agent threw (counted, never propagated).
  [[nodiscard]] std::int64_t agent_errors() const { return agent_errors_; }
  [[nodiscard]] std::int64_t received() const { return received_; }
  [[nodiscard]] int team_size() const { return team_size_; }

 private:
  Result Run(const messages::Message& input, bool tick);

  robot::RobotAgent agent_;
  int team_size_;
  std::int64_t decode_errors_ = 0;
  std::int64_t bad_ticks_ = 0;
  std::int64_t encode_errors_ = 0;
  std::int64_t agent_errors_ = 0;
  std::int64_t received_ = 0;
  int reported_epoch_ = -1;
};

}  // namespace cuvtrack::tb3
