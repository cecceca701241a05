#pragma once
/// @file
/// A run recorded on the robots (turtlebot3/flight_recorder.h: one trace per robot, version 2
/// of harness/network/trace.h) brought back into the virtual network.
///
/// Merge. Robot i's recording is the order in which its agent got its events. A team order is
/// consistent with every robot's own order when it interleaves them and puts each received
/// message after the event that sent it (the n-th message robot i receives from j is the n-th
/// that j sent to i or to everyone: ROS delivers a publisher's messages to a subscriber in
/// order, as the virtual network's FIFO channel (j, i) does). MergeRecordings builds one such
/// order greedily: at every step the lowest robot whose next event can happen.
///
/// Replay. The team trace is re-run in network::World with the same agents (built from the
/// scenario the header embeds); a tick is the recorded kStart (it carries the recorded
/// inputs), every other event is the head of its channel, which the replayed agents produced
/// themselves. Each step checks, against the recording: the message handed over (bytes), the
/// trace entry (kind, session, payload hash), the bytes the robot sent in response, and at the
/// end of an epoch its motion command and particle weights (bit patterns). A broadcast reaches
/// every other robot (the hardware setting: one network that every robot hears).

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/robot/robot_agent.h"
#include "harness/network/run.h"
#include "harness/network/trace.h"
#include "harness/sim/sim_scenario.h"

namespace cuvtrack::sim {

/// The team of a document as the robots run it: for a team file (onboard/team_file.h, what
/// the robot node runs) its robots; one robot::RobotAgent per robot for
/// a closed-loop scenario (with "task", configured as sim::ClosedLoop does for a real radio:
/// LoopOptions::real_radio), else the agents of
/// the protocol scenario's network::BuildModel. Throws network::ScenarioError naming the field.
[[nodiscard]] std::vector<std::unique_ptr<agent::Agent>> MakeTeamAgents(const nlohmann::json& document);
/// The robot agents of a closed-loop scenario. Throws network::ScenarioError.
[[nodiscard]] std::vector<std::unique_ptr<agent::Agent>> MakeTeamAgents(const SimScenario& scenario);

/// One robot's recording, its parts joined.
struct RobotRecording {
  int robot = 0;
  std::vector<network::TraceEntry> entries;
  std::vector<network::RecordedEvent> events;
};

/// A team's recordings (or an already merged team trace).
struct TeamRecording {
  int team = 0;
  nlohmann::json scenario;
  std::vector<RobotRecording> robots;       ///< One per robot, ascending (empty when merged).
  std::optional<network::TraceFile> merged;  ///< Set when the input was a merged team trace.
};

/// Groups parsed files (name, trace) by robot and joins each robot's parts in order. Throws
/// std::invalid_argument naming the file on a file that is not a recording, a repeated or
/// missing part, recordings of different scenarios or teams, or a robot without recording.
[[nodiscard]] TeamRecording GroupRecordings(const std::vector<std::pair<std::string, network::TraceFile>>& files);

/// The team trace (header "recorded_run": {"team", "merged": true, "unmerged_events"}, the
/// scenario; version 2). Recordings that end at different points (one stopped at max_bytes,
/// a node killed) merge up to the first event that needs a message the sender's recording
/// no longer holds; "unmerged_events" counts the recorded events left out (0 for a complete
/// run). Throws std::invalid_argument on undecodable sent bytes.
[[nodiscard]] network::TraceFile MergeRecordings(const TeamRecording& team);

/// The text of a recorded trace file (header line, then one line per entry).
[[nodiscard]] std::string FormatRecordedTrace(const network::TraceFile& trace);

/// Where a replay first differs from the recording.
struct RecordedDivergence {
  std::int64_t step = 0;         ///< Index in the team trace.
  int robot = 0;                 ///< The robot whose event it is.
  std::int64_t robot_event = 0;  ///< The event's index in that robot's own recording.
  std::string what;              ///< "event", "received message", "entry", "sent messages", "epoch end".
  std::string recorded;
  std::string replayed;
};

/// How a replay of a team trace ended.
struct RecordedReplay {
  std::int64_t steps = 0;                        ///< Steps applied.
  std::optional<RecordedDivergence> divergence;  ///< The first difference, if any.
  std::int64_t in_flight = 0;                    ///< Messages still in flight at the end (sent, never received).
  std::optional<network::Deadlock> deadlock;     ///< Quiescent with unfinished robots that wait.
};

/// Replays a merged team trace. Throws std::invalid_argument (bad recorded bytes, a robot
/// outside the team) or network::ScenarioError (bad embedded scenario).
[[nodiscard]] RecordedReplay ReplayRecording(const network::TraceFile& team_trace);

/// The world after the first `prefix` steps of a merged team trace (replayed without checks),
/// as a model to explore from: what remains are the messages in flight and, for the robot
/// agents, their recorded ticks, each handed out when the network is quiet and the robot has
/// finished its epoch (the node's rule). Properties: deadlock freedom. Throws as
/// ReplayRecording and std::invalid_argument when a step of the prefix cannot be applied.
[[nodiscard]] network::Model RecordedModel(const network::TraceFile& team_trace, std::int64_t prefix);

/// The team trace of a run explored from a recording: the first `prefix` steps of
/// `team_trace` as recorded, then `schedule` (deliveries only) from RecordedModel(team_trace,
/// prefix)'s initial world, each step recorded as the flight recorder would have (message,
/// what was sent, epoch end), so ReplayRecording reproduces it. `header` extends the header.
/// Throws std::invalid_argument on a step that cannot be applied or is not a delivery.
[[nodiscard]] network::TraceFile RecordSchedule(const network::TraceFile& team_trace, std::int64_t prefix,
                                                std::span<const network::Step> schedule, const nlohmann::json& header);

}  // namespace cuvtrack::sim
