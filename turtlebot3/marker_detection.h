#pragma once
/// @file
/// Reflective markers in a 2-D LiDAR scan (sensing, not tracking): a beam "sees a marker"
/// when its intensity reaches the reflectivity threshold and its range lies in the sensor's
/// window; consecutive such beams (cyclically, for a full-circle scan) form one cluster, and
/// a cluster gives one range–bearing measurement of the marker's centre:
///   r = min_k r_k + a,  b = wrap(θ_first + (n − 1) Δθ / 2),
/// a the marker radius, θ_first the angle of the cluster's first beam, n its beams, Δθ the
/// increment (the nearest beam hits the marker's front at r − a). Bearings are in the sensor
/// frame; ToWorldBearings rotates them by the robot's heading into phd::Measurement's frame.

#include <span>
#include <vector>

#include "core/geometry/types.h"
#include "core/phd/sensor_model.h"
#include "turtlebot3/burger.h"

namespace cuvtrack::tb3 {

/// A LiDAR's reflectivity threshold and usable range window.
struct LidarParams {
  double range_min = 0.12;             ///< m.
  double range_max = 3.5;              ///< m.
  double intensity_threshold = 2000.0; ///< A marker beam has intensity ≥ this.
  double marker_radius = 0.025;        ///< a, m (reflective tape around a 5 cm post).
};

/// LDS-01 (TurtleBot3 Burger up to 2021): 16-bit intensities, 0.12–3.5 m.
[[nodiscard]] LidarParams Lds01();
/// LDS-02: 8-bit confidence, 0.16–8 m.
[[nodiscard]] LidarParams Lds02();

/// A scan as sensor_msgs/LaserScan holds it (angles in rad, ranges in m).
struct ScanView {
  double angle_min = 0.0;
  double angle_increment = 0.0;
  std::span<const float> ranges;
  std::span<const float> intensities;  ///< Parallel to ranges.
};

/// One measurement per marker cluster, in beam order, bearings in the sensor frame. Beams with
/// a non-finite range or intensity never belong to a cluster. Returns nothing when the
/// intensities do not match the ranges or the increment is not positive and finite (a broken
/// driver message: the caller counts it).
[[nodiscard]] std::vector<phd::Measurement> DetectMarkers(const ScanView& scan, const LidarParams& params);

/// Bearings rotated by the heading ψ (sensor frame → world frame), wrapped to (−π, π].
[[nodiscard]] std::vector<phd::Measurement> ToWorldBearings(std::vector<phd::Measurement> scan, double heading);

/// Measurements of a sensor mounted at `offset` (base frame, axes aligned) as seen from the
/// base: p = offset + r (cos b, sin b), r' = ‖p‖, b' = atan2(p). A zero offset returns them
/// as they are (bit for bit).
[[nodiscard]] std::vector<phd::Measurement> FromSensorToBase(std::vector<phd::Measurement> scan, const geometry::Vec2& offset);

}  // namespace cuvtrack::tb3
