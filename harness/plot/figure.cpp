#include "harness/plot/figure.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace cuvtrack::plot {
namespace {

using geometry::Vec2;

constexpr double kTitleBand = 36.0;      // px
constexpr double kTitleSize = 16.0;      // px
constexpr double kLegendPad = 12.0;      // px, around the legend's entries
constexpr double kLegendRow = 20.0;      // px per entry
constexpr double kLegendSwatch = 22.0;   // px
constexpr double kLegendGap = 6.0;       // px between swatch and label
constexpr double kLegendTextSize = 12.0; // px

void DrawSwatch(cairo_t* cr, const LegendEntry& entry, const Vec2& left_middle) {
  const Vec2 right_middle = left_middle + Vec2(kLegendSwatch, 0.0);
  const Vec2 centre = left_middle + Vec2(0.5 * kLegendSwatch, 0.0);
  switch (entry.kind) {
    case SwatchKind::kLine:
    case SwatchKind::kDashedLine: {
      if (entry.kind == SwatchKind::kDashedLine) {
        cairo_set_dash(cr, kCarDash.data(), static_cast<int>(kCarDash.size()), 0.0);
      }
      cairo_new_path(cr);
      cairo_move_to(cr, left_middle.x(), left_middle.y());
      cairo_line_to(cr, right_middle.x(), right_middle.y());
      SetColour(cr, entry.colour);
      cairo_set_line_width(cr, 2.0);
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0.0);
      break;
    }
    case SwatchKind::kMarker:
      DrawMarker(cr, entry.marker, centre, 4.5, entry.colour);
      break;
    case SwatchKind::kBox:
      cairo_new_path(cr);
      cairo_rectangle(cr, centre.x() - 7.0, centre.y() - 5.0, 14.0, 10.0);
      SetColour(cr, entry.colour, 0.25);
      cairo_fill_preserve(cr);
      SetColour(cr, entry.colour);
      cairo_set_line_width(cr, 1.5);
      cairo_stroke(cr);
      break;
  }
}

[[noreturn]] void ThrowNotFinite(std::string_view function, std::string_view field) {
  throw std::invalid_argument(std::string(function) + ": " + std::string(field) + " is not finite");
}

}  // namespace

Figure::Figure(std::string title, double body_width_px, double body_height_px, std::vector<LegendEntry> legend)
    : title_(std::move(title)),
      body_width_(body_width_px),
      body_height_(body_height_px),
      title_band_(title_.empty() ? 0.0 : kTitleBand),
      legend_(std::move(legend)) {
  double legend_width = 0.0;
  double legend_height = 0.0;
  if (!legend_.empty()) {
    double widest = 0.0;
    for (const LegendEntry& entry : legend_) widest = std::max(widest, ApproxTextWidth(entry.label, kLegendTextSize));
    legend_width = kLegendPad + kLegendSwatch + kLegendGap + widest + 2.0 * kLegendPad;
    legend_height = 2.0 * kLegendPad + kLegendRow * static_cast<double>(legend_.size());
  }
  width_ = std::ceil(body_width_ + legend_width);
  height_ = std::ceil(title_band_ + std::max(body_height_, legend_height));
}

void Figure::Write(const std::string& path, const Painter& body) const {
  WriteImage(
      path, width_, height_,
      [&](cairo_t* cr) {
        cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
        cairo_paint(cr);
        cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
        cairo_save(cr);
        cairo_translate(cr, 0.0, title_band_);
        body(cr);
        cairo_restore(cr);
        DrawText(cr, title_, Vec2(0.5 * body_width_, 0.5 * title_band_),
                 TextStyle{.size_px = kTitleSize, .horizontal = Align::kCentre});
        PaintLegend(cr);
      },
      title_);
}

void Figure::PaintLegend(cairo_t* cr) const {
  const double left = body_width_ + kLegendPad;
  for (std::size_t k = 0; k < legend_.size(); ++k) {
    const double middle = title_band_ + kLegendPad + kLegendRow * (static_cast<double>(k) + 0.5);
    DrawSwatch(cr, legend_[k], Vec2(left, middle));
    DrawText(cr, legend_[k].label, Vec2(left + kLegendSwatch + kLegendGap, middle),
             TextStyle{.size_px = kLegendTextSize});
  }
}

CanvasTransform MapTransform(const BoundingBox& box, std::string_view function) {
  if (box.empty()) throw std::invalid_argument(std::string(function) + ": nothing to draw");
  Vec2 lo = box.min();
  Vec2 hi = box.max();
  for (int axis = 0; axis < 2; ++axis) {
    if (hi[axis] - lo[axis] < 1e-9) {
      lo[axis] -= 0.5;
      hi[axis] += 0.5;
    }
  }
  return CanvasTransform(lo, hi, 800.0, 24.0);
}

std::string Indexed(std::string_view name, std::size_t index) {
  return std::string(name) + "[" + std::to_string(index) + "]";
}

void CheckFinite(const Vec2& p, std::string_view function, const std::string& field) {
  if (!p.allFinite()) ThrowNotFinite(function, field);
}

void CheckFinite(std::span<const Vec2> points, std::string_view function, std::string_view field) {
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (!points[k].allFinite()) ThrowNotFinite(function, Indexed(field, k));
  }
}

void CheckFinite(std::span<const double> values, std::string_view function, std::string_view field) {
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (!std::isfinite(values[k])) ThrowNotFinite(function, Indexed(field, k));
  }
}

}  // namespace cuvtrack::plot
