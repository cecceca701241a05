#pragma once
/// @file
/// The world of cuvtrack_sim_node behind a header of plain C++17 values (ROS 1 messages do
/// not compile as C++20, see robot_bridge.h). It starts from the harness's world
/// (sim::MakeInitialWorld: the same team, errors and streams as `cuv run`) and steps it with
/// the harness's models: sim::TargetTruth, sim::LocalizationError, phd::SensorModel::Simulate;
/// the robots are unicycles (IntegrateUnicycle under ClampTwist, kept in E) starting with
/// their heading towards the centre of E.
///
/// Sensing at epoch t: q̂ = clamp_E(q + e), Σ = σ_i² I with σ_i = ρ_i / c, the true heading, and
/// a 360-beam scan (RenderScan) of the walls and one reflective disc at q + r (cos b, sin b)
/// per measurement z = (r, b) the sensor model simulated (clutter included; none at t = 0).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "turtlebot3/burger.h"

namespace cuvtrack::tb3 {

struct SimRobotSensing {
  double x = 0.0, y = 0.0, heading = 0.0;  ///< Truth.
  double estimate_x = 0.0, estimate_y = 0.0;
  double variance = 0.0;                   ///< σ_i², the xx and yy covariance entries.
  std::vector<float> ranges, intensities;
};

class SimBridge {
 public:
  /// duration ≤ 0: the scenario's. lidar: "lds01" or "lds02". log_path may be empty. The
  /// LiDAR renders its scan from scan_offset (base frame, m; the Burger's by default).
  SimBridge(const std::string& scenario_path, double duration, const std::string& lidar, const std::string& log_path,
            double scan_offset_x = kBurgerScanOffsetX, double scan_offset_y = 0.0);
  ~SimBridge();
  SimBridge(const SimBridge&) = delete;
  SimBridge& operator=(const SimBridge&) = delete;

  [[nodiscard]] int robots() const;
  [[nodiscard]] int steps() const;  ///< Epochs 0 … steps are simulated.
  [[nodiscard]] double time_step() const;
  [[nodiscard]] double range_min() const;
  [[nodiscard]] double range_max() const;
  [[nodiscard]] double angle_increment() const;
  [[nodiscard]] int beams() const { return 360; }

  /// Robot k's cmd_vel (clamped to the Burger's limits; non-finite: stop).
  void SetCommand(int k, double linear, double angular);
  /// Integrates every robot for h seconds under its command.
  void Move(double h);
  /// The targets and the localization errors take one step (t − 1 → t).
  void StepWorld();
  /// The radio relay: which robots hear `bytes` (wire bytes one robot sent), by range over the
  /// true positions (the scenario's r_comm; unlimited without one) and by loss: each copy to a
  /// receiver is lost with probability `loss`, drawn from the seed, the message, the receiver
  /// and how often the same message went to it before (so a resend is a fresh draw, and the same
  /// run loses the same copies whatever order ROS delivers them in). A unicast goes to its
  /// addressee only. Undecodable bytes reach nobody. Counts what it relayed and lost.
  [[nodiscard]] std::vector<int> RadioReceivers(const std::vector<std::uint8_t>& bytes, double loss, std::uint64_t seed);
  [[nodiscard]] std::int64_t relayed() const;
  [[nodiscard]] std::int64_t lost() const;
  /// What the robots sense at epoch t (time = its stamp); appends the world record to the log.
  [[nodiscard]] std::vector<SimRobotSensing> Sense(int epoch, double time);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cuvtrack::tb3
