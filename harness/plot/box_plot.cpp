#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "harness/plot/figure.h"
#include "harness/plot/plots.h"

namespace cuvtrack::plot {
namespace {

using geometry::Vec2;

constexpr std::string_view kFunction = "WriteBoxPlot";
constexpr double kAreaHeight = 360.0;   // px, the plot area inside the axes
constexpr double kMinAreaWidth = 480.0; // px
constexpr double kLeft = 76.0;          // px, for tick labels and the y label
constexpr double kRight = 16.0;         // px
constexpr double kTop = 12.0;           // px
constexpr double kBottom = 56.0;        // px, for group labels and the x label
constexpr double kTickSize = 11.0;      // px, font
constexpr double kLabelSize = 13.0;     // px, font
constexpr Rgb kAxisInk{0.0, 0.0, 0.0};
constexpr Rgb kGridInk{0.88, 0.88, 0.88};

// Series 0, 1 and 2 as in the paper's Fig. 9 and 11 (black, blue, red), then the palette from
// its purple on (its entries 0–3 are close to blue and red, or to each other).
Rgb SeriesColour(std::size_t index) {
  constexpr std::array<Rgb, 3> kFirst = {{{0.1, 0.1, 0.1}, {0.0, 0.3, 0.9}, {0.85, 0.1, 0.1}}};
  return index < kFirst.size() ? kFirst[index] : PaletteColour(static_cast<int>(index) + 1);
}

// Type 7: linear interpolation between the order statistics around h = (n - 1) p.
double Quantile(const std::vector<double>& sorted, double p) {
  const double h = static_cast<double>(sorted.size() - 1) * p;
  const std::size_t below = static_cast<std::size_t>(std::floor(h));
  if (below + 1 >= sorted.size()) return sorted.back();
  return sorted[below] + (h - static_cast<double>(below)) * (sorted[below + 1] - sorted[below]);
}

// The value axis: ticks at a 1, 2 or 5 times a power of ten, about five of them, spanning the data.
struct ValueAxis {
  double low = 0.0;
  double high = 1.0;
  double step = 0.2;
  int decimals = 1;

