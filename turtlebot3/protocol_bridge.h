#pragma once
/// @file
/// The bridge of a protocol scenario's agent (harness/network/README.md), for
/// cuvtrack_protocol_node: the printed protocols on ROS, to reproduce their deadlocks on a
/// real master (C++17, as robot_bridge.h). It links the harness; cuvtrack_node does not.

#include <memory>

#include "turtlebot3/robot_bridge.h"

namespace cuvtrack::tb3 {

/// Robot settings.id's agent of the protocol scenario settings.config. It starts once the radio
/// reaches the team and then only exchanges messages (poses and scans are ignored). Throws
/// std::invalid_argument naming the file for a bad scenario or id.
[[nodiscard]] std::unique_ptr<RobotBridge> MakeProtocolBridge(const BridgeSettings& settings);

}  // namespace cuvtrack::tb3
