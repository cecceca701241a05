#include "harness/cli/svg_diagram.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <string_view>

#include <cairo-svg.h>
#include <cairo.h>

namespace cuvtrack::cli {
namespace {

using geometry::Polygon;
using geometry::Vec2;

struct Rgb {
  double r, g, b;
};

// Tableau 10, distinct hues that stay readable when translucent and overlapping, with its
// grey replaced by indigo so that no robot looks like the grey Voronoi edges.
constexpr std::array<Rgb, 10> kPalette = {{{0.122, 0.467, 0.706},
                                           {1.000, 0.498, 0.055},
                                           {0.173, 0.627, 0.173},
                                           {0.839, 0.153, 0.157},
                                           {0.580, 0.404, 0.741},
                                           {0.549, 0.337, 0.294},
                                           {0.890, 0.467, 0.761},
                                           {0.200, 0.133, 0.533},
                                           {0.737, 0.741, 0.133},
                                           {0.090, 0.745, 0.812}}};

constexpr Rgb kWallColour{0.0, 0.0, 0.0};
constexpr Rgb kVoronoiColour{0.55, 0.55, 0.55};
constexpr Rgb kOverlapColour{0.85, 0.0, 0.0};

// World (metres, y up) to canvas (px, y down). Points are mapped by hand rather than through
// a cairo matrix with negative y scale, so that text and line widths stay in plain px.
class CanvasTransform {
 public:
  CanvasTransform(const Vec2& world_min, const Vec2& world_max, const SvgStyle& style) {
    const Vec2 extent = (world_max - world_min).cwiseMax(1e-300);
    scale_ = (style.long_side_px - 2.0 * style.margin_px) / extent.maxCoeff();
    width_ = std::ceil(extent.x() * scale_ + 2.0 * style.margin_px);
    height_ = std::ceil(extent.y() * scale_ + 2.0 * style.margin_px);
    // Centre the drawing on the rounded-up canvas.
    offset_ = Vec2(0.5 * (width_ - extent.x() * scale_), 0.5 * (height_ - extent.y() * scale_));
    world_min_ = world_min;
    world_max_y_ = world_max.y();
  }

  [[nodiscard]] Vec2 operator()(const Vec2& p) const {
    return {offset_.x() + (p.x() - world_min_.x()) * scale_, offset_.y() + (world_max_y_ - p.y()) * scale_};
  }
  [[nodiscard]] double Length(double metres) const { return metres * scale_; }
  [[nodiscard]] double width() const { return width_; }
  [[nodiscard]] double height() const { return height_; }

 private:
  double scale_ = 1.0;
  double width_ = 0.0;
  double height_ = 0.0;
  Vec2 offset_ = Vec2::Zero();
  Vec2 world_min_ = Vec2::Zero();
  double world_max_y_ = 0.0;
};

// The world box: E and every ball (a ball may reach past a wall).
CanvasTransform MakeTransform(const geometry::Environment& environment,
                              std::span<const geometry::RobotEstimate> robots, const SvgStyle& style) {
  Vec2 lo = environment.polygon().front();
  Vec2 hi = lo;
  for (const Vec2& p : environment.polygon()) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  for (const geometry::RobotEstimate& robot : robots) {
    const Vec2 reach = Vec2::Constant(robot.rho);
    lo = lo.cwiseMin(robot.position - reach);
    hi = hi.cwiseMax(robot.position + reach);
  }
  return CanvasTransform(lo, hi, style);
}

void SetColour(cairo_t* cr, const Rgb& colour, double alpha = 1.0) {
  cairo_set_source_rgba(cr, colour.r, colour.g, colour.b, alpha);
}

void PolygonPath(cairo_t* cr, const CanvasTransform& to_canvas, const Polygon& polygon) {
  cairo_new_path(cr);
  for (const Vec2& p : polygon) {
    const Vec2 q = to_canvas(p);
    cairo_line_to(cr, q.x(), q.y());
  }
  cairo_close_path(cr);
}

void StrokePolygon(cairo_t* cr, const CanvasTransform& to_canvas, const Polygon& polygon, double width_px) {
  if (polygon.empty()) return;
  PolygonPath(cr, to_canvas, polygon);
  cairo_set_line_width(cr, width_px);
  cairo_stroke(cr);
}

void DrawEnvironment(cairo_t* cr, const CanvasTransform& to_canvas, const geometry::Environment& environment) {
  SetColour(cr, kWallColour);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  StrokePolygon(cr, to_canvas, environment.polygon(), 2.0);
}

void DrawVoronoiCells(cairo_t* cr, const CanvasTransform& to_canvas, std::span<const geometry::RobotCells> cells) {
  SetColour(cr, kVoronoiColour);
  for (const geometry::RobotCells& cell : cells) StrokePolygon(cr, to_canvas, cell.voronoi, 0.75);
}

void DrawCuvCell(cairo_t* cr, const CanvasTransform& to_canvas, const Polygon& cuv, const Rgb& colour) {
  if (cuv.empty()) return;
  PolygonPath(cr, to_canvas, cuv);
  SetColour(cr, colour, 0.12);
  cairo_fill_preserve(cr);
  SetColour(cr, colour, 0.9);
  cairo_set_line_width(cr, 1.5);
  cairo_stroke(cr);
}

void DrawCar(cairo_t* cr, const CanvasTransform& to_canvas, const Polygon& car, const Rgb& colour) {
  constexpr std::array<double, 2> kDash = {5.0, 3.0};
  SetColour(cr, colour);
  cairo_set_dash(cr, kDash.data(), static_cast<int>(kDash.size()), 0.0);
  StrokePolygon(cr, to_canvas, car, 1.25);
  cairo_set_dash(cr, nullptr, 0, 0.0);
}

// Ids are integers, so labels need only digits and '-': they are drawn as seven-segment
// strokes instead of text. Text would go through fontconfig, which makes the bytes depend on
// the fonts installed on the machine and keeps caches alive past exit (reported as leaks
// under LeakSanitizer).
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
  SetColour(cr, kWallColour);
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
  if (radius > 0.0) {
    cairo_new_path(cr);
    cairo_arc(cr, centre.x(), centre.y(), radius, 0.0, 2.0 * std::numbers::pi);
    SetColour(cr, colour, 0.3);
    cairo_fill_preserve(cr);
    const bool overlaps = !cell.ball_overlaps.empty();
    SetColour(cr, overlaps ? kOverlapColour : colour);
    cairo_set_line_width(cr, overlaps ? 2.0 : 1.0);
    cairo_stroke(cr);
  }
  constexpr double kMarkerHalfSide = 3.0;
  cairo_new_path(cr);
  cairo_rectangle(cr, centre.x() - kMarkerHalfSide, centre.y() - kMarkerHalfSide, 2 * kMarkerHalfSide,
                  2 * kMarkerHalfSide);
  SetColour(cr, colour);
  cairo_fill(cr);

