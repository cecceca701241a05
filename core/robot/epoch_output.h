#pragma once
/// @file
/// What a robot's epoch produced, including the ledger of a degraded one, and what it sent.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/control/robot_decision.h"
#include "core/geometry/diagram.h"

namespace cuvtrack::robot {

/// Why an epoch ended degraded, and what it lost (the robot's ledger of that epoch).
struct DegradedEpoch {
  std::string stage;                        ///< "beacons", "cells", "walks", "phd" or "done".
  std::vector<std::int32_t> silent_peers;   ///< Whom it still waited for, ascending.
  std::int64_t missing_particles = 0;       ///< Prior particles it asked for and never got.
  std::int64_t silent_suppliers = 0;        ///< Suppliers that never answered.
  std::int64_t skipped_scans = 0;           ///< Scans on its cell it could not apply.
  bool held_plan = false;                   ///< The PHD ran a step without exchanges (no plan yet).
  /// With held_plan: its own scan met its cell and was applied to its own particles,
  /// normalized over them alone (an approximation: the other holders' terms are missing).
  bool local_scan = false;
  [[nodiscard]] bool operator==(const DegradedEpoch&) const = default;
};

/// What one epoch produced.
struct EpochOutput {
  int epoch = 0;
  geometry::RobotCells cells;         ///< V_i, C_i, M_i and neighbours (ρ = 0 for the baseline).
  geometry::Polygon owned_cell;       ///< C_i (CUV) or V_i (baseline): what it covers and filters.
  bool certified = true;              ///< False: "cell not certified" (see the file comment).
  std::vector<std::int32_t> heard;    ///< Robots its beacon reached (whose beacons it used).
  std::vector<std::int32_t> rejected; ///< Beacons left out: outside E or on another estimate.
  /// Silent robots whose last beacon, grown (RobotConfig::stale_beacon_epochs), bounds the
  /// motion; the cells are then not certified.
  std::vector<std::int32_t> stale;
  /// The balls its motion kept clear of for robots it did not hear, ascending by id: a stale
  /// robot's last beacon with ρ grown by age, or the frozen obstacle of a robot declared gone
  /// (listed in `gone`). What the safety properties check against the world.
  std::vector<geometry::RobotEstimate> silent_balls;
  /// The robots among silent_balls declared gone (frozen obstacles), ascending.
  std::vector<std::int32_t> gone;
  /// With stale robots: the cells with their grown balls, whose V_i and CAR the motion uses
  /// (`cells` and the owned cell ignore them, so their region stays owned).
  std::optional<geometry::RobotCells> safety_cells;
  std::vector<std::int32_t> overlap_neighbors;  ///< {j : C_i ∩ C_j ≠ ∅} among the heard.
  std::vector<std::int32_t> suppliers;     ///< E_i(C̃_i) over epoch t−1 without i (tracking, t ≥ 1).
  std::vector<std::int32_t> customers;     ///< Robots that ask i for the prior.
  std::vector<std::int32_t> scan_holders;  ///< E_i(F_i) over epoch t.
  std::vector<std::int32_t> holder_scans;  ///< Scans i applies, ascending.
  geometry::Vec2 target = geometry::Vec2::Zero();  ///< c of Alg. 2.
  control::MotionCommand command;     ///< The motion for the next Δt (holding when degraded).
  /// Set when the epoch ended at its deadline unfinished: the robot holds still (goal = q̂,
  /// u = 0, mode kNoSafeRegion), its cells are from the beacons it heard (not certified).
  std::optional<DegradedEpoch> degraded;
  /// The filter re-gathered its sources from their designated holders (agent::PhdStepPlan::
  /// regather): this robot's, or a heard neighbour's, last epoch was unclean.
  bool regathered = false;
  /// The epoch after a degraded one: what that epoch left inconsistent (an unannounced cell, a
  /// designation nobody else knew of) may show here as prior particles nobody supplied, booked
  /// in the filter's record (PhdStepRecord::missing) rather than hidden.
  bool recovering = false;
};

/// Messages and bytes a robot sent (a broadcast counts once, as one radio transmission).
struct RobotTraffic {
  std::int64_t messages = 0;
  std::int64_t bytes = 0;
};

}  // namespace cuvtrack::robot
