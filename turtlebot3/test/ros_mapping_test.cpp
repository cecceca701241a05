#include "turtlebot3/ros_mapping.h"

#include <cmath>
#include <limits>
#include <numbers>

#include <gtest/gtest.h>

namespace cuvtrack::tb3 {
namespace {

using geometry::Vec2;

TEST(RosMapping, YawOfQuaternions) {
  for (const double yaw : {0.0, 0.3, -1.2, 3.0, -3.0}) {
    EXPECT_NEAR(YawFromQuaternion(0.0, 0.0, std::sin(yaw / 2), std::cos(yaw / 2)), yaw, 1e-12);
  }
}

// A robot tilted by a ramp (roll, pitch) still reads the yaw of its ZYX Euler angles: the
// quaternion's x and y enter the cosine term as y² + z², not x² + z².
TEST(RosMapping, YawIgnoresRollAndPitch) {
  for (const auto& [roll, pitch] : {std::pair{0.3, 0.0}, std::pair{0.0, -0.2}, std::pair{0.25, 0.15}}) {
    for (const double yaw : {0.0, 0.8, -2.1, 3.0}) {
      const double cr = std::cos(roll / 2), sr = std::sin(roll / 2);
      const double cp = std::cos(pitch / 2), sp = std::sin(pitch / 2);
      const double cy = std::cos(yaw / 2), sy = std::sin(yaw / 2);
      const double w = cr * cp * cy + sr * sp * sy;
      const double x = sr * cp * cy - cr * sp * sy;
      const double y = cr * sp * cy + sr * cp * sy;
      const double z = cr * cp * sy - sr * sp * cy;
      EXPECT_NEAR(YawFromQuaternion(x, y, z, w), yaw, 1e-12) << "roll " << roll << ", pitch " << pitch;
    }
  }
}

TEST(RosMapping, RhoFromCovariance) {
  const double sigma = 0.033;
  EXPECT_NEAR(*RhoFromCovariance(sigma * sigma, 0.0, 0.0, sigma * sigma, 3.0), 3.0 * sigma, 1e-15);
  // The larger axis of an ellipse.
  EXPECT_NEAR(*RhoFromCovariance(0.04, 0.0, 0.0, 0.01, 2.0), 0.4, 1e-12);
  EXPECT_NEAR(*RhoFromCovariance(0.02, 0.01, 0.01, 0.02, 1.0), std::sqrt(0.03), 1e-12);
  EXPECT_FALSE(RhoFromCovariance(NAN, 0.0, 0.0, 0.01, 3.0));
  EXPECT_FALSE(RhoFromCovariance(0.01, 0.0, 0.0, -0.01, 3.0));
  EXPECT_FALSE(RhoFromCovariance(0.01, 0.02, 0.02, 0.01, 3.0));  // indefinite
  EXPECT_FALSE(RhoFromCovariance(0.01, 0.0, 0.0, 0.01, INFINITY));
}

TEST(RosMapping, EpochClockCountsEpochsFromTheTeamsOrigin) {
  const EpochClock clock(0.5, 1.0);
  EXPECT_EQ(clock.EpochAt(0.0), -1);
  EXPECT_EQ(clock.EpochAt(0.999), -1);
  EXPECT_EQ(clock.EpochAt(1.0), 0);
  EXPECT_EQ(clock.EpochAt(1.4999999999), 1);  // a nanosecond early still starts epoch 1
  EXPECT_EQ(clock.EpochAt(1.49), 0);
  EXPECT_EQ(clock.EpochAt(7.2), 12);  // after a pause: the team's epoch, not the next one
  EXPECT_DOUBLE_EQ(clock.StartOf(12), 7.0);
  EXPECT_EQ(clock.EpochAt(1e300), std::numeric_limits<int>::max());
  EXPECT_THROW(EpochClock(0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(EpochClock(1.0, std::nan("")), std::invalid_argument);
}

// The arc ends on the displacement the agent commanded, within the Burger's limits.
TEST(RosMapping, TrackDisplacementReachesTheCommandedPoint) {
  const UnicycleLimits limits;
  for (const double heading : {0.0, 1.0, -2.5}) {
    for (const double angle : {-1.4, -0.6, 0.0, 0.2, 1.3}) {
      const Vec2 d = 0.1 * Vec2(std::cos(heading + angle), std::sin(heading + angle));
      const Twist2 twist = TrackDisplacement(d, heading, 1.0, limits);
      EXPECT_LE(std::abs(twist.linear), limits.linear);
      EXPECT_LE(std::abs(twist.angular), limits.angular + 1e-12);
      const Pose2 end = IntegrateUnicycle({Vec2(1.0, 1.0), heading}, twist, 1.0);
      EXPECT_NEAR((end.position - Vec2(1.0, 1.0) - d).norm(), 0.0, 1e-12) << heading << " " << angle;
    }
  }
}

TEST(RosMapping, TrackDisplacementTurnsInPlaceOrStopsShort) {
  const UnicycleLimits limits;
  const Twist2 behind = TrackDisplacement(Vec2(-0.1, 0.0), 0.0, 1.0, limits);
  EXPECT_EQ(behind.linear, 0.0);
  EXPECT_DOUBLE_EQ(behind.angular, limits.angular);
  // Too far for one step: the same arc, scaled to v = 0.22.
  const Twist2 far = TrackDisplacement(Vec2(1.0, 0.0), 0.0, 1.0, limits);
  EXPECT_DOUBLE_EQ(far.linear, limits.linear);
  EXPECT_EQ(far.angular, 0.0);
  EXPECT_EQ(TrackDisplacement(Vec2::Zero(), 0.0, 1.0, limits).linear, 0.0);
  EXPECT_EQ(TrackDisplacement(Vec2(NAN, 0.0), 0.0, 1.0, limits).linear, 0.0);
  const Twist2 clamped = ClampTwist({1.0, -9.0}, limits);
  EXPECT_EQ(clamped.linear, limits.linear);
  EXPECT_EQ(clamped.angular, -limits.angular);
}

TEST(RosMapping, IntegrateUnicycleSubstepsAgree) {
  const Twist2 twist{0.2, 0.9};
  Pose2 stepped{Vec2(0.0, 0.0), 0.4};
  for (int k = 0; k < 10; ++k) stepped = IntegrateUnicycle(stepped, twist, 0.1);
  const Pose2 once = IntegrateUnicycle({Vec2(0.0, 0.0), 0.4}, twist, 1.0);
  EXPECT_NEAR((stepped.position - once.position).norm(), 0.0, 1e-12);
  EXPECT_NEAR(stepped.heading, once.heading, 1e-12);
  EXPECT_NEAR(once.heading, 1.3, 1e-12);
}

}  // namespace
}  // namespace cuvtrack::tb3
