#pragma once
/// @file
/// A robot's fixed knowledge on the TurtleBot3 from the same scenario file the harness runs
/// (`cuv run`): the agent sim::ClosedLoop::MakeAgents configures for that robot (E, method,
/// b, r_comm, ρ̄, controller, PHD models), so a node and a virtual-network robot are the same
/// agent with the same parameters.

#include "core/robot/robot_agent.h"
#include "harness/sim/sim_scenario.h"

namespace cuvtrack::tb3 {

/// Robot `id`'s agent. Throws std::invalid_argument for an id outside the team and
/// network::ScenarioError when the team cannot be placed.
[[nodiscard]] robot::RobotAgent MakeRobotAgent(const sim::SimScenario& scenario, int id);

}  // namespace cuvtrack::tb3
