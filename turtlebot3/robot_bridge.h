#pragma once
/// @file
/// Everything cuvtrack_node does between its ROS callbacks and the agent, behind a header of
/// plain C++17 values: ROS 1's generated messages do not compile as C++20 (they use
/// std::allocator<void>::rebind), so the ROS translation units are C++17 and see only this.
/// The node (robot_node.cpp) copies message fields in and out; the bridge maps them with
/// AgentPort, DetectMarkers and ros_mapping (no algorithm of its own either).
///
/// Epoch protocol on ROS time: OnTimer ticks the agent when TickClock says a multiple of Δt
/// was reached, the agent finished its last epoch, and a pose arrived; the tick carries the
/// last pose (q̂, ρ = c √λ_max(Σ), heading ψ) and, from epoch 1 on, the markers of the last
/// scan not used yet (bearings rotated by ψ into the world frame). When the agent finishes the
/// epoch, the output holds its publications: the cmd_vel (TrackDisplacement of u Δt from ψ),
/// the owned cell, the estimated targets, the status line.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace cuvtrack::tb3 {

struct BridgePoint {
  double x = 0.0;
  double y = 0.0;
};

/// What the node publishes when an epoch finished.
struct EpochPublication {
  int epoch = 0;
  double linear = 0.0;   ///< cmd_vel linear.x, m/s.
  double angular = 0.0;  ///< cmd_vel angular.z, rad/s.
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

class RobotBridge {
 public:
  /// Reads the scenario and builds robot `id`'s agent: for a closed-loop scenario (one with a
  /// "task", scenarios/README.md) the robot agent (MakeRobotAgent); for a protocol scenario
  /// (harness/network/README.md) that protocol's agent, which starts once the radio reaches the
  /// team and then only exchanges messages (poses and scans are ignored). lidar is "lds01" or
  /// "lds02"; log_path (may be empty) receives epoch_log.h records; `record` the flight
  /// recorder. Throws std::exception subclasses for a bad scenario, id, lidar name or record
  /// directory.
  RobotBridge(const std::string& scenario_path, int id, const std::string& lidar, const std::string& log_path,
              const RecordSettings& record = {});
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
  /// at (k + 1) Δt / kTimerRoundsPerEpoch after the tick: round 0 ends beacon collection,
  /// later rounds pull again what a stalled epoch waits for.
  [[nodiscard]] BridgeOutput OnTimer(double now);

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
  [[nodiscard]] BridgeOutput TickAt(double now);
  [[nodiscard]] BridgeOutput RetransmitIfStalled(double now);

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cuvtrack::tb3
