#pragma once
/// @file
/// What the figures of plots.h share: their layout (title band, body, legend column), the
/// world box of the map-like figures, and the checks of their inputs. Needs cairo's headers.

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/geometry/types.h"
#include "harness/plot/canvas.h"
#include "harness/plot/marks.h"

namespace cuvtrack::plot {

/// The green of the markers at robots' starts (Fig. 7) and true positions (Fig. 8).
inline constexpr Rgb kTrueGreen{0.1, 0.85, 0.1};

/// What a legend entry shows left of its label.
enum class SwatchKind {
  kLine,        ///< A short solid line.
  kDashedLine,  ///< A short dashed line.
  kMarker,      ///< A point marker.
  kBox,         ///< A small translucent box with an outline (a box plot's series).
};

/// One line of a legend.
struct LegendEntry {
  std::string label;                         ///< Text right of the swatch.
  Rgb colour{0.0, 0.0, 0.0};                 ///< Of the swatch.
  SwatchKind kind = SwatchKind::kLine;       ///< What the swatch is.
  MarkerShape marker = MarkerShape::kCircle; ///< For kMarker.
};

/// A figure's canvas: a title band on top (when the title is not empty), the body below it
/// and a legend column right of the body (when there are entries). The layout uses
/// ApproxTextWidth, so it does not change with the installed fonts.
class Figure {
 public:
  /// Lays out a body of `body_width_px` × `body_height_px` with `title` and `legend`.
  Figure(std::string title, double body_width_px, double body_height_px, std::vector<LegendEntry> legend);

  /// Paints a white canvas, `body` (in body coordinates: its top-left corner is (0, 0)), the
  /// title and the legend, and writes the image to `path` (WriteImage, the title also as the
  /// SVG's <title>).
  void Write(const std::string& path, const Painter& body) const;

  /// Width of the whole canvas, in px.
  [[nodiscard]] double width() const { return width_; }
  /// Height of the whole canvas, in px.
  [[nodiscard]] double height() const { return height_; }

 private:
  void PaintLegend(cairo_t* cr) const;

  std::string title_;
  double body_width_ = 0.0;
  double body_height_ = 0.0;
  double title_band_ = 0.0;
  double width_ = 0.0;
  double height_ = 0.0;
  std::vector<LegendEntry> legend_;
};

/// The transform of a map-like figure (Fig. 7, 8, 10): `box` on an 800 px canvas with a 24 px
/// margin, a box thinner than 1e-9 m along an axis widened to 1 m along it. Throws
/// std::invalid_argument naming `function` when the box is empty (nothing to draw).
[[nodiscard]] CanvasTransform MapTransform(const BoundingBox& box, std::string_view function);

/// "name[index]", the name of an element of a field in error messages.
[[nodiscard]] std::string Indexed(std::string_view name, std::size_t index);

/// Throws std::invalid_argument "`function`: `field` is not finite" unless `p` is finite.
void CheckFinite(const geometry::Vec2& p, std::string_view function, const std::string& field);

/// Throws std::invalid_argument "`function`: `field`[k] is not finite" for the first
/// non-finite points[k].
void CheckFinite(std::span<const geometry::Vec2> points, std::string_view function, std::string_view field);

/// Throws std::invalid_argument "`function`: `field`[k] is not finite" for the first
/// non-finite values[k].
void CheckFinite(std::span<const double> values, std::string_view function, std::string_view field);

}  // namespace cuvtrack::plot