  [[nodiscard]] int tick_count() const { return static_cast<int>(std::lround((high - low) / step)) + 1; }
  [[nodiscard]] double tick(int k) const { return low + k * step; }
};

ValueAxis MakeValueAxis(const BoxPlot& plot) {
  double lo = INFINITY;
  double hi = -INFINITY;
  for (const BoxGroup& group : plot.groups) {
    for (const BoxSeries& series : group.series) {
      for (const double v : series.values) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
  }
  if (lo > hi) {
    lo = 0.0;
    hi = 1.0;
  }
  if (hi - lo <= 1e-12 * std::max(1.0, std::abs(lo))) {
    const double pad = lo == 0.0 ? 0.5 : 0.1 * std::abs(lo);
    lo -= pad;
    hi += pad;
  }
  const double raw = (hi - lo) / 5.0;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double normalized = raw / magnitude;
  const double factor = normalized <= 1.0 ? 1.0 : normalized <= 2.0 ? 2.0 : normalized <= 5.0 ? 5.0 : 10.0;
  ValueAxis axis;
  axis.step = factor * magnitude;
  axis.low = std::floor(lo / axis.step) * axis.step;
  axis.high = std::ceil(hi / axis.step) * axis.step;
  axis.decimals = std::max(0, static_cast<int>(-std::floor(std::log10(axis.step) + 1e-9)));
  return axis;
}

std::string FormatTick(double value, int decimals) {
  if (std::abs(value) < 0.5 * std::pow(10.0, -decimals)) value = 0.0;  // no "-0.0"
  char buffer[64];
  const std::to_chars_result result =
      std::to_chars(std::begin(buffer), std::end(buffer), value, std::chars_format::fixed, decimals);
  return std::string(buffer, result.ptr);
}

std::size_t MaxSeries(const BoxPlot& plot) {
  std::size_t most = 0;
  for (const BoxGroup& group : plot.groups) most = std::max(most, group.series.size());
  return most;
}

std::vector<LegendEntry> Legend(const BoxPlot& plot, std::size_t series_count) {
  std::vector<LegendEntry> legend;
  for (std::size_t k = 0; k < series_count; ++k) {
    std::string name;
    for (const BoxGroup& group : plot.groups) {
      if (k < group.series.size() && !group.series[k].name.empty()) {
        name = group.series[k].name;
        break;
      }
    }
    legend.push_back({name.empty() ? "series " + std::to_string(k) : name, SeriesColour(k), SwatchKind::kBox});
  }
  return legend;
}

// Everything in body px: the plot area is [kLeft, kLeft + width] × [kTop, kTop + kAreaHeight].
class BoxPainter {
 public:
  BoxPainter(const BoxPlot& plot, const ValueAxis& axis, double area_width, std::size_t series_count)
      : plot_(plot), axis_(axis), area_width_(area_width), series_count_(series_count) {}

  void operator()(cairo_t* cr) const {
    DrawValueAxis(cr);
    const double group_width = area_width_ / static_cast<double>(std::max<std::size_t>(1, plot_.groups.size()));
    const double slot = 0.8 * group_width / static_cast<double>(std::max<std::size_t>(1, series_count_));
    for (std::size_t g = 0; g < plot_.groups.size(); ++g) {
      const double group_left = kLeft + group_width * static_cast<double>(g);
      const BoxGroup& group = plot_.groups[g];
      for (std::size_t k = 0; k < group.series.size(); ++k) {
        if (group.series[k].values.empty()) continue;
        const double centre = group_left + 0.1 * group_width + slot * (static_cast<double>(k) + 0.5);
        DrawBox(cr, Summarize(group.series[k].values), centre, 0.7 * slot, SeriesColour(k));
      }
      DrawText(cr, group.label, Vec2(group_left + 0.5 * group_width, kTop + kAreaHeight + 16.0),
               TextStyle{.size_px = kLabelSize, .horizontal = Align::kCentre});
    }
    SetColour(cr, kAxisInk);
    cairo_new_path(cr);
    cairo_rectangle(cr, kLeft, kTop, area_width_, kAreaHeight);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
    DrawText(cr, plot_.x_label, Vec2(kLeft + 0.5 * area_width_, kTop + kAreaHeight + 40.0),
             TextStyle{.size_px = kLabelSize, .horizontal = Align::kCentre});
    DrawText(cr, plot_.y_label, Vec2(16.0, kTop + 0.5 * kAreaHeight),
             TextStyle{.size_px = kLabelSize, .horizontal = Align::kCentre, .rotated = true});
  }

 private:
  [[nodiscard]] double Y(double value) const {
    return kTop + kAreaHeight * (axis_.high - value) / (axis_.high - axis_.low);
  }

  void Line(cairo_t* cr, double x0, double y0, double x1, double y1, double width) const {
    cairo_new_path(cr);
    cairo_move_to(cr, x0, y0);
    cairo_line_to(cr, x1, y1);
    cairo_set_line_width(cr, width);
    cairo_stroke(cr);
  }

  // Grid lines, ticks and their numbers.
  void DrawValueAxis(cairo_t* cr) const {
    for (int k = 0; k < axis_.tick_count(); ++k) {
      const double y = Y(axis_.tick(k));
      SetColour(cr, kGridInk);
      Line(cr, kLeft, y, kLeft + area_width_, y, 1.0);
      SetColour(cr, kAxisInk);
      Line(cr, kLeft - 5.0, y, kLeft, y, 1.0);
      DrawText(cr, FormatTick(axis_.tick(k), axis_.decimals), Vec2(kLeft - 8.0, y),
               TextStyle{.size_px = kTickSize, .horizontal = Align::kEnd});
    }
  }

  void DrawBox(cairo_t* cr, const BoxSummary& summary, double centre, double width, const Rgb& colour) const {
    const double left = centre - 0.5 * width;
    SetColour(cr, colour);
    Line(cr, centre, Y(summary.q3), centre, Y(summary.whisker_high), 1.25);
    Line(cr, centre, Y(summary.q1), centre, Y(summary.whisker_low), 1.25);
    Line(cr, centre - 0.25 * width, Y(summary.whisker_high), centre + 0.25 * width, Y(summary.whisker_high), 1.25);
    Line(cr, centre - 0.25 * width, Y(summary.whisker_low), centre + 0.25 * width, Y(summary.whisker_low), 1.25);
    cairo_new_path(cr);
    cairo_rectangle(cr, left, Y(summary.q3), width, Y(summary.q1) - Y(summary.q3));
    SetColour(cr, colour, 0.25);
    cairo_fill_preserve(cr);
    SetColour(cr, colour);
    cairo_set_line_width(cr, 1.5);
    cairo_stroke(cr);
    Line(cr, left, Y(summary.median), left + width, Y(summary.median), 2.5);
    for (const double outlier : summary.outliers) {
      DrawMarker(cr, MarkerShape::kCircle, Vec2(centre, Y(outlier)), 2.5, colour);
    }
  }

  const BoxPlot& plot_;
  const ValueAxis& axis_;
  double area_width_;
  std::size_t series_count_;
};

}  // namespace

BoxSummary Summarize(std::vector<double> values) {
  if (values.empty()) throw std::invalid_argument("Summarize: no values");
  CheckFinite(values, "Summarize", "values");
  std::sort(values.begin(), values.end());
  BoxSummary summary;
  summary.min = values.front();
  summary.max = values.back();
  summary.q1 = Quantile(values, 0.25);
  summary.median = Quantile(values, 0.5);
  summary.q3 = Quantile(values, 0.75);
  const double reach = 1.5 * (summary.q3 - summary.q1);
  summary.whisker_low = *std::lower_bound(values.begin(), values.end(), summary.q1 - reach);
  summary.whisker_high = *(std::upper_bound(values.begin(), values.end(), summary.q3 + reach) - 1);
  for (const double v : values) {
    if (v < summary.whisker_low || v > summary.whisker_high) summary.outliers.push_back(v);
  }
  return summary;
}

void WriteBoxPlot(const std::string& path, const BoxPlot& plot) {
  (void)FormatFromPath(path);
  for (std::size_t g = 0; g < plot.groups.size(); ++g) {
    for (std::size_t k = 0; k < plot.groups[g].series.size(); ++k) {
      CheckFinite(plot.groups[g].series[k].values, kFunction,
                  Indexed(Indexed("groups", g) + ".series", k) + ".values");
    }
  }
  const std::size_t series_count = MaxSeries(plot);
  const double area_width = std::max(
      kMinAreaWidth, static_cast<double>(plot.groups.size()) * (28.0 * static_cast<double>(series_count) + 24.0));
  const ValueAxis axis = MakeValueAxis(plot);
  const Figure figure(plot.title, kLeft + area_width + kRight, kTop + kAreaHeight + kBottom,
                      Legend(plot, series_count));
  figure.Write(path, BoxPainter(plot, axis, area_width, series_count));
}

}  // namespace cuvtrack::plot
