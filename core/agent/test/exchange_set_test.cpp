#include "core/agent/exchange_set.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "core/geometry/convex_polygon.h"

namespace cuvtrack::agent {
namespace {

using geometry::Polygon;
using geometry::Vec2;

Polygon Square(double x0, double y0, double side) {
  return {Vec2(x0, y0), Vec2(x0 + side, y0), Vec2(x0 + side, y0 + side), Vec2(x0, y0 + side)};
}

TEST(ExchangeSetTest, DiscPolygonContainsTheDisc) {
  const Polygon disc = DiscPolygon(Vec2(1, 2), 0.5, 12);
  ASSERT_EQ(disc.size(), 12u);
  EXPECT_TRUE(geometry::IsConvexCcw(disc));
  for (int k = 0; k < 360; ++k) {
    const double a = k * 3.14159265358979 / 180.0;
    EXPECT_TRUE(geometry::Contains(disc, Vec2(1 + 0.5 * std::cos(a), 2 + 0.5 * std::sin(a)), 1e-12));
  }
  EXPECT_THROW((void)DiscPolygon(Vec2(0, 0), -1.0), std::invalid_argument);
  EXPECT_THROW((void)DiscPolygon(Vec2(0, 0), 1.0, 2), std::invalid_argument);
}

// ExpandPolygon keeps only the offsets in each vertex's widened normal cone; the hull must be
// the hull of every disc point, bit for bit.
TEST(ExchangeSetTest, ExpandPolygonEqualsTheHullOfEveryDiscPoint) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> coordinate(-20.0, 20.0);
  std::uniform_real_distribution<double> distance(0.01, 3.0);
  for (int trial = 0; trial < 500; ++trial) {
    std::vector<Vec2> points;
    const int count = 3 + trial % 12;
    for (int k = 0; k < count; ++k) {
      const double x = coordinate(rng);
      points.emplace_back(x, coordinate(rng));
    }
    const Polygon polygon = geometry::ConvexHull(points);
    if (polygon.size() < 3) continue;
    const double d = distance(rng);
    for (const int sides : {16, 24, 5}) {
      std::vector<Vec2> all;
      for (const Vec2& v : polygon) {
        for (const Vec2& p : DiscPolygon(v, d, sides)) all.push_back(p);
      }
      const Polygon expected = geometry::ConvexHull(all);
      const Polygon got = ExpandPolygon(polygon, d, sides);
      ASSERT_EQ(got.size(), expected.size()) << "trial " << trial << ", sides " << sides;
      for (std::size_t k = 0; k < got.size(); ++k) {
        ASSERT_EQ(got[k].x(), expected[k].x());
        ASSERT_EQ(got[k].y(), expected[k].y());
      }
    }
  }
}

TEST(ExchangeSetTest, ExpandPolygonContainsTheMinkowskiSum) {
  const Polygon square = Square(0, 0, 1);
  const Polygon grown = ExpandPolygon(square, 0.25);
  EXPECT_TRUE(geometry::IsConvexCcw(grown));
  EXPECT_TRUE(geometry::Contains(grown, Vec2(-0.25, 0.5), 1e-12));
  EXPECT_TRUE(geometry::Contains(grown, Vec2(1 + 0.25 / std::sqrt(2.0), 1 + 0.25 / std::sqrt(2.0)), 1e-12));
  EXPECT_FALSE(geometry::Contains(grown, Vec2(-0.3, 0.5)));
  EXPECT_EQ(ExpandPolygon(square, 0.0).size(), 4u);
}

}  // namespace
}  // namespace cuvtrack::agent
