#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "harness/plot/plots.h"
#include "harness/plot/test/plot_test_util.h"

namespace cuvtrack::plot {
namespace {

using geometry::Vec2;
using testing::Count;
using testing::InvalidArgumentMessage;
using testing::Rendered;

// Fig. 7 in small: two antipodal robots swapping places around a wandering target.
TrajectoryPlot Sample() {
  TrajectoryPlot plot;
  plot.title = "Collision avoidance";
  plot.environment = {Vec2(-5, -5), Vec2(5, -5), Vec2(5, 5), Vec2(-5, 5)};
  plot.robots = {{0, {Vec2(-4, 0), Vec2(-1, 0.5), Vec2(1, 0.4), Vec2(4, 0)}, Vec2(4, 0)},
                 {1, {Vec2(4, 0), Vec2(1, -0.5), Vec2(-1, -0.4), Vec2(-4, 0)}, Vec2(-4, 0)}};
  plot.targets = {{7, {Vec2(0, 3), Vec2(1, 3.5), Vec2(2, 3)}, std::nullopt}};
  return plot;
}

std::string RenderSvg(const TrajectoryPlot& plot, const std::string& name = "plot.svg") {
  return Rendered(name, [&](const std::string& path) { WriteTrajectoryPlot(path, plot); });
}

TEST(TrajectoryPlotTest, IsDeterministicInBothFormats) {
  testing::ExpectDeterministicInBothFormats([](const std::string& path) { WriteTrajectoryPlot(path, Sample()); },
                                            "Collision avoidance");
}

TEST(TrajectoryPlotTest, EveryRobotAddsItsPathMarkersAndLegendLine) {
  TrajectoryPlot plot = Sample();
  const std::string two = RenderSvg(plot, "two.svg");
  plot.robots.push_back({5, {Vec2(0, -4), Vec2(0, 4)}, Vec2(0, 4)});
  const std::string three = RenderSvg(plot, "three.svg");
  // Polyline, goal cross, start marker (disc and ring) and legend swatch, at least.
  EXPECT_GE(Count(three, "<path"), Count(two, "<path") + 5);
  EXPECT_EQ(Count(three, "stroke-dasharray"), 0u);
}

TEST(TrajectoryPlotTest, DegenerateTracksAreDrawable) {
  TrajectoryPlot plot;
  plot.robots = {{0, {Vec2(1, 1)}, std::nullopt}, {1, {}, Vec2(2, 2)}, {2, {}, std::nullopt}};
  EXPECT_NE(RenderSvg(plot).find("</svg>"), std::string::npos);
  plot.robots = {{0, {Vec2(1, 1)}, std::nullopt}};  // one point: a zero-size world box, widened
  EXPECT_NE(RenderSvg(plot, "point.svg").find("</svg>"), std::string::npos);
}

TEST(TrajectoryPlotTest, RejectsNothingToDraw) {
  TrajectoryPlot plot;
  plot.robots = {{0, {}, std::nullopt}};
  EXPECT_THROW(WriteTrajectoryPlot(testing::ScratchPath("empty.svg"), plot), std::invalid_argument);
}

TEST(TrajectoryPlotTest, NamesTheNonFiniteField) {
  const auto message = [](const TrajectoryPlot& plot) {
    return InvalidArgumentMessage([&] { WriteTrajectoryPlot(testing::ScratchPath("bad.svg"), plot); });
  };
  TrajectoryPlot plot = Sample();
  plot.robots[1].points[2].y() = NAN;
  EXPECT_NE(message(plot).find("robots[1].points[2]"), std::string::npos) << message(plot);
  plot = Sample();
  plot.targets[0].goal = Vec2(INFINITY, 0);
  EXPECT_NE(message(plot).find("targets[0].goal"), std::string::npos) << message(plot);
  plot = Sample();
  plot.environment[3].x() = -INFINITY;
  EXPECT_NE(message(plot).find("environment[3]"), std::string::npos) << message(plot);
}

TEST(TrajectoryPlotTest, RejectsUnknownFormatsAndReportsWriteFailures) {
  testing::ExpectFileErrors([](const std::string& path) { WriteTrajectoryPlot(path, Sample()); });
}

}  // namespace
}  // namespace cuvtrack::plot
