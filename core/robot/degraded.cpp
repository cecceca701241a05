// Degraded epochs: an epoch still unfinished at its deadline ends with what arrived.
#include "core/robot/robot_agent.h"

#include <algorithm>
#include <array>

#include "core/agent/exchange_set.h"

namespace cuvtrack::robot {

using agent::Outbox;
using messages::Message;

namespace {

constexpr std::array<const char*, 6> kStageNames = {"tick", "beacons", "cells", "walks", "phd", "done"};

}  // namespace

Outbox RobotAgent::OnDeadline(int epoch) {
  Outbox out;
  if (!config_.degrade_on_deadline || epoch != epoch_ || finished()) {
    ++ignored_ticks_;
    return out;
  }
  Degrade(&out);
  return out;
}

void RobotAgent::Degrade(Outbox* out) {
  Knowledge& k = knowledge_.at(epoch_).mut();
  DegradedEpoch why;
  why.stage = kStageNames.at(static_cast<std::size_t>(stage_));
  for (const agent::Wait& w : waiting_for()) agent::ids::Insert(&why.silent_peers, w.peer);
  if (!k.output) {
    // Cells from the beacons that did arrive; nobody learns them (no kCell goes out now).
    BuildOutput(HeardBeacons());
  }
  k.output->certified = false;
  if (!k.graph_ready) LearnGraph();
  walk_.AbandonBefore(WalkKey(epoch_ + 1, 0, 0));
  if (tracking() && !phd_) {
    StartPhd(out);  // its filter starts on the cell it has: the initial weight, no step yet
  } else if (tracking()) {
    if (stage_ < Stage::kPhd && phd_->planned_epochs() < epoch_) {
      why.local_scan = RunHeldStep(out);
      why.held_plan = true;
    }
    SendAll(out, phd_.mut().Degrade());
    if (phd_->completed_epochs() >= epoch_) {
      const agent::PhdStepRecord& r = phd_->last_record();
      why.missing_particles = r.missing;
      why.silent_suppliers = r.silent_suppliers;
      why.skipped_scans = r.skipped_scans;
    }
  }
  ++degraded_epochs_;
  if (stage_ == Stage::kDone) {
    // Its command went out; only a walk it served or its own scan's normalization hung.
    outputs_.mut().back().degraded = why;
    k.output->degraded = std::move(why);
  } else {
    k.output->degraded = std::move(why);
    FinishEpoch();
  }
  Redispatch(out);
  // What still waits belongs to the epoch that just ended: it can never be handled now.
  std::erase_if(deferred_, [this](const Message& m) { return m.session <= epoch_; });
}

}  // namespace cuvtrack::robot
