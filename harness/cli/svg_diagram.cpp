#include "harness/cli/svg_diagram.h"

#include <algorithm>
#include <array>
#include <numbers>
#include <stdexcept>
#include <string>

#include <cairo.h>

#include "harness/plot/canvas.h"
#include "harness/plot/marks.h"

namespace cuvtrack::cli {
namespace {

using geometry::Polygon;
using geometry::Vec2;
using plot::CanvasTransform;
using plot::Rgb;
using plot::SetColour;
using plot::StrokePolygon;

constexpr Rgb kVoronoiColour{0.55, 0.55, 0.55};
constexpr Rgb kOverlapColour{0.85, 0.0, 0.0};
constexpr Rgb kLabelColour{0.0, 0.0, 0.0};

// The world box: E and every ball (a ball may reach past a wall).
CanvasTransform MakeTransform(const geometry::Environment& environment,
                              std::span<const geometry::RobotEstimate> robots, const SvgStyle& style) {
  plot::BoundingBox box;
  box.Add(environment.polygon());
  for (const geometry::RobotEstimate& robot : robots) box.Add(robot.position, robot.rho);
  return CanvasTransform(box.min(), box.max(), style.long_side_px, style.margin_px);
}

void DrawVoronoiCells(cairo_t* cr, const CanvasTransform& to_canvas, std::span<const geometry::RobotCells> cells) {
  SetColour(cr, kVoronoiColour);
  for (const geometry::RobotCells& cell : cells) StrokePolygon(cr, to_canvas, cell.voronoi, 0.75);
}

void DrawCuvCell(cairo_t* cr, const CanvasTransform& to_canvas, const Polygon& cuv, const Rgb& colour) {
  if (cuv.empty()) return;
  plot::PolygonPath(cr, to_canvas, cuv);
  SetColour(cr, colour, 0.12);
  cairo_fill_preserve(cr);
  SetColour(cr, colour, 0.9);
  cairo_set_line_width(cr, 1.5);
  cairo_stroke(cr);
}

// Ids are integers, so labels need only digits and '-': they are drawn as seven-segment
// strokes instead of text. Text would go through fontconfig, which makes the bytes depend on
// the fonts installed on the machine.
//
// Segment bits: a top, b upper right, c lower right, d bottom, e lower left, f upper left,
// g middle.
constexpr unsigned kSegA = 1, kSegB = 2, kSegC = 4, kSegD = 8, kSegE = 16, kSegF = 32, kSegG = 64;
constexpr std::array<unsigned, 10> kDigitSegments = {
    kSegA | kSegB | kSegC | kSegD | kSegE | kSegF,          // 0
    kSegB | kSegC,                                          // 1
    kSegA | kSegB | kSegG | kSegE | kSegD,                  // 2
    kSegA | kSegB | kSegG | kSegC | kSegD,                  // 3
    kSegF | kSegG | kSegB | kSegC,                          // 4
    kSegA | kSegF | kSegG | kSegC | kSegD,                  // 5
    kSegA | kSegF | kSegG | kSegE | kSegD | kSegC,          // 6
    kSegA | kSegB | kSegC,                                  // 7
    kSegA | kSegB | kSegC | kSegD | kSegE | kSegF | kSegG,  // 8
    kSegA | kSegB | kSegC | kSegD | kSegF | kSegG,          // 9
};
constexpr double kGlyphWidth = 6.0;    // px
constexpr double kGlyphHeight = 12.0;  // px
constexpr double kGlyphAdvance = 9.5;  // px

// Adds the segments of one glyph with its bottom-left corner at `origin` to the path.
void GlyphPath(cairo_t* cr, char glyph, const Vec2& origin) {
  const unsigned segments = glyph == '-' ? kSegG : kDigitSegments.at(static_cast<std::size_t>(glyph - '0'));
  const double left = origin.x();
  const double right = left + kGlyphWidth;
  const double bottom = origin.y();
  const double top = bottom - kGlyphHeight;
  const double middle = bottom - kGlyphHeight / 2.0;
  const auto segment = [cr](double x0, double y0, double x1, double y1) {
    cairo_move_to(cr, x0, y0);
    cairo_line_to(cr, x1, y1);
  };
  if (segments & kSegA) segment(left, top, right, top);
  if (segments & kSegB) segment(right, top, right, middle);
  if (segments & kSegC) segment(right, middle, right, bottom);
  if (segments & kSegD) segment(left, bottom, right, bottom);
  if (segments & kSegE) segment(left, middle, left, bottom);
  if (segments & kSegF) segment(left, top, left, middle);
  if (segments & kSegG) segment(left, middle, right, middle);
}

// Draws `label` (digits and '-') with its bottom-left corner at `origin`, dark on a white halo
// so that it stays legible over cells and edges.
void DrawLabel(cairo_t* cr, const std::string& label, const Vec2& origin) {
  cairo_new_path(cr);
  for (std::size_t k = 0; k < label.size(); ++k) {
    GlyphPath(cr, label[k], origin + Vec2(static_cast<double>(k) * kGlyphAdvance, 0.0));
  }
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_set_line_width(cr, 4.0);
  cairo_stroke_preserve(cr);
  SetColour(cr, kLabelColour);
  cairo_set_line_width(cr, 1.6);
  cairo_stroke(cr);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
}

// Ball, estimate and id; a ball that overlaps another is ringed in red, since that pair is
// in collision danger and has no CAR.
void DrawRobot(cairo_t* cr, const CanvasTransform& to_canvas, const geometry::RobotEstimate& robot,
               const geometry::RobotCells& cell, const Rgb& colour) {
  const Vec2 centre = to_canvas(robot.position);
  const double radius = to_canvas.Length(robot.rho);
  const bool overlaps = !cell.ball_overlaps.empty();
  plot::DrawBall(cr, centre, radius, colour, 0.3, overlaps ? kOverlapColour : colour, overlaps ? 2.0 : 1.0);
  constexpr double kMarkerHalfSide = 3.0;
  plot::DrawMarker(cr, plot::MarkerShape::kSquare, centre, kMarkerHalfSide, colour);

  // Up and to the right of the ball, where it does not hide the marker.
  const double shift = std::max(radius, kMarkerHalfSide) * std::numbers::sqrt2 / 2.0 + 2.0;
  DrawLabel(cr, std::to_string(robot.id), Vec2(centre.x() + shift, centre.y() - shift));
}

void DrawDiagram(cairo_t* cr, const CanvasTransform& to_canvas, const geometry::Environment& environment,
                 std::span<const geometry::RobotEstimate> robots, std::span<const geometry::RobotCells> cells) {
  // Robot k has palette colour k, whatever its id.
  const auto colour = [](std::size_t k) { return plot::PaletteColour(static_cast<int>(k)); };
  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_paint(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  // Back to front: fills first, so that every outline stays visible.
  for (std::size_t k = 0; k < cells.size(); ++k) DrawCuvCell(cr, to_canvas, cells[k].cuv, colour(k));
  DrawVoronoiCells(cr, to_canvas, cells);
  for (std::size_t k = 0; k < cells.size(); ++k) {
    if (cells[k].car) plot::DrawCar(cr, to_canvas, *cells[k].car, colour(k));
  }
  plot::DrawWalls(cr, to_canvas, environment.polygon());
  for (std::size_t k = 0; k < cells.size(); ++k) DrawRobot(cr, to_canvas, robots[k], cells[k], colour(k));
}

}  // namespace

std::string RenderSvgDiagram(const geometry::Environment& environment, std::span<const geometry::RobotEstimate> robots,
                             std::span<const geometry::RobotCells> cells, const SvgStyle& style) {
  if (robots.size() != cells.size()) throw std::invalid_argument("RenderSvgDiagram: one cell per robot expected");
  if (!(style.long_side_px > 2.0 * style.margin_px) || !(style.margin_px >= 0.0)) {
    throw std::invalid_argument("RenderSvgDiagram: canvas smaller than its margins");
  }
  const CanvasTransform to_canvas = MakeTransform(environment, robots, style);
  return plot::RenderImage(plot::ImageFormat::kSvg, to_canvas.width(), to_canvas.height(), [&](cairo_t* cr) {
    DrawDiagram(cr, to_canvas, environment, robots, cells);
  });
}

}  // namespace cuvtrack::cli
