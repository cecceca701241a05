#pragma once
/// @file
/// One closed-loop trial (Sec. 5): robots localize with error, build their cells and CARs,
/// run the distributed PHD filter as agent::PhdAgent protocols over the virtual network (the
/// experiments run the agents, not the oracle), move with Alg. 2 or the baseline, and the
/// trial measures what the paper measured.
///
/// One step t = 1 … T, everything in this order:
///  1. the world moves: true targets (TargetTruth) or density means (InformationDensity);
///  2. every robot plans from the state of step t − 1 (its cell, CAR and particles) with
///     control::PlanCoverageMotion (Method::kCuv) or PlanBaselineMotion, and moves its true
///     position by u Δt (kept in E);
///  3. localization: q̂ = q + e, e one step of LocalizationError (q̂ kept in E, which keeps
///     ‖q̂ − q‖ ≤ ρ because E is convex and holds q);
///  4. cells of the new estimates (geometry::ComputeDiagram; ρ = 0 for the baseline);
///  5. tracking: scans simulated at the TRUE positions, applied by the filter at q̂ (so the
///     localization error degrades the estimate as on a robot), one filter epoch of the agents
///     in lockstep; the harness then reads the particles for the metrics;
///  6. metrics (metrics::CollisionCounter on the estimates and true positions, OSPA, OSP, DIP).

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/control/coverage_control.h"
#include "core/metrics/collisions.h"
#include "harness/sim/sim_scenario.h"

namespace cuvtrack::sim {

/// One robot at one step.
struct RobotFrame {
  int id = 0;
  Vec2 truth = Vec2::Zero();
  Vec2 estimate = Vec2::Zero();
  double rho = 0.0;
  /// The goal of the motion that led here (q*, an Alg. 8 waypoint, or the estimate when
  /// holding) and the controller's mode.
  Vec2 goal = Vec2::Zero();
  control::MotionMode mode = control::MotionMode::kAtGoal;
};

/// The state after one step (step 0: the start).
struct Frame {
  double time = 0.0;
  std::vector<RobotFrame> robots;
  /// True targets (tracking) or density means (density).
  std::vector<Vec2> targets;
};

/// What a snapshot plot shows: the last step's cells, CARs, PHD or density and targets.
struct Snapshot {
  Frame frame;
  std::vector<Polygon> cells;
  std::vector<std::optional<Polygon>> cars;
  /// Tracking: the PHD weight of every particle (grid of the filter); empty otherwise.
  std::vector<double> phd;
  std::vector<Vec2> estimated_targets;
};

/// The numbers of a trial (metrics.json).
struct TrialMetrics {
  int steps = 0;
  double b_buffer = 0.0;
  metrics::CollisionStats collisions;
  /// Steps each robot spent in each control mode, summed over robots.
  std::int64_t deadlock_avoidance_steps = 0;
  std::int64_t no_safe_region_steps = 0;
  /// Tracking: mean OSPA over steps with t ≥ metrics.from, and the last step's.
  std::optional<double> ospa_mean;
  std::optional<double> ospa_final;
  /// Density: OSP and DIP averaged over the samples (once per second) with t ≥ metrics.from.
  std::optional<double> osp;
  std::optional<double> dip;
  /// Goals: how many robots came within goal_tolerance of their goal, and when the last did.
  std::optional<int> reached_goals;
  std::optional<double> all_goals_time;
  /// Tracking: messages and wire bytes per robot per step of the PHD protocols.
  std::optional<double> messages_per_robot_step;
  std::optional<double> bytes_per_robot_step;
  /// With TrialOptions::check_oracle: epochs where the agents' PHD differed from the
  /// centralized filter run on the same scans (bitwise; 0 expected).
  std::optional<int> oracle_mismatches;
};

/// What to keep besides the metrics.
struct TrialOptions {
  /// Keep every Frame (trajectories); off for sweeps.
  bool record_frames = true;
  /// Run phd::PhdFilter beside the agents and compare every epoch bitwise.
  bool check_oracle = false;
  /// Called after every step with (steps done, total).
  std::function<void(int, int)> progress;
};

/// The result of RunTrial.
struct TrialResult {
  TrialMetrics metrics;
  std::vector<Frame> frames;  ///< Steps 0 … T when record_frames.
  Snapshot final_snapshot;
  /// Tracking: OSPA of every step 1 … T.
  std::vector<double> ospa_series;
};

/// Runs the trial. Throws network::ScenarioError when the team cannot be placed, and
/// std::runtime_error naming the step if a protocol run does not finish (an internal error).
[[nodiscard]] TrialResult RunTrial(const SimScenario& scenario, const TrialOptions& options = {});

/// metrics.json: the scenario's name, method, task, seed and every metric (absent ones
/// omitted), e.g. {"collisions": 0, "min_ball_gap": 0.42, "ospa_mean": 1.3, …}.
[[nodiscard]] nlohmann::json MetricsJson(const SimScenario& scenario, const TrialMetrics& metrics);

}  // namespace cuvtrack::sim
