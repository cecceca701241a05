#include "harness/plot/canvas.h"

#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

#include <cairo-svg.h>

namespace cuvtrack::plot {
namespace {

using geometry::Vec2;

// Tableau 10, distinct hues that stay readable when translucent and overlapping, with its
// grey replaced by indigo so that no robot looks like grey edges or paths.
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
using Surface = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;

void ThrowOnCairoError(cairo_status_t status, ImageFormat format) {
  if (status != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(std::string("cairo failed to draw the ") + (format == ImageFormat::kSvg ? "SVG" : "PNG") +
                             ": " + cairo_status_to_string(status));
  }
}

// Paints onto `surface`, then checks both the context and the surface.
void Paint(cairo_surface_t* surface, ImageFormat format, const Painter& paint) {
  ThrowOnCairoError(cairo_surface_status(surface), format);
  const std::unique_ptr<cairo_t, ContextDeleter> cr(cairo_create(surface));
  paint(cr.get());
  ThrowOnCairoError(cairo_status(cr.get()), format);
}

// cairo names the page group after a process-wide surface counter ("surface1" in the first
// drawing of a process, "surface6" in a later one). Nothing refers to that id, so it is
// replaced by a fixed one to make the document a function of the drawing alone.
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

std::string EscapeXml(std::string_view text) {
  std::string escaped;
  for (const char c : text) {
    switch (c) {
      case '&': escaped += "&amp;"; break;
      case '<': escaped += "&lt;"; break;
      case '>': escaped += "&gt;"; break;
      case '"': escaped += "&quot;"; break;
      default: escaped += c;
    }
  }
  return escaped;
}

// Puts <title> first inside the root <svg> element, where viewers show it as the document's name.
void InsertTitle(std::string& svg, std::string_view title) {
  if (title.empty()) return;
  const std::size_t root = svg.find("<svg");
  if (root == std::string::npos) return;
  const std::size_t root_end = svg.find('>', root);
  if (root_end == std::string::npos) return;
  svg.insert(root_end + 1, "\n<title>" + EscapeXml(title) + "</title>");
}

std::string RenderSvg(double width_px, double height_px, const Painter& paint, std::string_view title) {
  std::string svg;
  {
    const Surface surface(cairo_svg_surface_create_for_stream(AppendToString, &svg, width_px, height_px));
    cairo_svg_surface_set_document_unit(surface.get(), CAIRO_SVG_UNIT_PX);
    Paint(surface.get(), ImageFormat::kSvg, paint);
    cairo_surface_finish(surface.get());
    ThrowOnCairoError(cairo_surface_status(surface.get()), ImageFormat::kSvg);
  }
  NormalizePageId(svg);
  InsertTitle(svg, title);
  return svg;
}

std::string RenderPng(double width_px, double height_px, const Painter& paint) {
  const Surface surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, static_cast<int>(std::ceil(width_px)),
                                                   static_cast<int>(std::ceil(height_px))));
  Paint(surface.get(), ImageFormat::kPng, paint);
  cairo_surface_flush(surface.get());
  std::string png;
  ThrowOnCairoError(cairo_surface_write_to_png_stream(surface.get(), AppendToString, &png), ImageFormat::kPng);
  return png;
}

}  // namespace

const Rgb& PaletteColour(int index) {
  constexpr int kSize = static_cast<int>(kPalette.size());
  return kPalette[static_cast<std::size_t>((index % kSize + kSize) % kSize)];
}

void SetColour(cairo_t* cr, const Rgb& colour, double alpha) {
  cairo_set_source_rgba(cr, colour.r, colour.g, colour.b, alpha);
}

void BoundingBox::Add(const Vec2& p) { Add(p, 0.0); }

void BoundingBox::Add(const Vec2& centre, double radius) {
  const Vec2 reach = Vec2::Constant(radius);
  if (empty_) {
    min_ = centre - reach;
    max_ = centre + reach;
    empty_ = false;
    return;
  }
  min_ = min_.cwiseMin(centre - reach);
  max_ = max_.cwiseMax(centre + reach);
}

void BoundingBox::Add(const geometry::Polygon& polygon) {
  for (const Vec2& p : polygon) Add(p);
}

CanvasTransform::CanvasTransform(const Vec2& world_min, const Vec2& world_max, double long_side_px,
                                 double margin_px) {
  if (!(long_side_px > 2.0 * margin_px) || !(margin_px >= 0.0) || !std::isfinite(long_side_px)) {
    throw std::invalid_argument("CanvasTransform: canvas smaller than its margins");
  }
  const Vec2 extent = (world_max - world_min).cwiseMax(1e-300);
  scale_ = (long_side_px - 2.0 * margin_px) / extent.maxCoeff();
  width_ = std::ceil(extent.x() * scale_ + 2.0 * margin_px);
  height_ = std::ceil(extent.y() * scale_ + 2.0 * margin_px);
  // Centre the drawing on the rounded-up area.
  offset_ = Vec2(0.5 * (width_ - extent.x() * scale_), 0.5 * (height_ - extent.y() * scale_));
  world_min_ = world_min;
  world_max_y_ = world_max.y();
}

std::string RenderImage(ImageFormat format, double width_px, double height_px, const Painter& paint,
                        std::string_view title) {
  constexpr double kMaxSide = 32767.0;  // cairo's limit for image surfaces
  if (!(width_px > 0.0 && width_px <= kMaxSide) || !(height_px > 0.0 && height_px <= kMaxSide)) {
    throw std::invalid_argument("RenderImage: canvas size must be in (0, 32767] px");
  }
  return format == ImageFormat::kSvg ? RenderSvg(width_px, height_px, paint, title)
                                     : RenderPng(width_px, height_px, paint);
}

void WriteImage(const std::string& path, double width_px, double height_px, const Painter& paint,
                std::string_view title) {
  const ImageFormat format = FormatFromPath(path);
  WriteFile(path, RenderImage(format, width_px, height_px, paint, title));
}

}  // namespace cuvtrack::plot
