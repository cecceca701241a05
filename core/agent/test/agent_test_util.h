#pragma once
/// @file
/// A minimal in-order driver for agent unit tests (the real harness lives in harness/network).

#include <memory>
#include <vector>

#include "core/agent/agent.h"

namespace cuvtrack::agent::testing {

/// Starts every agent (in vector order), then delivers messages in global FIFO order until
/// none is left or `max_deliveries` is reached. Returns the number of messages delivered.
/// Throws std::invalid_argument on a message to an unknown robot.
int RunFifo(std::vector<std::unique_ptr<Agent>>& agents, int max_deliveries = 100000);

}  // namespace cuvtrack::agent::testing
