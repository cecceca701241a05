#include "turtlebot3/scan_render.h"

#include <cmath>
#include <limits>
#include <numbers>

namespace cuvtrack::tb3 {

double WallRange(const geometry::Vec2& q, double angle, double width, double height) {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  double t = std::numeric_limits<double>::infinity();
  if (c > 0.0) t = std::min(t, (width - q.x()) / c);
  if (c < 0.0) t = std::min(t, -q.x() / c);
  if (s > 0.0) t = std::min(t, (height - q.y()) / s);
  if (s < 0.0) t = std::min(t, -q.y() / s);
  return std::max(0.0, t);
}

namespace {

// The range along world angle φ to the disc (∞ when missed), see the file comment.
double DiscRange(const geometry::Vec2& q, double angle, const geometry::Vec2& centre, double radius) {
  const geometry::Vec2 v = centre - q;
  const double d = v.norm();
  const double delta = phd::WrapAngle(angle - std::atan2(v.y(), v.x()));
  const double side = d * std::sin(delta);
  if (std::cos(delta) <= 0.0 || std::abs(side) > radius) return std::numeric_limits<double>::infinity();
  return d * std::cos(delta) - std::sqrt(radius * radius - side * side);
}

}  // namespace

Reflectivity TypicalReflectivity(const LidarParams& lidar) {
  return {lidar.intensity_threshold / 8.0, lidar.intensity_threshold * 1.25};
}

RenderedScan RenderScan(const geometry::Vec2& position, double heading, double width, double height,
                        std::span<const geometry::Vec2> markers, const LidarParams& lidar, int beams) {
  const Reflectivity reflectivity = TypicalReflectivity(lidar);
  RenderedScan scan;
  scan.angle_increment = 2.0 * std::numbers::pi / beams;
  std::vector<double> range(static_cast<std::size_t>(beams));
  std::vector<double> intensity(static_cast<std::size_t>(beams), reflectivity.wall);
  for (int k = 0; k < beams; ++k) range[k] = WallRange(position, heading + k * scan.angle_increment, width, height);
  for (const geometry::Vec2& m : markers) {
    const geometry::Vec2 v = m - position;
    const double d = v.norm();
    if (d <= lidar.marker_radius) continue;
    bool lit = false;
    for (int k = 0; k < beams; ++k) {
      const double t = DiscRange(position, heading + k * scan.angle_increment, m, lidar.marker_radius);
      lit = lit || std::isfinite(t);
      if (t < range[k]) {
        range[k] = t;
        intensity[k] = reflectivity.marker;
      }
    }
    if (lit) continue;
    const double sensor_angle = phd::WrapAngle(std::atan2(v.y(), v.x()) - heading);
    const int nearest = static_cast<int>(std::lround((sensor_angle < 0 ? sensor_angle + 2.0 * std::numbers::pi : sensor_angle) / scan.angle_increment)) % beams;
    if (d - lidar.marker_radius < range[nearest]) {
      range[nearest] = d - lidar.marker_radius;
      intensity[nearest] = reflectivity.marker;
    }
  }
  for (int k = 0; k < beams; ++k) {
    const bool seen = range[k] <= lidar.range_max;
    scan.ranges.push_back(seen ? static_cast<float>(range[k]) : std::numeric_limits<float>::infinity());
    scan.intensities.push_back(seen ? static_cast<float>(intensity[k]) : 0.0f);
  }
  return scan;
}

}  // namespace cuvtrack::tb3
