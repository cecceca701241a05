#pragma once
/// @file
/// Everything cuvtrack_node does between its ROS callbacks and the agent, behind a header of
/// plain C++17 values: ROS 1's generated messages do not compile as C++20 (they use
/// std::allocator<void>::rebind), so the ROS translation units are C++17 and see only this.
/// The node (robot_node.cpp) copies message fields in and out; the bridge maps them with
/// AgentPort, DetectMarkers and ros_mapping (no algorithm of its own either).
///
/// Epochs come from the clock (EpochClock): epoch k starts at t₀ + k Δt on ROS time, for
/// every robot of the team alike. OnTimer ticks the agent once per epoch as soon as a pose
/// arrived; the tick carries the last pose (q̂, and ρ = c √λ_max(Σ) grown by v_max times the
/// pose's age, so that the ball still holds the robot; a pose older than max_pose_age is not
/// used) and, from epoch 1 on, the markers of the
/// last scan not used yet (bearings rotated by ψ into the world frame). A robot that was paused
/// or restarted ticks at the team's epoch and rejoins there (robot::RobotAgent::rejoins).
/// Within an epoch: retransmission timer rounds every Δt / kTimerRoundsPerEpoch, then at
/// t₀ + (k + f) Δt (f = BridgeSettings::deadline_fraction) the deadline, which ends an
/// unfinished epoch degraded with what arrived, as the harness's deadline does. When the agent
/// finishes the epoch, the output holds its publications: the cmd_vel (TrackDisplacement of
/// u Δt from ψ), the owned cell, the estimated targets, the status line.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "turtlebot3/burger.h"

namespace cuvtrack::tb3 {

struct BridgePoint {
  double x = 0.0;
  double y = 0.0;
};

/// A cmd_vel.
struct BridgeTwist {
  double linear = 0.0;   ///< linear.x, m/s.
  double angular = 0.0;  ///< angular.z, rad/s.
};

/// What the node publishes when an epoch finished.
struct EpochPublication {
  int epoch = 0;
  double linear = 0.0;     ///< cmd_vel linear.x, m/s.
  double angular = 0.0;    ///< cmd_vel angular.z, rad/s.
  double tick_time = 0.0;  ///< The ROS time the epoch's tick came at (the command's stamp).
  std::vector<BridgePoint> cell;
  std::vector<BridgePoint> targets;
  std::string status;
};

/// The flight recorder's settings (flight_recorder.h); an empty directory turns it off.
struct RecordSettings {
  std::string directory;
  std::int64_t part_bytes = 8 << 20;  ///< Rotate a part before it exceeds this many bytes.
  std::int64_t max_bytes = 64 << 20;  ///< Stop recording before all parts exceed this.
};

struct BridgeOutput {
  std::vector<std::vector<std::uint8_t>> radio;  ///< Wire bytes to publish, in order.
  std::optional<EpochPublication> finished;      ///< Set when the agent finished an epoch.
  bool rejected_tick = false;                    ///< The agent rejected the tick (logged by the node).
  bool decode_error = false;                     ///< The radio bytes did not decode.
};

/// Retransmission timer rounds per epoch on ROS time: rounds 1 … n − 1 at k Δt / n after the tick.
inline constexpr int kTimerRoundsPerEpoch = 10;

/// What the node's parameters say (robot_node.cpp lists them).
struct BridgeSettings {
  std::string config;          ///< The team file (cuvtrack_node) or protocol scenario (cuvtrack_protocol_node).
  int id = 0;                  ///< This robot's id in the team.
  std::string lidar = "lds01"; ///< "lds01" or "lds02".
  std::string log;             ///< epoch_log.h records for the checker (empty: none).
  RecordSettings record;       ///< The flight recorder.
  /// The deadline of epoch k at t₀ + (k + f) Δt, 0 < f ≤ 1.
  double deadline_fraction = 0.8;
  /// t₀ of the epochs, ROS time in s; unset: Δt (the simulator's first tick).
  std::optional<double> epoch_origin;
  /// A pose older than this at the tick is not used (s); unset: Δt / 2.
  std::optional<double> max_pose_age;
  /// Where the LiDAR sits in base_footprint (m; the Burger's base_scan by default): its
  /// markers are measured from the base (FromSensorToBase) before the filter sees them.
  double scan_offset_x = kBurgerScanOffsetX;
  double scan_offset_y = 0.0;
};

/// The agent a bridge runs and what it needs to know of its team (bridge_agent.h).
struct BridgeAgent;

class RobotBridge {
 public:
  /// Wraps `agent` (not null). Throws std::invalid_argument for a bad lidar name or deadline
  /// fraction, std::runtime_error for a log or record directory that cannot be written.
  RobotBridge(std::unique_ptr<BridgeAgent> agent, const BridgeSettings& settings);
  ~RobotBridge();
  RobotBridge(const RobotBridge&) = delete;
  RobotBridge& operator=(const RobotBridge&) = delete;

