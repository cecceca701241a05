#include "turtlebot3/marker_detection.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace cuvtrack::tb3 {

LidarParams Lds01() { return LidarParams{.range_min = 0.12, .range_max = 3.5, .intensity_threshold = 2000.0, .marker_radius = 0.025}; }

LidarParams Lds02() { return LidarParams{.range_min = 0.16, .range_max = 8.0, .intensity_threshold = 200.0, .marker_radius = 0.025}; }

namespace {

bool IsMarkerBeam(const ScanView& scan, const LidarParams& p, std::size_t k) {
  const double r = scan.ranges[k];
  const double i = scan.intensities[k];
  return std::isfinite(r) && std::isfinite(i) && i >= p.intensity_threshold && r >= p.range_min && r <= p.range_max;
}

// A run of marker beams: first index and length (may wrap past the end).
struct Run {
  std::size_t first = 0;
  std::size_t length = 0;
};

std::vector<Run> MarkerRuns(const ScanView& scan, const LidarParams& p) {
  std::vector<Run> runs;
  const std::size_t n = scan.ranges.size();
  for (std::size_t k = 0; k < n; ++k) {
    if (!IsMarkerBeam(scan, p, k)) continue;
    if (!runs.empty() && runs.back().first + runs.back().length == k) {
      ++runs.back().length;
    } else {
      runs.push_back({k, 1});
    }
  }
  // A full circle: a run ending at the last beam continues with the one starting at beam 0.
  const bool full_circle = std::abs(static_cast<double>(n) * scan.angle_increment - 2.0 * std::numbers::pi) < 0.5 * scan.angle_increment;
  if (full_circle && runs.size() >= 2 && runs.front().first == 0 && runs.back().first + runs.back().length == n) {
    runs.back().length += runs.front().length;
    runs.erase(runs.begin());
  }
  return runs;
}

}  // namespace

std::vector<phd::Measurement> DetectMarkers(const ScanView& scan, const LidarParams& params) {
  std::vector<phd::Measurement> out;
  const std::size_t n = scan.ranges.size();
  if (scan.intensities.size() != n || !(scan.angle_increment > 0.0) || !std::isfinite(scan.angle_increment) ||
      !std::isfinite(scan.angle_min)) {
    return out;
  }
  for (const Run& run : MarkerRuns(scan, params)) {
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < run.length; ++j) nearest = std::min(nearest, static_cast<double>(scan.ranges[(run.first + j) % n]));
    const double first_angle = scan.angle_min + static_cast<double>(run.first) * scan.angle_increment;
    const double bearing = first_angle + 0.5 * static_cast<double>(run.length - 1) * scan.angle_increment;
    out.push_back({nearest + params.marker_radius, phd::WrapAngle(bearing)});
  }
  return out;
}

std::vector<phd::Measurement> ToWorldBearings(std::vector<phd::Measurement> scan, double heading) {
  for (phd::Measurement& z : scan) z.bearing = phd::WrapAngle(z.bearing + heading);
  return scan;
}

std::vector<phd::Measurement> FromSensorToBase(std::vector<phd::Measurement> scan, const geometry::Vec2& offset) {
  if (offset.isZero(0.0)) return scan;
  for (phd::Measurement& z : scan) {
    const geometry::Vec2 p = offset + z.range * geometry::Vec2(std::cos(z.bearing), std::sin(z.bearing));
    z = {p.norm(), std::atan2(p.y(), p.x())};
  }
  return scan;
}

}  // namespace cuvtrack::tb3
