#pragma once
/// @file
/// The pure maps between ROS quantities and the agent's (no ROS types, so they are unit
/// tested without a master): the heading of a pose's quaternion, ρ from AMCL's covariance,
/// the epoch clock, and unicycle tracking of the agent's motion command.

#include <optional>

#include "core/geometry/types.h"

namespace cuvtrack::tb3 {

/// ψ = atan2(2 (w z + x y), 1 − 2 (y² + z²)), the yaw of a unit quaternion.
[[nodiscard]] double YawFromQuaternion(double x, double y, double z, double w);

/// ρ = c √λ_max(Σ), Σ the symmetric part of [[xx, xy], [yx, yy]] (ROS covariance entries 0,
/// 1, 6, 7): the radius holding the c-σ ellipse (docs/design.md §3, ρ_i = c σ_i for Σ = σ² I).
/// nullopt when an entry is not finite or Σ is not positive semidefinite.
[[nodiscard]] std::optional<double> RhoFromCovariance(double xx, double xy, double yx, double yy, double c);

/// Epochs on ROS time (simulated or wall), the same for every robot of a team: epoch k starts
/// at t₀ + k Δt. A robot that was paused or restarted is at the team's epoch when it comes back.
class EpochClock {
 public:
  /// Throws std::invalid_argument unless Δt > 0 and both are finite.
  EpochClock(double time_step, double origin);
  /// The epoch under way at `now`: ⌊(now − t₀) / Δt⌋ (up to a nanosecond of rounding), −1
  /// before t₀.
  [[nodiscard]] int EpochAt(double now) const;
  /// t₀ + k Δt.
  [[nodiscard]] double StartOf(int epoch) const { return origin_ + epoch * dt_; }
  [[nodiscard]] double time_step() const { return dt_; }

 private:
  double dt_;
  double origin_;
};

/// Burger limits.
struct UnicycleLimits {
  double linear = 0.22;   ///< m/s.
  double angular = 2.84;  ///< rad/s.
};

struct Twist2 {
  double linear = 0.0;   ///< v, m/s along the heading.
  double angular = 0.0;  ///< ω, rad/s.
};

struct Pose2 {
  geometry::Vec2 position = geometry::Vec2::Zero();
  double heading = 0.0;
};

/// (v, ω) that drive a unicycle at heading ψ to the displacement d in Δt along one circular
/// arc tangent to ψ: with e = wrap(atan2 d − ψ), ω = 2e/Δt and v = ‖d‖ e / (Δt sin e) (the
/// arc's chord is d). Both are scaled by one factor into the limits, which keeps the arc and
/// stops short on it. For |e| ≥ π/2 (d behind the robot) it turns in place, ω = clamp(e/Δt).
[[nodiscard]] Twist2 TrackDisplacement(const geometry::Vec2& d, double heading, double time_step, const UnicycleLimits& limits);

/// The exact unicycle motion under constant (v, ω) for Δt.
[[nodiscard]] Pose2 IntegrateUnicycle(const Pose2& pose, const Twist2& twist, double time_step);

/// (v, ω) clamped to the limits (what the Burger's motor controller does).
[[nodiscard]] Twist2 ClampTwist(const Twist2& twist, const UnicycleLimits& limits);

}  // namespace cuvtrack::tb3
