#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "harness/plot/plots.h"
#include "harness/plot/test/plot_test_util.h"

namespace cuvtrack::plot {
namespace {

using geometry::Polygon;
using geometry::Vec2;
using testing::Count;
using testing::InvalidArgumentMessage;
using testing::Rendered;

Polygon Box(double x0, double y0, double x1, double y1) {
  return {Vec2(x0, y0), Vec2(x1, y0), Vec2(x1, y1), Vec2(x0, y1)};
}

// Fig. 8 in small: two robots splitting a 4 m × 3 m room, a density on 1 m cells.
SnapshotPlot Sample() {
  SnapshotPlot plot;
  plot.title = "t = 100 s";
  plot.environment = Box(0, 0, 4, 3);
  plot.density = GridImage{.origin = Vec2(0, 0), .cell = 1.0, .columns = 4, .rows = 3,
                           .values = {0, 1, 2, 3, 0, 0, 1, 1, 0, 0, 0, 5}};
  plot.robots = {{.id = 0, .estimate = Vec2(1, 1.5), .rho = 0.3, .truth = Vec2(1.1, 1.4), .cell = Box(0, 0, 1.8, 3),
                  .car = Box(0.5, 1.0, 1.5, 2.0), .goal = Vec2(1.2, 2.0)},
                 {.id = 1, .estimate = Vec2(3, 1.5), .rho = 0.2, .truth = Vec2(2.9, 1.6), .cell = Box(2.2, 0, 4, 3),
                  .car = Box(2.6, 1.0, 3.4, 2.0), .goal = Vec2(3.5, 2.5)}};
  plot.true_targets = {Vec2(3.5, 2.6), Vec2(0.5, 0.5)};
  plot.estimated_targets = {Vec2(3.4, 2.5)};
  return plot;
}

std::string RenderSvg(const SnapshotPlot& plot, const std::string& name = "plot.svg") {
  return Rendered(name, [&](const std::string& path) { WriteSnapshotPlot(path, plot); });
}

TEST(SnapshotPlotTest, IsDeterministicInBothFormats) {
  testing::ExpectDeterministicInBothFormats([](const std::string& path) { WriteSnapshotPlot(path, Sample()); },
                                            "t = 100 s");
}

TEST(SnapshotPlotTest, CarsAreDashed) {
  SnapshotPlot plot = Sample();
  EXPECT_EQ(Count(RenderSvg(plot), "stroke-dasharray"), 3u);  // two CARs and the legend's
  for (SnapshotRobot& robot : plot.robots) robot.car.reset();
  EXPECT_EQ(Count(RenderSvg(plot, "no_car.svg"), "stroke-dasharray"), 0u);
}

TEST(SnapshotPlotTest, DensityIsOneRectanglePerRunOfEqualGrey) {
  SnapshotPlot plot = Sample();
  plot.density->values.assign(12, 0.0);
  const std::string blank = RenderSvg(plot, "blank.svg");
  plot.density.reset();  // the grid lies inside E, so the canvas is the same
  EXPECT_EQ(RenderSvg(plot, "none.svg"), blank);
  plot.density = Sample().density;
  // Row 0: 0 | 1 | 2 | 3; row 1: 0 0 | 1 1; row 2: 0 0 0 | 5. Zeros are not painted.
  EXPECT_EQ(Count(RenderSvg(plot, "dense.svg"), "<path") - Count(blank, "<path"), 3u + 1u + 1u);
  // The largest value gets the darkest grey.
  EXPECT_EQ(Count(RenderSvg(plot, "dense.svg"), "fill:rgb(20%,20%,20%)"), 1u);
}

TEST(SnapshotPlotTest, RejectsMalformedDensities) {
  SnapshotPlot plot = Sample();
  plot.density->values.pop_back();
  EXPECT_THROW(WriteSnapshotPlot(testing::ScratchPath("short.svg"), plot), std::invalid_argument);
  plot = Sample();
  plot.density->cell = 0.0;
  EXPECT_THROW(WriteSnapshotPlot(testing::ScratchPath("flat.svg"), plot), std::invalid_argument);
  plot = Sample();
  plot.density->values[5] = NAN;
  const std::string message =
      InvalidArgumentMessage([&] { WriteSnapshotPlot(testing::ScratchPath("nan.svg"), plot); });
  EXPECT_NE(message.find("density.values[5]"), std::string::npos) << message;
}

TEST(SnapshotPlotTest, NamesTheBadField) {
  const auto message = [](const SnapshotPlot& plot) {
    return InvalidArgumentMessage([&] { WriteSnapshotPlot(testing::ScratchPath("bad.svg"), plot); });
  };
  SnapshotPlot plot = Sample();
  plot.robots[1].car->at(2).x() = NAN;
  EXPECT_NE(message(plot).find("robots[1].car[2]"), std::string::npos) << message(plot);
  plot = Sample();
  plot.robots[0].rho = -0.1;
  EXPECT_NE(message(plot).find("robots[0].rho"), std::string::npos) << message(plot);
  plot = Sample();
  plot.robots[0].truth = Vec2(0, INFINITY);
  EXPECT_NE(message(plot).find("robots[0].truth"), std::string::npos) << message(plot);
  plot = Sample();
  plot.estimated_targets[0].y() = NAN;
  EXPECT_NE(message(plot).find("estimated_targets[0]"), std::string::npos) << message(plot);
}

TEST(SnapshotPlotTest, RejectsUnknownFormatsAndReportsWriteFailures) {
  testing::ExpectFileErrors([](const std::string& path) { WriteSnapshotPlot(path, Sample()); });
}

}  // namespace
}  // namespace cuvtrack::plot