  // Up and to the right of the ball, where it does not hide the marker.
  const double shift = std::max(radius, kMarkerHalfSide) * std::numbers::sqrt2 / 2.0 + 2.0;
  DrawLabel(cr, std::to_string(robot.id), Vec2(centre.x() + shift, centre.y() - shift));
}

void DrawDiagram(cairo_t* cr, const CanvasTransform& to_canvas, const geometry::Environment& environment,
                 std::span<const geometry::RobotEstimate> robots, std::span<const geometry::RobotCells> cells) {
  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_paint(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  // Back to front: fills first, so that every outline stays visible.
  for (std::size_t k = 0; k < cells.size(); ++k) DrawCuvCell(cr, to_canvas, cells[k].cuv, kPalette[k % kPalette.size()]);
  DrawVoronoiCells(cr, to_canvas, cells);
  for (std::size_t k = 0; k < cells.size(); ++k) {
    if (cells[k].car) DrawCar(cr, to_canvas, *cells[k].car, kPalette[k % kPalette.size()]);
  }
  DrawEnvironment(cr, to_canvas, environment);
  for (std::size_t k = 0; k < cells.size(); ++k) {
    DrawRobot(cr, to_canvas, robots[k], cells[k], kPalette[k % kPalette.size()]);
  }
}

cairo_status_t AppendToString(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

struct SurfaceDeleter {
  void operator()(cairo_surface_t* surface) const { cairo_surface_destroy(surface); }
};
struct ContextDeleter {
  void operator()(cairo_t* cr) const { cairo_destroy(cr); }
};

void ThrowOnCairoError(cairo_status_t status) {
  if (status != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(std::string("cairo failed to draw the SVG: ") + cairo_status_to_string(status));
  }
}

// cairo names the page group after a process-wide surface counter ("surface1" in the first
// drawing of a process, "surface6" in a later one). Nothing refers to that id, so it is
// replaced by a fixed one to make the document a function of the diagram alone.
void NormalizePageId(std::string& svg) {
  constexpr std::string_view kGroupOpen = "<g id=\"";
  const std::size_t group = svg.find("<g id=\"surface");
  if (group == std::string::npos) return;
  const std::size_t id_start = group + kGroupOpen.size();
  const std::size_t id_end = svg.find('"', id_start);
  if (id_end == std::string::npos) return;
  const std::string_view id = std::string_view(svg).substr(id_start, id_end - id_start);
  for (const char* closer : {"\"", ")"}) {
    std::string reference = "#";
    reference.append(id).append(closer);
    if (svg.find(reference) != std::string::npos) return;
  }
  svg.replace(id_start, id_end - id_start, "cuv-diagram");
}

}  // namespace

std::string RenderSvgDiagram(const geometry::Environment& environment, std::span<const geometry::RobotEstimate> robots,
                             std::span<const geometry::RobotCells> cells, const SvgStyle& style) {
  if (robots.size() != cells.size()) throw std::invalid_argument("RenderSvgDiagram: one cell per robot expected");
  if (!(style.long_side_px > 2.0 * style.margin_px) || !(style.margin_px >= 0.0)) {
    throw std::invalid_argument("RenderSvgDiagram: canvas smaller than its margins");
  }
  const CanvasTransform to_canvas = MakeTransform(environment, robots, style);

  // Rendered to memory rather than straight to the file: a failed write then surfaces as a
  // stream error with errno instead of a bare cairo status.
  std::string svg;
  {
    const std::unique_ptr<cairo_surface_t, SurfaceDeleter> surface(
        cairo_svg_surface_create_for_stream(AppendToString, &svg, to_canvas.width(), to_canvas.height()));
    ThrowOnCairoError(cairo_surface_status(surface.get()));
    cairo_svg_surface_set_document_unit(surface.get(), CAIRO_SVG_UNIT_PX);
    const std::unique_ptr<cairo_t, ContextDeleter> cr(cairo_create(surface.get()));
    DrawDiagram(cr.get(), to_canvas, environment, robots, cells);
    ThrowOnCairoError(cairo_status(cr.get()));
    cairo_surface_finish(surface.get());
    ThrowOnCairoError(cairo_surface_status(surface.get()));
  }
  NormalizePageId(svg);
  return svg;
}

void WriteTextFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
}

}  // namespace cuvtrack::cli
