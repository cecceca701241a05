#pragma once
/// @file
/// The canvas under every drawing of the harness: colours, the world-to-pixel mapping, and
/// rendering a cairo drawing to SVG or PNG bytes or a file. Including this header needs cairo's
/// headers (link PkgConfig::CAIRO); the plots of plots.h do not.

#include <functional>
#include <string>
#include <string_view>

#include <cairo.h>

#include "core/geometry/types.h"
#include "harness/plot/image.h"

namespace cuvtrack::plot {

/// An opaque colour, each channel in [0, 1].
struct Rgb {
  double r, g, b;
};

/// Colour `index` of a fixed palette of ten distinct hues (Tableau 10 with its grey replaced by
/// indigo), repeating every ten; any int, negative ones too, picks a colour.
[[nodiscard]] const Rgb& PaletteColour(int index);

/// Sets the source of `cr` to `colour` with opacity `alpha`.
void SetColour(cairo_t* cr, const Rgb& colour, double alpha = 1.0);

/// The smallest axis-aligned box holding every point and disc added to it.
class BoundingBox {
 public:
  /// Grows the box to hold `p`.
  void Add(const geometry::Vec2& p);
  /// Grows the box to hold the disc of `radius` about `centre`.
  void Add(const geometry::Vec2& centre, double radius);
  /// Grows the box to hold every vertex of `polygon`.
  void Add(const geometry::Polygon& polygon);
  /// Nothing was added.
  [[nodiscard]] bool empty() const { return empty_; }
  /// Lower-left corner; (0, 0) while empty.
  [[nodiscard]] const geometry::Vec2& min() const { return min_; }
  /// Upper-right corner; (0, 0) while empty.
  [[nodiscard]] const geometry::Vec2& max() const { return max_; }

 private:
  bool empty_ = true;
  geometry::Vec2 min_ = geometry::Vec2::Zero();
  geometry::Vec2 max_ = geometry::Vec2::Zero();
};

/// World (metres, y up) to canvas (px, y down), keeping the aspect ratio. Points are mapped
/// by hand rather than through a cairo matrix with negative y scale, so that text and line
/// widths stay in plain px.
class CanvasTransform {
 public:
  /// Fits the box [world_min, world_max] into an area at the canvas origin whose longer side
  /// is `long_side_px`, `margin_px` of it being blank border on every side; the area's size is
  /// rounded up to whole px and the drawing centred on it. Throws std::invalid_argument unless
  /// long_side_px > 2 margin_px ≥ 0.
  CanvasTransform(const geometry::Vec2& world_min, const geometry::Vec2& world_max, double long_side_px,
                  double margin_px);

  /// The canvas point of world point `p`.
  [[nodiscard]] geometry::Vec2 operator()(const geometry::Vec2& p) const {
    return {offset_.x() + (p.x() - world_min_.x()) * scale_, offset_.y() + (world_max_y_ - p.y()) * scale_};
  }
  /// A world length in px.
  [[nodiscard]] double Length(double metres) const { return metres * scale_; }
  /// Width of the area, in whole px.
  [[nodiscard]] double width() const { return width_; }
  /// Height of the area, in whole px.
  [[nodiscard]] double height() const { return height_; }

 private:
  double scale_ = 1.0;
  double width_ = 0.0;
  double height_ = 0.0;
  geometry::Vec2 offset_ = geometry::Vec2::Zero();
  geometry::Vec2 world_min_ = geometry::Vec2::Zero();
  double world_max_y_ = 0.0;
};

/// Draws a picture onto a cairo context whose user units are canvas px (origin top left, y down).
using Painter = std::function<void(cairo_t* cr)>;

/// Runs `paint` on a `width_px` × `height_px` canvas and returns the image as `format` (PNG:
/// the size rounded up to whole px, 24-bit RGB). An SVG gets `title`, when not empty, as its
/// <title> element. The bytes depend only on the arguments and on the fonts installed (when
/// `paint` draws text): cairo's process-wide surface counter is kept out of the document.
/// Throws std::invalid_argument for a size that is not positive and finite, std::runtime_error
/// when cairo fails; exceptions of `paint` pass through.
[[nodiscard]] std::string RenderImage(ImageFormat format, double width_px, double height_px, const Painter& paint,
                                      std::string_view title = {});

/// Renders as RenderImage does, in the format of the extension of `path` (FormatFromPath), and
/// writes the result to `path` (WriteFile). The format is checked before anything is drawn.
void WriteImage(const std::string& path, double width_px, double height_px, const Painter& paint,
                std::string_view title = {});

}  // namespace cuvtrack::plot
