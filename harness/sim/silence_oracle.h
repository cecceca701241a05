#pragma once
/// @file
/// Where a robot that fell silent can be, from the world's numbers alone (its last beacon's
/// estimate and ρ, the epochs since, v_max Δt and the buffer b), never from the robot code
/// that grows balls and freezes obstacles: the oracle of the kSilenceBound property.
///
/// After its last beacon at t₀ (estimate e₀, radius ρ) a live robot's estimate moves at most
/// v_max Δt + δ per epoch, δ ≤ b the localization error's largest step, so a epochs later its
/// estimate ball B(q̂, ρ) lies in B(e₀, ρ + a (v_max Δt + b)). A robot declared gone (silent
/// longer than kSilentEpochs) is taken to have crashed: it moved at most one step after e₀
/// and stands within ρ of it, so any estimate ball it could still report lies in
/// B(e₀, 3ρ + v_max Δt); its obstacle must hold that and the last stale ball it replaces.

#include "core/geometry/types.h"

namespace cuvtrack::sim {

/// The motion a silent robot may have made per epoch.
struct SilenceModel {
  double step = 0.0;      ///< v_max Δt.
  double buffer = 0.0;    ///< b ≥ the estimate error's largest change per epoch.
  int silent_epochs = 0;  ///< Epochs a silent robot stays stale before it is declared gone.
};

/// The ball that holds the estimate ball of a robot last heard `age` ≥ 1 epochs ago at `last`:
/// grown by its age while it is stale (age ≤ silent_epochs), its crash bound once it is gone.
[[nodiscard]] geometry::RobotEstimate SilenceBound(const geometry::RobotEstimate& last, int age, const SilenceModel& model);

/// True when `outer` holds `inner` (‖c_o − c_i‖ + ρ_i ≤ ρ_o, up to rounding).
[[nodiscard]] bool BallHolds(const geometry::RobotEstimate& outer, const geometry::RobotEstimate& inner);

}  // namespace cuvtrack::sim
