#pragma once
/// @file
/// A simulated LDS-01 scan for the kinematic simulator: N beams over the full circle from the
/// sensor at (q, ψ), angle θ_k = k 2π / N in the sensor frame, hitting the walls of the
/// rectangle [0, W] × [0, H] (low intensity) and reflective marker discs of radius a
/// (intensity above the threshold), the nearer hit winning. A beam at world angle φ = ψ + θ
/// hits the disc of centre m at range t = d cos δ − √(a² − d² sin² δ), d = ‖m − q‖,
/// δ = wrap(φ − atan2(m − q)), when d |sin δ| ≤ a and cos δ > 0. A marker too small to cover
/// a beam still lights its nearest beam at d − a, so every marker in range is seen.

#include <span>
#include <vector>

#include "core/geometry/types.h"
#include "turtlebot3/marker_detection.h"

namespace cuvtrack::tb3 {

struct RenderedScan {
  double angle_min = 0.0;
  double angle_increment = 0.0;
  std::vector<float> ranges;       ///< +∞ beyond range_max.
  std::vector<float> intensities;  ///< Parallel to ranges.
};

/// Intensities the renderer writes.
struct Reflectivity {
  double wall = 0.0;
  double marker = 0.0;
};

/// Walls at 1/8 of the LiDAR's threshold, markers at 5/4 of it (within 8 bits for LDS-02).
[[nodiscard]] Reflectivity TypicalReflectivity(const LidarParams& lidar);

/// The scan from the sensor at `position` with heading `heading` (see the file comment).
[[nodiscard]] RenderedScan RenderScan(const geometry::Vec2& position, double heading, double width, double height,
                                      std::span<const geometry::Vec2> markers, const LidarParams& lidar, int beams);

/// The range from q along world angle φ to the boundary of [0, W] × [0, H] (q inside).
[[nodiscard]] double WallRange(const geometry::Vec2& q, double angle, double width, double height);

}  // namespace cuvtrack::tb3
