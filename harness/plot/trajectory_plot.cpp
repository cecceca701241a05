#include <set>
#include <string>
#include <vector>

#include "harness/plot/figure.h"
#include "harness/plot/plots.h"

namespace cuvtrack::plot {
namespace {

using geometry::Vec2;

constexpr std::string_view kFunction = "WriteTrajectoryPlot";
constexpr Rgb kTargetColour{0.55, 0.55, 0.55};
constexpr Rgb kGoalLegendColour{0.3, 0.3, 0.3};

void CheckTracks(const std::vector<Track>& tracks, std::string_view field) {
  for (std::size_t k = 0; k < tracks.size(); ++k) {
    const std::string name = Indexed(field, k);
    CheckFinite(tracks[k].points, kFunction, name + ".points");
    if (tracks[k].goal) CheckFinite(*tracks[k].goal, kFunction, name + ".goal");
  }
}

void AddTracks(BoundingBox& box, const std::vector<Track>& tracks) {
  for (const Track& track : tracks) {
    box.Add(track.points);
    if (track.goal) box.Add(*track.goal);
  }
}

// The path, then a cross at the goal; the start marker is drawn by the caller, on top of all paths.
void DrawTrack(cairo_t* cr, const CanvasTransform& to_canvas, const Track& track, const Rgb& colour, double width_px,
               double goal_half_size_px) {
  SetColour(cr, colour);
  StrokePolyline(cr, to_canvas, track.points, width_px);
  if (track.goal) DrawMarker(cr, MarkerShape::kCross, to_canvas(*track.goal), goal_half_size_px, colour);
}

std::vector<LegendEntry> Legend(const TrajectoryPlot& plot) {
  std::vector<LegendEntry> legend;
  std::set<int> seen;
  bool any_goal = false;
  bool any_start = false;
  for (const Track& robot : plot.robots) {
    if (seen.insert(robot.id).second) legend.push_back({"robot " + std::to_string(robot.id), PaletteColour(robot.id)});
    any_goal = any_goal || robot.goal.has_value();
    any_start = any_start || !robot.points.empty();
  }
  if (any_start) legend.push_back({"start", kTrueGreen, SwatchKind::kMarker, MarkerShape::kRingedCircle});
  if (any_goal) legend.push_back({"goal", kGoalLegendColour, SwatchKind::kMarker, MarkerShape::kCross});
  if (!plot.targets.empty()) legend.push_back({"target", kTargetColour});
  return legend;
}

}  // namespace

void WriteTrajectoryPlot(const std::string& path, const TrajectoryPlot& plot) {
  (void)FormatFromPath(path);
  CheckFinite(plot.environment, kFunction, "environment");
  CheckTracks(plot.robots, "robots");
  CheckTracks(plot.targets, "targets");

  BoundingBox box;
  box.Add(plot.environment);
  AddTracks(box, plot.robots);
  AddTracks(box, plot.targets);
  const CanvasTransform to_canvas = MapTransform(box, kFunction);

  const Figure figure(plot.title, to_canvas.width(), to_canvas.height(), Legend(plot));
  figure.Write(path, [&](cairo_t* cr) {
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    DrawWalls(cr, to_canvas, plot.environment);
    for (const Track& target : plot.targets) {
      DrawTrack(cr, to_canvas, target, kTargetColour, 1.0, 4.0);
      if (!target.points.empty()) {
        DrawMarker(cr, MarkerShape::kCircle, to_canvas(target.points.front()), 2.0, kTargetColour);
      }
    }
    for (const Track& robot : plot.robots) DrawTrack(cr, to_canvas, robot, PaletteColour(robot.id), 2.0, 6.0);
    for (const Track& robot : plot.robots) {
      if (!robot.points.empty()) {
        DrawMarker(cr, MarkerShape::kRingedCircle, to_canvas(robot.points.front()), 6.0, kTrueGreen);
      }
    }
  });
}

}  // namespace cuvtrack::plot
