#pragma once
/// @file
/// Robot–robot collisions over a run (Table 2 of the paper, and physical contact).

#include <cstdint>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#include "core/geometry/types.h"

namespace cuvtrack::metrics {

/// One robot at one time step: estimate q̂, radius ρ of its uncertainty ball B(q̂, ρ), and true
/// position q.
struct RobotSample {
  /// Identifies the robot across steps; unique within a step.
  int id = 0;
  /// q̂, what the robot believes.
  geometry::Vec2 estimate = geometry::Vec2::Zero();
  /// ρ ≥ 0, the radius of B(q̂, ρ).
  double rho = 0.0;
  /// q, where the robot really is.
  geometry::Vec2 truth = geometry::Vec2::Zero();
};

/// What CollisionCounter has seen so far. A pair {i, j} is in *ball overlap* at a step when
/// ‖q̂_i − q̂_j‖ < ρ_i + ρ_j (the paper's Table 2 collision: the uncertainty balls overlap, touching
/// is not overlap) and in *contact* when ‖q_i − q_j‖ < 2 body_radius (the bodies at the true
/// positions overlap). An *event* is a step at which a pair is in that state and was not at
/// the previous step, so a pair that enters, stays, leaves and re-enters counts 2 events.
struct CollisionStats {
  /// Steps observed.
  std::int64_t steps = 0;
  /// Σ_pairs (number of times the pair entered ball overlap): Table 2's count.
  std::int64_t ball_overlap_events = 0;
  /// Σ_steps |{pairs in ball overlap}|.
  std::int64_t ball_overlap_pair_steps = 0;
  /// |{pairs that were in ball overlap at some step}|: a pair that flickers in and out of
  /// overlap counts once (another reading of "collisions per trial", for comparison).
  std::int64_t ball_overlap_pairs = 0;
  /// Σ_pairs (number of times the pair entered contact).
  std::int64_t contact_events = 0;
  /// Σ_steps |{pairs in contact}|.
  std::int64_t contact_pair_steps = 0;
  /// min over steps and pairs of ‖q̂_i − q̂_j‖ − (ρ_i + ρ_j); negative exactly when some pair was
  /// in ball overlap. +∞ until a step with two robots.
  double min_ball_gap = std::numeric_limits<double>::infinity();
  /// min over steps and pairs of ‖q_i − q_j‖; +∞ until a step with two robots.
  double min_true_distance = std::numeric_limits<double>::infinity();
};

/// An unordered pair of robot ids, stored as (smaller id, larger id).
using IdPair = std::pair<int, int>;

/// Counts collisions over a run: feed it each step's team with Observe. Pairs are keyed by
/// ids, so the order of the samples within a step does not matter (the statistics are
/// bitwise the same for any permutation); a robot missing from a step ends its pairs' states.
///
/// Cost per step O(n log n + n k) for n robots, k the robots within an x-window: the samples
/// are swept in order of x, and pair (i, j) is skipped once |x_j − x_i| − (r_i + r_max) is above
/// both 0 and the smallest gap so far, since ‖a − b‖ ≥ |a_x − b_x|.
class CollisionCounter {
 public:
  /// @throws std::invalid_argument ("body_radius") unless 0 ≤ body_radius < ∞.
  explicit CollisionCounter(double body_radius);

  /// Adds one time step.
  /// @throws std::invalid_argument ("team") for a repeated id, a non-finite coordinate, or ρ < 0
  /// or non-finite; the counter is then unchanged.
  void Observe(std::span<const RobotSample> team);

  /// Everything counted so far.
  [[nodiscard]] const CollisionStats& stats() const { return stats_; }

  /// The pairs in ball overlap at the last step, sorted.
  [[nodiscard]] const std::vector<IdPair>& overlapping_pairs() const { return overlapping_; }

  /// The pairs in contact at the last step, sorted.
  [[nodiscard]] const std::vector<IdPair>& contact_pairs() const { return contact_; }

  /// The body radius given to the constructor.
  [[nodiscard]] double body_radius() const { return body_radius_; }

 private:
  double body_radius_;
  CollisionStats stats_;
  std::vector<IdPair> overlapping_;
  std::vector<IdPair> ever_overlapping_;  // sorted
  std::vector<IdPair> contact_;
};

}  // namespace cuvtrack::metrics
