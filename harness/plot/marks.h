#pragma once
/// @file
/// The marks the drawings are made of: polygon and polyline paths, point markers and text,
/// all in canvas px. Needs cairo's headers, as canvas.h does.

#include <array>
#include <span>
#include <string_view>

#include <cairo.h>

#include "core/geometry/types.h"
#include "harness/plot/canvas.h"

namespace cuvtrack::plot {

/// Replaces the current path by the closed outline of `polygon` (world coordinates).
void PolygonPath(cairo_t* cr, const CanvasTransform& to_canvas, const geometry::Polygon& polygon);

/// Strokes the outline of `polygon` with the current source and dash; nothing when it is empty.
void StrokePolygon(cairo_t* cr, const CanvasTransform& to_canvas, const geometry::Polygon& polygon, double width_px);

/// Strokes the open polyline through `points` (world coordinates) with the current source and
/// dash; nothing for fewer than two points.
void StrokePolyline(cairo_t* cr, const CanvasTransform& to_canvas, std::span<const geometry::Vec2> points,
                    double width_px);

/// Strokes the outline of an environment: solid black, 2 px.
void DrawWalls(cairo_t* cr, const CanvasTransform& to_canvas, const geometry::Polygon& environment);

/// The dash pattern of collision avoidance regions (CARs), in px: 5 on, 3 off.
inline constexpr std::array<double, 2> kCarDash = {5.0, 3.0};

/// Strokes the outline of a CAR: dashed (kCarDash) in `colour`, 1.25 px; nothing when it is empty.
void DrawCar(cairo_t* cr, const CanvasTransform& to_canvas, const geometry::Polygon& car, const Rgb& colour);

/// Draws a disc of `radius_px` about `centre_px` (an uncertainty ball): filled with `fill` at
/// opacity `fill_alpha`, edged with `edge` at `edge_width_px`. Nothing when the radius is not positive.
void DrawBall(cairo_t* cr, const geometry::Vec2& centre_px, double radius_px, const Rgb& fill, double fill_alpha,
              const Rgb& edge, double edge_width_px);

/// Shapes of point markers.
enum class MarkerShape {
  kSquare,   ///< Filled axis-aligned square.
  kCircle,   ///< Filled disc.
  kDiamond,  ///< Filled square standing on a corner.
  kCross,    ///< Stroked ×.
  kRingedCircle,  ///< Filled disc in a thin black ring, visible on any background.
};

/// Draws a marker centred at `centre_px` that reaches `half_size_px` from its centre.
void DrawMarker(cairo_t* cr, MarkerShape shape, const geometry::Vec2& centre_px, double half_size_px,
                const Rgb& colour);

/// Where text stands relative to its anchor point.
enum class Align {
  kStart,   ///< Anchor at the left (horizontally) or the top (vertically) of the text.
  kCentre,  ///< Anchor at the middle.
  kEnd,     ///< Anchor at the right or the bottom.
};

/// How a piece of text is set.
struct TextStyle {
  double size_px = 12.0;              ///< Font size.
  Align horizontal = Align::kStart;   ///< Along the text.
  Align vertical = Align::kCentre;    ///< Across the text, by the font's ascent and descent.
  bool rotated = false;               ///< Read bottom to top (a vertical axis label).
  Rgb colour{0.1, 0.1, 0.1};          ///< Ink.
};

/// Draws UTF-8 `text` at `anchor_px` with cairo's toy text API in the fixed font family
/// "DejaVu Sans" (or what fontconfig substitutes for it). The glyphs depend on the installed
/// fonts. The first call registers an exit handler that releases cairo's and fontconfig's
/// caches, so that leak checkers see no font data alive at exit.
void DrawText(cairo_t* cr, std::string_view text, const geometry::Vec2& anchor_px, const TextStyle& style = {});

/// A font-independent estimate of the width of `text` set at `size_px`, for layouts that
/// must not change with the installed fonts.
[[nodiscard]] double ApproxTextWidth(std::string_view text, double size_px);

}  // namespace cuvtrack::plot
