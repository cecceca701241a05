#include "harness/plot/marks.h"

#include <cstdlib>
#include <mutex>
#include <numbers>
#include <string>

#include <fontconfig/fontconfig.h>

namespace cuvtrack::plot {
namespace {

using geometry::Vec2;

constexpr const char* kFontFamily = "DejaVu Sans";

// cairo keeps every font it has used, and fontconfig its configuration, until the process
// ends; LeakSanitizer reports what they hold as leaks. Both are released once nothing draws
// any more, i.e. at exit.
void ReleaseFontCaches() {
  cairo_debug_reset_static_data();
  FcFini();
}

void RegisterFontCacheRelease() {
  static std::once_flag registered;
  std::call_once(registered, [] { std::atexit(ReleaseFontCaches); });
}

}  // namespace

void PolygonPath(cairo_t* cr, const CanvasTransform& to_canvas, const geometry::Polygon& polygon) {
  cairo_new_path(cr);
  for (const Vec2& p : polygon) {
    const Vec2 q = to_canvas(p);
    cairo_line_to(cr, q.x(), q.y());
  }
  cairo_close_path(cr);
}

void StrokePolygon(cairo_t* cr, const CanvasTransform& to_canvas, const geometry::Polygon& polygon, double width_px) {
  if (polygon.empty()) return;
  PolygonPath(cr, to_canvas, polygon);
  cairo_set_line_width(cr, width_px);
  cairo_stroke(cr);
}

void StrokePolyline(cairo_t* cr, const CanvasTransform& to_canvas, std::span<const Vec2> points, double width_px) {
  if (points.size() < 2) return;
  cairo_new_path(cr);
  for (const Vec2& p : points) {
    const Vec2 q = to_canvas(p);
    cairo_line_to(cr, q.x(), q.y());
  }
  cairo_set_line_width(cr, width_px);
  cairo_stroke(cr);
}

void DrawWalls(cairo_t* cr, const CanvasTransform& to_canvas, const geometry::Polygon& environment) {
  SetColour(cr, Rgb{0.0, 0.0, 0.0});
  cairo_set_dash(cr, nullptr, 0, 0.0);
  StrokePolygon(cr, to_canvas, environment, 2.0);
}

void DrawCar(cairo_t* cr, const CanvasTransform& to_canvas, const geometry::Polygon& car, const Rgb& colour) {
  SetColour(cr, colour);
  cairo_set_dash(cr, kCarDash.data(), static_cast<int>(kCarDash.size()), 0.0);
  StrokePolygon(cr, to_canvas, car, 1.25);
  cairo_set_dash(cr, nullptr, 0, 0.0);
}

void DrawBall(cairo_t* cr, const Vec2& centre_px, double radius_px, const Rgb& fill, double fill_alpha,
              const Rgb& edge, double edge_width_px) {
  if (!(radius_px > 0.0)) return;
  cairo_new_path(cr);
  cairo_arc(cr, centre_px.x(), centre_px.y(), radius_px, 0.0, 2.0 * std::numbers::pi);
  SetColour(cr, fill, fill_alpha);
  cairo_fill_preserve(cr);
  SetColour(cr, edge);
  cairo_set_line_width(cr, edge_width_px);
  cairo_stroke(cr);
}

void DrawMarker(cairo_t* cr, MarkerShape shape, const Vec2& centre_px, double half_size_px, const Rgb& colour) {
  const double x = centre_px.x();
  const double y = centre_px.y();
  const double h = half_size_px;
  cairo_new_path(cr);
  switch (shape) {
    case MarkerShape::kSquare:
      cairo_rectangle(cr, x - h, y - h, 2 * h, 2 * h);
      break;
    case MarkerShape::kCircle:
      cairo_arc(cr, x, y, h, 0.0, 2.0 * std::numbers::pi);
      break;
    case MarkerShape::kRingedCircle:
      DrawMarker(cr, MarkerShape::kCircle, centre_px, h, Rgb{0.0, 0.0, 0.0});
      DrawMarker(cr, MarkerShape::kCircle, centre_px, 0.75 * h, colour);
      return;
    case MarkerShape::kDiamond:
      cairo_move_to(cr, x, y - h);
      cairo_line_to(cr, x + h, y);
      cairo_line_to(cr, x, y + h);
      cairo_line_to(cr, x - h, y);
      cairo_close_path(cr);
      break;
    case MarkerShape::kCross: {
      const double d = h / std::numbers::sqrt2;
      cairo_move_to(cr, x - d, y - d);
      cairo_line_to(cr, x + d, y + d);
      cairo_move_to(cr, x - d, y + d);
      cairo_line_to(cr, x + d, y - d);
      SetColour(cr, colour);
      cairo_set_dash(cr, nullptr, 0, 0.0);
      cairo_set_line_width(cr, 2.0);
      cairo_stroke(cr);
      return;
    }
  }
  SetColour(cr, colour);
  cairo_fill(cr);
}

void DrawText(cairo_t* cr, std::string_view text, const Vec2& anchor_px, const TextStyle& style) {
  if (text.empty()) return;
  RegisterFontCacheRelease();
  const std::string owned(text);  // cairo wants a terminated string
  cairo_save(cr);
  cairo_select_font_face(cr, kFontFamily, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, style.size_px);
  cairo_text_extents_t text_extents;
  cairo_text_extents(cr, owned.c_str(), &text_extents);
  cairo_font_extents_t font_extents;
  cairo_font_extents(cr, &font_extents);
  // Offsets from the anchor to the start of the baseline, along and across the text. Across,
  // the font's ascent and descent rather than the ink, so that labels side by side line up.
  const double along = style.horizontal == Align::kStart    ? 0.0
                       : style.horizontal == Align::kCentre ? -0.5 * text_extents.x_advance
                                                            : -text_extents.x_advance;
  const double across = style.vertical == Align::kStart    ? font_extents.ascent
                        : style.vertical == Align::kCentre ? 0.5 * (font_extents.ascent - font_extents.descent)
                                                           : -font_extents.descent;
  cairo_translate(cr, anchor_px.x(), anchor_px.y());
  if (style.rotated) cairo_rotate(cr, -0.5 * std::numbers::pi);
  cairo_new_path(cr);
  cairo_move_to(cr, along, across);
  SetColour(cr, style.colour);
  cairo_show_text(cr, owned.c_str());
  cairo_restore(cr);
}

double ApproxTextWidth(std::string_view text, double size_px) {
  std::size_t code_points = 0;
  for (const char c : text) {
    if ((static_cast<unsigned char>(c) & 0xC0u) != 0x80u) ++code_points;  // not a continuation byte
  }
  return 0.6 * size_px * static_cast<double>(code_points);
}

}  // namespace cuvtrack::plot
