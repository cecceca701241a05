#include "turtlebot3/marker_detection.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "turtlebot3/scan_render.h"

namespace cuvtrack::tb3 {
namespace {

using geometry::Vec2;

ScanView View(const RenderedScan& s) { return {s.angle_min, s.angle_increment, s.ranges, s.intensities}; }

// Every marker within the LiDAR's window comes back once, at its centre's range and bearing
// up to the beam quantization: half an increment in bearing, and in range the marker radius
// (a far marker may be seen by one grazing beam only).
TEST(MarkerDetection, FindsRenderedMarkersInTheWorldFrame) {
  const Vec2 q(1.0, 1.5);
  const double heading = 0.7;
  const std::vector<Vec2> markers = {{2.5, 1.5}, {1.0, 3.2}, {0.4, 0.6}, {3.6, 3.6}};
  const LidarParams lidar = Lds01();
  const RenderedScan scan = RenderScan(q, heading, 4.0, 4.0, markers, lidar, 360);
  const std::vector<phd::Measurement> z = ToWorldBearings(DetectMarkers(View(scan), lidar), heading);
  ASSERT_EQ(z.size(), markers.size());
  for (const Vec2& m : markers) {
    const Vec2 v = m - q;
    int matches = 0;
    for (const phd::Measurement& d : z) {
      if (std::abs(d.range - v.norm()) <= lidar.marker_radius + 1e-3 && std::abs(phd::WrapAngle(d.bearing - std::atan2(v.y(), v.x()))) < 0.5 * scan.angle_increment + 1e-6) {
        ++matches;
      }
    }
    EXPECT_EQ(matches, 1) << m.transpose();
  }
}

// A marker straddling beam 0 is one cluster, not two.
TEST(MarkerDetection, ClusterAcrossTheScanSeamIsOne) {
  const LidarParams lidar = Lds01();
  const RenderedScan scan = RenderScan({1.0, 2.0}, 0.0, 4.0, 4.0, std::vector<Vec2>{{1.3, 2.0}}, lidar, 360);
  ASSERT_GE(scan.intensities.front(), lidar.intensity_threshold);
  ASSERT_GE(scan.intensities.back(), lidar.intensity_threshold);
  const std::vector<phd::Measurement> z = DetectMarkers(View(scan), lidar);
  ASSERT_EQ(z.size(), 1u);
  EXPECT_NEAR(z[0].bearing, 0.0, 1e-9);
  EXPECT_NEAR(z[0].range, 0.3, 1e-3);
}

TEST(MarkerDetection, ThresholdAndRangeWindow) {
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<float> ranges = {1.0f, 1.0f, 0.05f, 5.0f, 1.0f, NAN, 2.0f, 2.0f};
  const std::vector<float> intensity = {3000, 3000, 3000, 3000, 100, 3000, 3000, inf};
  const ScanView view{0.0, 0.1, ranges, intensity};
  const std::vector<phd::Measurement> z = DetectMarkers(view, Lds01());
  // Beams 0–1 form one marker; 2 is too near, 3 too far, 4 too dull, 5 NaN, 6 alone, 7 ∞ intensity.
  ASSERT_EQ(z.size(), 2u);
  EXPECT_NEAR(z[0].bearing, 0.05, 1e-12);
  EXPECT_DOUBLE_EQ(z[0].range, 1.0 + Lds01().marker_radius);
  EXPECT_NEAR(z[1].bearing, 0.6, 1e-12);
  // LDS-02 confidences are 8-bit: 100 is dull for LDS-01 but not for a lower threshold.
  EXPECT_LT(Lds02().intensity_threshold, 256.0);
  EXPECT_GT(Lds02().range_max, Lds01().range_max);
}

TEST(MarkerDetection, BrokenScansGiveNothing) {
  const std::vector<float> ranges = {1.0f, 1.0f};
  const std::vector<float> one = {3000};
  const std::vector<float> two = {3000, 3000};
  EXPECT_TRUE(DetectMarkers({0.0, 0.1, ranges, one}, Lds01()).empty());
  EXPECT_TRUE(DetectMarkers({0.0, 0.0, ranges, two}, Lds01()).empty());
  EXPECT_TRUE(DetectMarkers({0.0, NAN, ranges, two}, Lds01()).empty());
  EXPECT_EQ(DetectMarkers({0.0, 0.1, ranges, two}, Lds01()).size(), 1u);
}

TEST(ScanRender, WallsAreLowIntensityAtTheRightRange) {
  const LidarParams lidar = Lds02();
  const RenderedScan scan = RenderScan({1.0, 3.0}, std::numbers::pi / 2, 4.0, 4.0, {}, lidar, 360);
  ASSERT_EQ(scan.ranges.size(), 360u);
  EXPECT_NEAR(scan.ranges[0], 1.0, 1e-6);    // heading +y: the top wall 1 m away
  EXPECT_NEAR(scan.ranges[90], 1.0, 1e-6);   // −x: the left wall
  EXPECT_NEAR(scan.ranges[180], 3.0, 1e-6);  // −y
  for (const float i : scan.intensities) EXPECT_LT(i, lidar.intensity_threshold);
  EXPECT_TRUE(DetectMarkers(View(scan), lidar).empty());
  EXPECT_DOUBLE_EQ(WallRange({1.0, 3.0}, 0.0, 4.0, 4.0), 3.0);
}

// A marker far away, narrower than a beam, still lights its nearest beam.
TEST(ScanRender, NarrowMarkerLightsOneBeam) {
  LidarParams lidar = Lds02();
  lidar.marker_radius = 0.005;
  // Half-way between beams 0 and 1: 5 cm from either, so no beam touches the 5 mm disc.
  const double angle = 0.5 * std::numbers::pi / 180.0;
  const Vec2 marker = Vec2(0.5, 0.5) + 6.0 * Vec2(std::cos(angle), std::sin(angle));
  const RenderedScan scan = RenderScan({0.5, 0.5}, 0.0, 8.0, 8.0, std::vector<Vec2>{marker}, lidar, 360);
  EXPECT_EQ(std::count_if(scan.intensities.begin(), scan.intensities.end(), [&](float i) { return i >= lidar.intensity_threshold; }), 1);
  const std::vector<phd::Measurement> z = DetectMarkers(View(scan), lidar);
  ASSERT_EQ(z.size(), 1u);
  EXPECT_NEAR(z[0].range, 6.0, 1e-5);
}

// A marker 1 m ahead of a LiDAR mounted 3.2 cm behind the base is 0.968 m ahead of the base;
// one 1 m to the LiDAR's left is at atan2(1, −0.032) from the base. No offset: the same bits.
TEST(MarkerDetection, MeasuresFromTheBaseNotTheLidar) {
  const std::vector<phd::Measurement> scan = {{1.0, 0.0}, {1.0, std::numbers::pi / 2.0}};
  const std::vector<phd::Measurement> base = FromSensorToBase(scan, Vec2(kBurgerScanOffsetX, 0.0));
  EXPECT_DOUBLE_EQ(base[0].range, 0.968);
  EXPECT_DOUBLE_EQ(base[0].bearing, 0.0);
  EXPECT_DOUBLE_EQ(base[1].range, std::hypot(1.0, 0.032));
  EXPECT_DOUBLE_EQ(base[1].bearing, std::atan2(1.0, -0.032));
  const std::vector<phd::Measurement> same = FromSensorToBase(scan, Vec2::Zero());
  EXPECT_EQ(same[1].range, 1.0);
  EXPECT_EQ(same[1].bearing, std::numbers::pi / 2.0);
}

}  // namespace
}  // namespace cuvtrack::tb3
