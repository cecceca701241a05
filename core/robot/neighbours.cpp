// Neighbour discovery without a delivery report: a broadcast radio never tells a robot who
// heard its beacon, so a robot learns its neighbours only from the beacons it hears, and its
// beacon timer ends the collection.
//
// Collection of epoch t closes at the first timer (the beacon timer, then retransmission
// rounds) at which every expected beacon has arrived. The expected set X_i^t holds the robots
// i heard at t − 1 that are in radio range at t whatever they did since: with estimates within
// ρ of the truth and motion of at most v_max Δt per epoch,
//   ‖q_j^t − q_i^t‖ ≤ min(‖q̂_j^{t−1} − q̂_i^t‖ + ρ_j^{t−1} + v_max Δt + ρ_i^t, diam E),
// so when that bound is at most r_comm a missing beacon of j is a loss (or a crash), never a
// robot gone out of range, and it is worth waiting and pulling for. Beacons of other robots
// are used when they arrive before collection closes, and dropped (late_beacons) after.
//
// Why the cells are certified (docs/design.md, "Certified knowledge without a delivery
// report"): a robot that can shape i's cells is within r_comm of i, so its beacon reached i's
// radio; if it was lost, either the robot is expected (and i pulled it, or its epoch ends
// degraded and uncertified), or it was not heard at t − 1 either.
#include "core/robot/robot_agent.h"

#include <algorithm>

namespace cuvtrack::robot {

using agent::Outbox;

std::vector<std::int32_t> RobotAgent::ExpectedPeers() const {
  std::vector<std::int32_t> expected;
  const auto before = knowledge_.find(epoch_ - 1);
  if (before == knowledge_.end() || !before->second->output) return expected;
  const double step = config_.motion.max_speed * config_.motion.time_step;
  const double diameter = config_.environment->diameter();  // nobody is farther away than E is wide
  for (const std::int32_t j : before->second->output->heard) {
    const geometry::RobotEstimate& b = before->second->beacons.at(j);
    if (std::min((b.position - tick_.estimate).norm() + b.rho + step + tick_.rho, diameter) <= config_.comm_range) expected.push_back(j);
  }
  return expected;  // heard is ascending
}

void RobotAgent::MissedBeaconOf(Knowledge& k) {
  // A cell from a robot it did not hear: it was in range and its beacon was lost, so this
  // epoch's knowledge was not complete after all. Its cells may reach into the other robot's,
  // so it holds this epoch (the command is revised if it went out already; the world moves a
  // robot when the epoch is over), and its neighbours re-gather with it.
  k.unclean = true;
  k.missed_peer = true;
  k.output->certified = false;
  if (stage_ == Stage::kDone && outputs_->back().epoch == epoch_) {
    EpochOutput& last = outputs_.mut().back();
    last.certified = false;
    last.command = HoldCommand();
    k.output->command = last.command;
  }
}

Outbox RobotAgent::OnBeaconTimer(int epoch) {
  Outbox out;
  if (epoch != epoch_ || stage_ != Stage::kBeacons) {
    ++ignored_ticks_;
    return out;
  }
  knowledge_.at(epoch_).mut().beacon_timer = true;
  Advance(&out);
  return out;
}

}  // namespace cuvtrack::robot
