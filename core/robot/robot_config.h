#pragma once
/// @file
/// A robot's fixed knowledge: what it is configured with before its first tick.

#include <cstdint>
#include <memory>
#include <optional>

#include "core/agent/phd_agent.h"
#include "core/control/coverage_control.h"
#include "core/control/robot_decision.h"
#include "core/geometry/environment.h"

namespace cuvtrack::robot {

/// A deliberately wrong robot, for the tests that show a safety property fires (never set
/// outside them): each breaks one bound of the silent-peer rules.
enum class SeededBug : std::uint8_t {
  kNone = 0,
  kStaleBallNotGrown,   ///< A silent robot's last beacon is used as it was, ρ not grown with age.
  kObstacleUnderBound,  ///< A gone robot's obstacle keeps its last ρ, below the crash bound.
  kRegatherSkipped,     ///< No re-gather after an unclean epoch: copies stay apart.
  kCarIgnoresObstacles, ///< The CAR is not cut clear of gone robots' obstacles (finding 35).
  kTimerClosesCollection, ///< Any timer ends beacon collection, expected beacons missing or not.
  kStaleBallOneEpochGrowth, ///< A silent robot's ball grows by one epoch's growth, whatever its age.
  kObstacleSmallerBound,    ///< A gone robot's obstacle takes the smaller of its two bounds.
  kRegatherLastHeardOnly,   ///< "Heard again after a silence" looks at the last robot heard only.
  kGoneForgotten,           ///< A robot declared gone leaves no obstacle behind.
  kBufferTooSmall,          ///< The cells and CAR are built without the buffer b (Def. 4).
  kSupplierDropped,         ///< The highest-id supplier of the prior is left out of the gather.
  kDesignatesOverlaps,      ///< It defers to no lower id: particles in overlaps get two designated holders.
  kSilentOwnsRegion,        ///< Silent robots' balls shape what it owns, not only its motion.
  kCellOfLowestId,          ///< Its cell is computed for the lowest id it knows (an index taken for an id).
};

/// A robot's fixed knowledge: its id, the environment, its method and parameters.
struct RobotConfig {
  int id = 0;
  std::shared_ptr<const geometry::Environment> environment;  ///< E (required).
  control::CellMethod method = control::CellMethod::kCuv;
  double b_buffer = 0.0;        ///< Of Def. 4, ≥ 0.
  double comm_range = 1e300;    ///< r_comm > 0 (the certification of step 2).
  double max_rho = 0.0;         ///< ρ̄ ≥ every robot's ρ (a team-wide bound, as r_comm).
  control::MotionParams motion; ///< Its controller.
  std::optional<geometry::Vec2> goal;  ///< A fixed goal (the antipodal experiment).
  /// The PHD models when the robot tracks targets; null otherwise.
  std::shared_ptr<const agent::PhdContext> phd;
  /// σ of the information density, > 0 when the robot covers it (density task).
  double density_sigma = 0.0;
  /// Components cut off beyond density_cutoff_sigmas · density_sigma (GaussianMixtureCentroid).
  double density_cutoff_sigmas = 5.0;
  /// Keep every epoch's output (tests and oracles); otherwise only the last.
  bool record_history = false;
  /// On its deadline (EncodeDeadline), end an unfinished epoch degraded. False: the protocol
  /// as printed, which assumes reliable links and waits for every message forever.
  bool degrade_on_deadline = true;
  /// For how many epochs a robot that fell silent (its beacon no longer arrives: lost, cut off,
  /// crashed) still shapes the cells, as its last beacon with ρ grown by
  /// age · (v_max Δt + b_buffer), b_buffer ≥ the estimate's largest change per epoch. After
  /// that it is declared gone and the cells grow over its region. 0: never (without faults
  /// a robot out of radio range is simply not a neighbour).
  int stale_beacon_epochs = 0;
  /// Keep this epoch's sent messages, answer pulls (kPull) from them, and on a retransmission
  /// timer (EncodeTimer) pull what it waits for and resend its prompts. False: timers and
  /// pulls are ignored (the protocol without retransmission).
  bool retransmit = true;
  /// Tests only: a deliberately unsafe variant (SeededBug); kNone otherwise.
  SeededBug seeded_bug = SeededBug::kNone;
};

}  // namespace cuvtrack::robot
