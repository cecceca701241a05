// Control: the target of the epoch and its motion command, and the tracking output.
#include "core/robot/robot_agent.h"

#include "core/phd/extraction.h"

namespace cuvtrack::robot {

using geometry::Polygon;
using geometry::Vec2;

std::optional<Vec2> RobotAgent::WeightedCentroid(const Polygon& cell) const {
  if (phd_) {
    double mass = 0.0;
    Vec2 moment = Vec2::Zero();
    const std::vector<std::int32_t>& ids = phd_->particle_ids();
    for (std::size_t k = 0; k < ids.size(); ++k) {
      const double w = phd_->particle_weights()[k];
      mass += w;
      moment += w * config_.phd->grid.Position(ids[k]);
    }
    if (!(mass > 0.0)) return std::nullopt;
    return Vec2(moment / mass);
  }
  if (config_.density_sigma > 0.0) {
    return control::GaussianMixtureCentroid(cell, tick_.density_means, config_.density_sigma, config_.density_cutoff_sigmas);
  }
  return std::nullopt;
}

void RobotAgent::FinishEpoch() {
  EpochOutput o = *knowledge_.at(epoch_)->output;
  const auto before = knowledge_.find(epoch_ - 1);
  o.recovering = before != knowledge_.end() && before->second->output && before->second->output->degraded.has_value();
  o.target = control::ChooseTarget(o.owned_cell, config_.goal, WeightedCentroid(o.owned_cell));
  if (o.degraded || knowledge_.at(epoch_)->missed_peer) {
    o.command = HoldCommand();
  } else {
    const geometry::RobotCells& safe = o.safety_cells ? *o.safety_cells : o.cells;
    o.command = control::DecideMotion(config_.method, tick_.estimate, safe.voronoi, safe.car, o.target, config_.motion);
  }
  knowledge_.at(epoch_).mut().output = o;
  std::vector<EpochOutput>& outputs = outputs_.mut();
  if (!config_.record_history) outputs.clear();
  outputs.push_back(std::move(o));
  stage_ = Stage::kDone;
}

control::MotionCommand RobotAgent::HoldCommand() const {
  // Holding is safe whatever it missed: it stays where its last certified cell put it, and a
  // robot that heard it keeps clear of its ball (Prop. 2).
  return control::MotionCommand{.goal = tick_.estimate, .velocity = Vec2::Zero(), .mode = control::MotionMode::kNoSafeRegion};
}

std::vector<Vec2> RobotAgent::EstimatedTargets() const {
  if (!phd_) return {};
  std::vector<double> weights(static_cast<std::size_t>(config_.phd->grid.size()), 0.0);
  for (std::size_t k = 0; k < phd_->particle_ids().size(); ++k) {
    weights[static_cast<std::size_t>(phd_->particle_ids()[k])] = phd_->particle_weights()[k];
  }
  return phd::ExtractTargetPositions(config_.phd->grid, weights);
}

}  // namespace cuvtrack::robot
