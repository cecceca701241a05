#include "turtlebot3/ros_mapping.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "core/phd/sensor_model.h"

namespace cuvtrack::tb3 {

double YawFromQuaternion(double x, double y, double z, double w) {
  return std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
}

std::optional<double> RhoFromCovariance(double xx, double xy, double yx, double yy, double c) {
  if (!std::isfinite(xx) || !std::isfinite(xy) || !std::isfinite(yx) || !std::isfinite(yy) || !std::isfinite(c) || c < 0.0) {
    return std::nullopt;
  }
  const double b = 0.5 * (xy + yx);
  const double mean = 0.5 * (xx + yy);
  const double half_gap = 0.5 * (xx - yy);
  const double root = std::hypot(half_gap, b);
  if (mean - root < 0.0 && !(mean - root > -1e-12 * std::max(1.0, std::abs(mean)))) return std::nullopt;
  return c * std::sqrt(std::max(0.0, mean + root));
}

EpochClock::EpochClock(double time_step, double origin) : dt_(time_step), origin_(origin) {
  if (!(time_step > 0.0) || !std::isfinite(time_step)) throw std::invalid_argument("EpochClock: time_step must be positive");
  if (!std::isfinite(origin)) throw std::invalid_argument("EpochClock: origin must be finite");
}

int EpochClock::EpochAt(double now) const {
  // A tick stamped a nanosecond early (a float clock) still starts its epoch.
  const double k = std::floor((now - origin_) / dt_ + 1e-9 / dt_);
  if (!(k >= 0.0)) return -1;
  return k >= static_cast<double>(std::numeric_limits<int>::max()) ? std::numeric_limits<int>::max() : static_cast<int>(k);
}

Twist2 ClampTwist(const Twist2& twist, const UnicycleLimits& limits) {
  return {std::clamp(twist.linear, -limits.linear, limits.linear), std::clamp(twist.angular, -limits.angular, limits.angular)};
}

Twist2 TrackDisplacement(const geometry::Vec2& d, double heading, double time_step, const UnicycleLimits& limits) {
  const double length = d.norm();
  if (!(length > 1e-12) || !std::isfinite(length) || !(time_step > 0.0)) return {};
  const double e = phd::WrapAngle(std::atan2(d.y(), d.x()) - heading);
  if (std::abs(e) >= 0.5 * std::numbers::pi) return ClampTwist({0.0, e / time_step}, limits);
  const double arc = std::abs(e) < 1e-9 ? length : length * e / std::sin(e);
  Twist2 twist{arc / time_step, 2.0 * e / time_step};
  const double scale = std::min({1.0, limits.linear / twist.linear, std::abs(twist.angular) > 0.0 ? limits.angular / std::abs(twist.angular) : 1.0});
  twist.linear *= scale;
  twist.angular *= scale;
  return twist;
}

Pose2 IntegrateUnicycle(const Pose2& pose, const Twist2& twist, double time_step) {
  const double turn = twist.angular * time_step;
  Pose2 out = pose;
  out.heading = phd::WrapAngle(pose.heading + turn);
  if (std::abs(turn) < 1e-9) {
    // Straight (second-order exact in the turn).
    const double mid = pose.heading + 0.5 * turn;
    out.position += twist.linear * time_step * geometry::Vec2(std::cos(mid), std::sin(mid));
    return out;
  }
  const double radius = twist.linear / twist.angular;
  out.position += radius * geometry::Vec2(std::sin(pose.heading + turn) - std::sin(pose.heading),
                                          std::cos(pose.heading) - std::cos(pose.heading + turn));
  return out;
}

}  // namespace cuvtrack::tb3
