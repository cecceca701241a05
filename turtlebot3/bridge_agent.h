#pragma once
/// @file
/// What a RobotBridge runs (C++20, not seen by the ROS translation units): the agent and what
/// the bridge must know of its team. Built by MakeRobotBridge from a team file, or by
/// MakeProtocolBridge (protocol_bridge.h) from a protocol scenario of the harness.

#include <memory>

#include <nlohmann/json.hpp>

#include "core/agent/agent.h"

namespace cuvtrack::tb3 {

struct BridgeAgent {
  std::unique_ptr<agent::Agent> agent;
  int team_size = 0;
  double time_step = 0.1;  ///< Δt; protocol scenarios have no epochs (the timer only starts them).
  double confidence = 0.0; ///< c of ρ = c √λ_max(Σ).
  double max_speed = 0.0;  ///< v_max: how far the robot may have gone since its last pose.
  /// The document the agent was built from; every recording's header embeds it, so that a
  /// replay builds the same agents.
  nlohmann::json document;
};

}  // namespace cuvtrack::tb3
