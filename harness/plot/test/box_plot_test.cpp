#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "harness/plot/plots.h"
#include "harness/plot/test/plot_test_util.h"

namespace cuvtrack::plot {
namespace {

using testing::Count;
using testing::InvalidArgumentMessage;
using testing::Rendered;

// Fig. 9 in small: OSP and DIP percentages at two σ values.
BoxPlot Sample() {
  return BoxPlot{.title = "30 robots, CAR",
                 .x_label = "σ (m)",
                 .y_label = "percentage",
                 .groups = {{"0.1", {{"OSP", {92, 95, 97, 91, 99, 60}}, {"DIP", {3, 4, 2, 5, 4, 3}}}},
                            {"0.3", {{"OSP", {80, 85, 83, 88, 86, 84}}, {"DIP", {10, 12, 9, 30, 11, 10}}}}}};
}

// Every field of `actual` against `expected`, the quantiles to rounding.
void ExpectSummary(const BoxSummary& actual, const BoxSummary& expected) {
  EXPECT_DOUBLE_EQ(actual.min, expected.min);
  EXPECT_DOUBLE_EQ(actual.q1, expected.q1);
  EXPECT_DOUBLE_EQ(actual.median, expected.median);
  EXPECT_DOUBLE_EQ(actual.q3, expected.q3);
  EXPECT_DOUBLE_EQ(actual.max, expected.max);
  EXPECT_EQ(actual.whisker_low, expected.whisker_low);
  EXPECT_EQ(actual.whisker_high, expected.whisker_high);
  EXPECT_EQ(actual.outliers, expected.outliers);
}

TEST(SummarizeTest, QuartilesInterpolateLinearly) {
  // h = 3p: q1 at h = 0.75, median at 1.5, q3 at 2.25.
  ExpectSummary(Summarize({4, 1, 3, 2}), {.min = 1, .q1 = 1.75, .median = 2.5, .q3 = 3.25, .max = 4,
                                          .whisker_low = 1, .whisker_high = 4, .outliers = {}});
}

TEST(SummarizeTest, MatchesRsDefaultQuantiles) {
  // R: quantile(c(41, 7, 39, 15, 40, 36)) gives 7, 20.25, 37.5, 39.75, 41. The fences at
  // 20.25 - 29.25 and 39.75 + 29.25 hold every value.
  ExpectSummary(Summarize({41, 7, 39, 15, 40, 36}), {.min = 7, .q1 = 20.25, .median = 37.5, .q3 = 39.75, .max = 41,
                                                     .whisker_low = 7, .whisker_high = 41, .outliers = {}});
}

TEST(SummarizeTest, WhiskersStopAtTheLastValueWithinOneAndAHalfIqr) {
  // Sorted: -50, 1, ..., 9, 100; q1 = 2.5, median = 5, q3 = 7.5, fences at -5 and 15.
  ExpectSummary(Summarize({100, 1, 2, 3, 4, 5, 6, 7, 8, 9, -50}),
                {.min = -50, .q1 = 2.5, .median = 5, .q3 = 7.5, .max = 100, .whisker_low = 1, .whisker_high = 9,
                 .outliers = {-50, 100}});
}

TEST(SummarizeTest, OneValueIsItsOwnSummary) {
  const BoxSummary s = Summarize({3.5});
  for (const double v : {s.min, s.q1, s.median, s.q3, s.max, s.whisker_low, s.whisker_high}) EXPECT_EQ(v, 3.5);
  EXPECT_TRUE(s.outliers.empty());
}

TEST(SummarizeTest, RejectsEmptyAndNonFiniteSamples) {
  EXPECT_THROW((void)Summarize({}), std::invalid_argument);
  EXPECT_NE(InvalidArgumentMessage([] { (void)Summarize({1.0, NAN}); }).find("values[1]"), std::string::npos);
  EXPECT_THROW((void)Summarize({INFINITY}), std::invalid_argument);
}

TEST(BoxPlotTest, IsDeterministicInBothFormats) {
  testing::ExpectDeterministicInBothFormats([](const std::string& path) { WriteBoxPlot(path, Sample()); },
                                            "30 robots, CAR");
}

TEST(BoxPlotTest, DrawsABoxPerNonEmptySeriesAndADotPerOutlier) {
  BoxPlot plot = Sample();
  const std::string full = Rendered("full.svg", [&](const std::string& path) { WriteBoxPlot(path, plot); });
  plot.groups[1].series[1].values.clear();  // an empty series draws nothing, and does not throw
  const std::string emptied = Rendered("emptied.svg", [&](const std::string& path) { WriteBoxPlot(path, plot); });
  // Whiskers (2), caps (2), box (1 or 2), median (1) and the outlier 30 (1).
  const std::size_t removed = Count(full, "<path") - Count(emptied, "<path");
  EXPECT_GE(removed, 7u);
  EXPECT_LE(removed, 8u);
}

TEST(BoxPlotTest, LabelsAreDrawn) {
  BoxPlot plot = Sample();
  const std::string labelled = Rendered("labelled.svg", [&](const std::string& path) { WriteBoxPlot(path, plot); });
  plot.title.clear();
  plot.x_label.clear();
  plot.y_label.clear();
  const std::string bare = Rendered("bare.svg", [&](const std::string& path) { WriteBoxPlot(path, plot); });
  EXPECT_EQ(bare.find("<title>"), std::string::npos);
  // One glyph per character (spaces too) of "30 robots, CAR", "σ (m)" and "percentage".
  EXPECT_EQ(Count(labelled, "<use xlink:href=\"#glyph") - Count(bare, "<use xlink:href=\"#glyph"), 14u + 5u + 10u);
}

TEST(BoxPlotTest, AnEmptyPlotIsStillAFigure) {
  const std::string svg = Rendered("empty.svg", [](const std::string& path) { WriteBoxPlot(path, BoxPlot{}); });
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
}

TEST(BoxPlotTest, NamesTheNonFiniteValue) {
  BoxPlot plot = Sample();
  plot.groups[1].series[0].values[2] = NAN;
  const std::string message =
      InvalidArgumentMessage([&] { WriteBoxPlot(testing::ScratchPath("nan.svg"), plot); });
  EXPECT_NE(message.find("groups[1].series[0].values[2]"), std::string::npos) << message;
}

TEST(BoxPlotTest, RejectsUnknownFormatsAndReportsWriteFailures) {
  testing::ExpectFileErrors([](const std::string& path) { WriteBoxPlot(path, Sample()); });
}

}  // namespace
}  // namespace cuvtrack::plot