  [[nodiscard]] int id() const;
  [[nodiscard]] int team_size() const;
  [[nodiscard]] double time_step() const;

  /// An amcl_pose: position, orientation quaternion, covariance entries (xx, xy, yx, yy).
  /// Returns false (and counts it) when a value is not finite or Σ is not PSD.
  bool OnPose(double stamp, double x, double y, const std::array<double, 4>& quaternion, const std::array<double, 4>& covariance);
  /// A scan (sensor_msgs/LaserScan fields).
  void OnScan(double stamp, double angle_min, double angle_increment, const std::vector<float>& ranges,
              const std::vector<float>& intensities);
  [[nodiscard]] BridgeOutput OnRadio(const std::vector<std::uint8_t>& bytes);
  /// Called with the ROS time by a timer faster than Δt: ticks the agent on the clock, and
  /// in between fires its timers (robot::EncodeTimer) while its epoch is unfinished, round k
  /// at (k + 1) Δt / kTimerRoundsPerEpoch after the tick (round 0 ends beacon collection,
  /// later rounds pull again what a stalled epoch waits for), then its deadline.
  [[nodiscard]] BridgeOutput OnTimer(double now);

  /// The cmd_vel to send at `now` (the node sends it at ~cmd_rate): the last finished epoch's
  /// arc while it is not older than one epoch (from its tick) and the newest pose not older than
  /// Δt + max_pose_age; otherwise zero. The arc's twist is constant, so sending it again and
  /// again drives the one arc the epoch planned, and a base that stops on a silent command
  /// (the Burger's 0.5 s) keeps driving.
  [[nodiscard]] BridgeTwist CommandAt(double now) const;
  /// One line of counters ("counters robot <i> epochs <n> decode_errors <n> …").
  [[nodiscard]] std::string Counters() const;
  [[nodiscard]] std::int64_t decode_errors() const;
  /// Appends Counters() and, when the agent is blocked, Waits() to the log.
  void WriteCounters();
  /// What the agent is blocked on: "waits robot <i>: <kind> from <peer>, …" (empty when it
  /// is not blocked).
  [[nodiscard]] std::string Waits() const;
  /// One line about the flight recorder ("record events <n> bytes <n> parts <n> truncated
  /// <0|1> failed <0|1>"), or "record off".
  [[nodiscard]] std::string RecordStatus() const;

 private:
  [[nodiscard]] BridgeOutput TickAt(double now, int epoch);
  [[nodiscard]] BridgeOutput DeadlineOrRetransmit(double now);

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The bridge of a robot of a team file (onboard/team_file.h): robot settings.id's
/// robot::RobotAgent. Throws std::invalid_argument (naming the file) for a file that cannot be
/// read or is not a team file, an id outside the team, or bad settings.
[[nodiscard]] std::unique_ptr<RobotBridge> MakeRobotBridge(const BridgeSettings& settings);

}  // namespace cuvtrack::tb3
