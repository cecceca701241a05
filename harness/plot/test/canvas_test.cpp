#include "harness/plot/canvas.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "harness/plot/marks.h"
#include "harness/plot/test/plot_test_util.h"

namespace cuvtrack::plot {
namespace {

using geometry::Vec2;
using testing::Count;
using testing::kPngSignature;

bool operator==(const Rgb& a, const Rgb& b) { return a.r == b.r && a.g == b.g && a.b == b.b; }

// A little of everything: a filled polygon, a dashed outline, markers and text.
void Sample(cairo_t* cr) {
  const CanvasTransform to_canvas(Vec2(0.0, 0.0), Vec2(4.0, 2.0), 200.0, 10.0);
  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_paint(cr);
  const geometry::Polygon square = {Vec2(1, 0.5), Vec2(2, 0.5), Vec2(2, 1.5), Vec2(1, 1.5)};
  PolygonPath(cr, to_canvas, square);
  SetColour(cr, PaletteColour(0), 0.3);
  cairo_fill(cr);
  DrawCar(cr, to_canvas, square, PaletteColour(1));
  DrawWalls(cr, to_canvas, {Vec2(0, 0), Vec2(4, 0), Vec2(4, 2), Vec2(0, 2)});
  for (const MarkerShape shape : {MarkerShape::kSquare, MarkerShape::kCircle, MarkerShape::kDiamond,
                                  MarkerShape::kCross, MarkerShape::kRingedCircle}) {
    DrawMarker(cr, shape, Vec2(20.0 + 30.0 * static_cast<int>(shape), 50.0), 5.0, PaletteColour(2));
  }
  DrawText(cr, "σ = 0.25 m", Vec2(100.0, 80.0), TextStyle{.horizontal = Align::kCentre});
  DrawText(cr, "up", Vec2(10.0, 60.0), TextStyle{.rotated = true});
}

std::uint32_t BigEndian32(const std::string& bytes, std::size_t at) {
  std::uint32_t value = 0;
  for (std::size_t k = 0; k < 4; ++k) value = (value << 8) | static_cast<unsigned char>(bytes[at + k]);
  return value;
}

TEST(CanvasTest, PaletteRepeatsEveryTenColours) {
  EXPECT_TRUE(PaletteColour(10) == PaletteColour(0));
  EXPECT_TRUE(PaletteColour(-1) == PaletteColour(9));
  EXPECT_TRUE(PaletteColour(23) == PaletteColour(3));
  EXPECT_FALSE(PaletteColour(1) == PaletteColour(2));
}

TEST(CanvasTest, BoundingBoxHoldsPointsAndDiscs) {
  BoundingBox box;
  EXPECT_TRUE(box.empty());
  box.Add(Vec2(1.0, 2.0));
  EXPECT_FALSE(box.empty());
  EXPECT_EQ(box.min(), Vec2(1.0, 2.0));
  EXPECT_EQ(box.max(), Vec2(1.0, 2.0));
  box.Add(Vec2(3.0, 0.0), 0.5);
  box.Add(geometry::Polygon{Vec2(-1.0, 1.0)});
  EXPECT_EQ(box.min(), Vec2(-1.0, -0.5));
  EXPECT_EQ(box.max(), Vec2(3.5, 2.0));
}

TEST(CanvasTest, TransformFitsTheLongerSideAndFlipsY) {
  // 4 m × 2 m into 200 px with 10 px margins: 45 px per metre, a 200 × 110 px area.
  const CanvasTransform to_canvas(Vec2(1.0, 1.0), Vec2(5.0, 3.0), 200.0, 10.0);
  EXPECT_EQ(to_canvas.width(), 200.0);
  EXPECT_EQ(to_canvas.height(), 110.0);
  EXPECT_EQ(to_canvas.Length(2.0), 90.0);
  EXPECT_EQ(to_canvas(Vec2(1.0, 1.0)), Vec2(10.0, 100.0));
  EXPECT_EQ(to_canvas(Vec2(5.0, 3.0)), Vec2(190.0, 10.0));
  EXPECT_THROW(CanvasTransform(Vec2(0, 0), Vec2(1, 1), 20.0, 10.0), std::invalid_argument);
  EXPECT_THROW(CanvasTransform(Vec2(0, 0), Vec2(1, 1), 200.0, -1.0), std::invalid_argument);
}

TEST(CanvasTest, SvgIsDeterministicAndFreeOfTheSurfaceCounter) {
  const std::string first = RenderImage(ImageFormat::kSvg, 200.0, 110.0, Sample);
  const std::string second = RenderImage(ImageFormat::kSvg, 200.0, 110.0, Sample);
  EXPECT_EQ(first, second);
  EXPECT_EQ(first.rfind("<?xml", 0), 0u);
  EXPECT_NE(first.find("width=\"200px\""), std::string::npos) << first.substr(0, 400);
  EXPECT_NE(first.find("<g id=\"cuv-diagram\""), std::string::npos);
  EXPECT_EQ(first.find("id=\"surface"), std::string::npos);
  EXPECT_EQ(Count(first, "stroke-dasharray"), 1u);  // the CAR
  EXPECT_EQ(first.find("<title>"), std::string::npos);  // none asked for
  EXPECT_GE(Count(first, "<use xlink:href=\"#glyph"), 10u);  // "σ = 0.25 m" and "up", less the spaces
}

TEST(CanvasTest, SvgTitleIsEscaped) {
  const std::string svg = RenderImage(ImageFormat::kSvg, 50.0, 50.0, Sample, "OSP & DIP <σ>");
  EXPECT_EQ(Count(svg, "<title>OSP &amp; DIP &lt;σ&gt;</title>"), 1u) << svg.substr(0, 400);
  EXPECT_LT(svg.find("<svg"), svg.find("<title>"));
}

TEST(CanvasTest, PngIsDeterministicAndOfTheRoundedUpSize) {
  const std::string first = RenderImage(ImageFormat::kPng, 200.0, 109.2, Sample, "ignored");
  const std::string second = RenderImage(ImageFormat::kPng, 200.0, 109.2, Sample);
  EXPECT_EQ(first, second);
  ASSERT_GT(first.size(), 24u);
  EXPECT_EQ(first.substr(0, kPngSignature.size()), kPngSignature);
  EXPECT_EQ(first.substr(12, 4), "IHDR");
  EXPECT_EQ(BigEndian32(first, 16), 200u);
  EXPECT_EQ(BigEndian32(first, 20), 110u);
}

TEST(CanvasTest, RejectsEmptyCanvases) {
  for (const ImageFormat format : {ImageFormat::kSvg, ImageFormat::kPng}) {
    EXPECT_THROW((void)RenderImage(format, 0.0, 10.0, Sample), std::invalid_argument);
    EXPECT_THROW((void)RenderImage(format, 10.0, NAN, Sample), std::invalid_argument);
  }
}

TEST(CanvasTest, PainterExceptionsPassThrough) {
  const auto fail = [](cairo_t*) { throw std::logic_error("painter failed"); };
  EXPECT_THROW((void)RenderImage(ImageFormat::kSvg, 10.0, 10.0, fail), std::logic_error);
  EXPECT_THROW((void)RenderImage(ImageFormat::kPng, 10.0, 10.0, fail), std::logic_error);
}

TEST(CanvasTest, WriteImageChecksTheFormatBeforeDrawing) {
  bool drew = false;
  const auto paint = [&drew](cairo_t*) { drew = true; };
  EXPECT_THROW(WriteImage(testing::ScratchPath("out.gif"), 10.0, 10.0, paint), std::invalid_argument);
  EXPECT_FALSE(drew);
  const std::string path = testing::ScratchPath("out.png");
  WriteImage(path, 10.0, 10.0, paint);
  EXPECT_TRUE(drew);
  EXPECT_EQ(testing::ReadFile(path).substr(0, kPngSignature.size()), kPngSignature);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace cuvtrack::plot
