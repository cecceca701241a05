#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "harness/plot/figure.h"
#include "harness/plot/plots.h"

namespace cuvtrack::plot {
namespace {

using geometry::Vec2;

constexpr std::string_view kFunction = "WriteSnapshotPlot";
constexpr Rgb kGoalColour{0.85, 0.0, 0.0};
constexpr Rgb kTrueTargetColour{0.0, 0.3, 0.9};
constexpr Rgb kEstimatedTargetColour{1.0, 0.55, 0.0};
constexpr Rgb kLegendInk{0.3, 0.3, 0.3};
// The darkest grey of the density, at its largest value; black would hide the cell outlines.
constexpr double kDarkestGrey = 0.2;

void CheckDensity(const GridImage& density) {
  CheckFinite(density.origin, kFunction, "density.origin");
  if (!(density.cell > 0.0) || !std::isfinite(density.cell)) {
    throw std::invalid_argument(std::string(kFunction) + ": density.cell must be positive and finite");
  }
  if (density.columns < 0 || density.rows < 0 ||
      density.values.size() != static_cast<std::size_t>(density.columns) * static_cast<std::size_t>(density.rows)) {
    throw std::invalid_argument(std::string(kFunction) + ": density.values must hold columns * rows values");
  }
  CheckFinite(density.values, kFunction, "density.values");
}

void Check(const SnapshotPlot& plot) {
  CheckFinite(plot.environment, kFunction, "environment");
  if (plot.density) CheckDensity(*plot.density);
  for (std::size_t k = 0; k < plot.robots.size(); ++k) {
    const SnapshotRobot& robot = plot.robots[k];
    const std::string name = Indexed("robots", k);
    CheckFinite(robot.estimate, kFunction, name + ".estimate");
    if (!std::isfinite(robot.rho) || robot.rho < 0.0) {
      throw std::invalid_argument(std::string(kFunction) + ": " + name + ".rho must be finite and not negative");
    }
    if (robot.truth) CheckFinite(*robot.truth, kFunction, name + ".truth");
    CheckFinite(robot.cell, kFunction, name + ".cell");
    if (robot.car) CheckFinite(*robot.car, kFunction, name + ".car");
    if (robot.goal) CheckFinite(*robot.goal, kFunction, name + ".goal");
  }
  CheckFinite(plot.true_targets, kFunction, "true_targets");
  CheckFinite(plot.estimated_targets, kFunction, "estimated_targets");
}

BoundingBox WorldBox(const SnapshotPlot& plot) {
  BoundingBox box;
  box.Add(plot.environment);
  if (plot.density && plot.density->columns > 0 && plot.density->rows > 0) {
    const GridImage& density = *plot.density;
    box.Add(density.origin);
    box.Add(density.origin + density.cell * Vec2(density.columns, density.rows));
  }
  for (const SnapshotRobot& robot : plot.robots) {
    box.Add(robot.estimate, robot.rho);
    if (robot.truth) box.Add(*robot.truth);
    box.Add(robot.cell);
    if (robot.car) box.Add(*robot.car);
    if (robot.goal) box.Add(*robot.goal);
  }
  box.Add(plot.true_targets);
  box.Add(plot.estimated_targets);
  return box;
}

// Grey levels are quantized to 8 bits, and each row is drawn as runs of equal level, so that
// the document stays small; cells at zero stay white (unpainted).
void DrawDensity(cairo_t* cr, const CanvasTransform& to_canvas, const GridImage& density) {
  const double largest = density.values.empty() ? 0.0 : *std::max_element(density.values.begin(), density.values.end());
  if (!(largest > 0.0)) return;
  const auto level = [&](int c, int r) {
    const double v = std::max(0.0, density.values[static_cast<std::size_t>(r) * density.columns + c]);
    return static_cast<int>(std::lround(255.0 * (1.0 - (1.0 - kDarkestGrey) * v / largest)));
  };
  cairo_save(cr);
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);  // no seams between neighbouring cells
  for (int r = 0; r < density.rows; ++r) {
    for (int c = 0; c < density.columns;) {
      const int grey = level(c, r);
      int end = c + 1;
      while (end < density.columns && level(end, r) == grey) ++end;
      if (grey < 255) {
        const Vec2 top_left = to_canvas(density.origin + density.cell * Vec2(c, r + 1));
        const Vec2 bottom_right = to_canvas(density.origin + density.cell * Vec2(end, r));
        cairo_new_path(cr);
        cairo_rectangle(cr, top_left.x(), top_left.y(), bottom_right.x() - top_left.x(),
                        bottom_right.y() - top_left.y());
        const double g = grey / 255.0;
        cairo_set_source_rgb(cr, g, g, g);
        cairo_fill(cr);
      }
      c = end;
    }
  }
  cairo_restore(cr);
}

void DrawRobotRegions(cairo_t* cr, const CanvasTransform& to_canvas, const SnapshotRobot& robot) {
  const Rgb& colour = PaletteColour(robot.id);
  SetColour(cr, colour);
  StrokePolygon(cr, to_canvas, robot.cell, 1.5);
  if (robot.car) DrawCar(cr, to_canvas, *robot.car, colour);
  DrawBall(cr, to_canvas(robot.estimate), to_canvas.Length(robot.rho), colour, 0.2, colour, 1.0);
}

void DrawRobotMarkers(cairo_t* cr, const CanvasTransform& to_canvas, const SnapshotRobot& robot) {
  DrawMarker(cr, MarkerShape::kSquare, to_canvas(robot.estimate), 3.0, PaletteColour(robot.id));
  if (robot.truth) DrawMarker(cr, MarkerShape::kRingedCircle, to_canvas(*robot.truth), 5.0, kTrueGreen);
  if (robot.goal) DrawMarker(cr, MarkerShape::kCross, to_canvas(*robot.goal), 5.0, kGoalColour);
}

std::vector<LegendEntry> Legend(const SnapshotPlot& plot) {
  const auto any = [&](auto has) { return std::any_of(plot.robots.begin(), plot.robots.end(), has); };
  std::vector<LegendEntry> legend;
  if (any([](const SnapshotRobot& r) { return !r.cell.empty(); })) legend.push_back({"cell", kLegendInk});
  if (any([](const SnapshotRobot& r) { return r.car.has_value(); })) {
    legend.push_back({"CAR", kLegendInk, SwatchKind::kDashedLine});
  }
  if (!plot.robots.empty()) legend.push_back({"estimate", kLegendInk, SwatchKind::kMarker, MarkerShape::kSquare});
  if (any([](const SnapshotRobot& r) { return r.truth.has_value(); })) {
    legend.push_back({"true position", kTrueGreen, SwatchKind::kMarker, MarkerShape::kRingedCircle});
  }
  if (any([](const SnapshotRobot& r) { return r.goal.has_value(); })) {
    legend.push_back({"goal", kGoalColour, SwatchKind::kMarker, MarkerShape::kCross});
  }
  if (!plot.true_targets.empty()) {
    legend.push_back({"true target", kTrueTargetColour, SwatchKind::kMarker, MarkerShape::kCircle});
  }
  if (!plot.estimated_targets.empty()) {
    legend.push_back({"estimated target", kEstimatedTargetColour, SwatchKind::kMarker, MarkerShape::kDiamond});
  }
  return legend;
}

}  // namespace

void WriteSnapshotPlot(const std::string& path, const SnapshotPlot& plot) {
  (void)FormatFromPath(path);
  Check(plot);
  const CanvasTransform to_canvas = MapTransform(WorldBox(plot), kFunction);

  const Figure figure(plot.title, to_canvas.width(), to_canvas.height(), Legend(plot));
  figure.Write(path, [&](cairo_t* cr) {
    if (plot.density) DrawDensity(cr, to_canvas, *plot.density);
    DrawWalls(cr, to_canvas, plot.environment);
    // Back to front: regions first, so that no outline hides a marker.
    for (const SnapshotRobot& robot : plot.robots) DrawRobotRegions(cr, to_canvas, robot);
    for (const SnapshotRobot& robot : plot.robots) DrawRobotMarkers(cr, to_canvas, robot);
    for (const Vec2& target : plot.true_targets) {
      DrawMarker(cr, MarkerShape::kCircle, to_canvas(target), 3.5, kTrueTargetColour);
    }
    for (const Vec2& target : plot.estimated_targets) {
      DrawMarker(cr, MarkerShape::kDiamond, to_canvas(target), 4.5, kEstimatedTargetColour);
    }
  });
}

}  // namespace cuvtrack::plot
