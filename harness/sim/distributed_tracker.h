#pragma once
/// @file
/// The distributed PHD filter of a closed loop: one agent::PhdAgent per robot on a
/// network::World, fed one epoch at a time. Each epoch the harness computes every robot's
/// plan from the cells (agent::ComputePhdStepPlans), streams it to its agent
/// (PhdAgent::AppendStep), ticks the robots and delivers in lockstep until the network is
/// quiet; then it reads the particles back for the metrics and the controller. Optionally it
/// runs phd::PhdFilter on the same scans and compares bit for bit.

#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "core/agent/exchange_set.h"
#include "core/agent/phd_agent.h"
#include "core/geometry/diagram.h"
#include "harness/network/world.h"

namespace cuvtrack::sim {

/// The team geometry the PHD agents need from a diagram (geometry::ComputeDiagram): ids, the
/// owned cells (the CUV cells, or the Voronoi cells for the baseline) and their overlap lists.
[[nodiscard]] agent::TeamGeometry TeamFromDiagram(std::span<const geometry::RobotCells> cells, bool voronoi_cells,
                                                  double environment_diameter);

class DistributedTracker {
 public:
  /// Agents over the cells of epoch 0 (`initial.cuv` holds each robot's owned cell).
  /// Throws std::invalid_argument for invalid parameters.
  DistributedTracker(const phd::PhdParams& params, agent::TeamGeometry initial, bool check_oracle);

  /// One filter epoch (1, 2, …) on the cells `now` with these scans (team order; the estimate
  /// is the sensor position the filter uses). Throws std::runtime_error naming the robot if a
  /// protocol run does not finish.
  void Step(int epoch, agent::TeamGeometry now, std::span<const agent::PhdRobotStep> robots);

  /// The team's PHD after the last epoch, one weight per particle (from any holder: all copies
  /// agree bitwise).
  [[nodiscard]] const std::vector<double>& weights() const { return weights_; }
  /// Σ w x / Σ w over the particles robot `id` holds; nullopt when they weigh nothing.
  [[nodiscard]] std::optional<geometry::Vec2> Centroid(int id) const;
  [[nodiscard]] const phd::ParticleGrid& grid() const { return context_->grid; }
  [[nodiscard]] const phd::SensorModel& sensor() const { return context_->sensor; }
  /// Epochs whose PHD differed from the oracle's; nullopt without the oracle.
  [[nodiscard]] std::optional<int> mismatches() const;
  /// Messages and wire bytes sent by all robots so far.
  [[nodiscard]] agent::PhdTraffic Traffic() const;

 private:
  std::shared_ptr<const agent::PhdContext> context_;
  agent::TeamGeometry before_;
  std::unique_ptr<network::World> world_;
  std::vector<double> weights_;
  std::optional<phd::PhdFilter> oracle_;
  int mismatches_ = 0;
};

}  // namespace cuvtrack::sim
