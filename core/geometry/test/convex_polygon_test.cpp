#include "core/geometry/convex_polygon.h"

#include <cmath>

#include <limits>

#include <gtest/gtest.h>

namespace cuvtrack::geometry {
namespace {

const Polygon kUnitSquare = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};

TEST(ConvexPolygon, AreaAndCentroid) {
  EXPECT_DOUBLE_EQ(SignedArea(kUnitSquare), 1.0);
  EXPECT_TRUE(Centroid(kUnitSquare).isApprox(Vec2(0.5, 0.5)));
  const Polygon far = {{1e6, 1e6}, {1e6 + 1, 1e6}, {1e6, 1e6 + 3}};
  EXPECT_NEAR(Centroid(far).x(), 1e6 + 1.0 / 3.0, 1e-9);
  EXPECT_NEAR(Centroid(far).y(), 1e6 + 1.0, 1e-9);
}

TEST(ConvexPolygon, HullDropsInteriorAndCollinearPoints) {
  const Polygon hull = ConvexHull({{0, 0}, {2, 0}, {1, 0}, {2, 2}, {0, 2}, {1, 1}, {0, 1}});
  ASSERT_EQ(hull.size(), 4u);
  EXPECT_TRUE(IsConvexCcw(hull));
  EXPECT_DOUBLE_EQ(Area(hull), 4.0);
}

TEST(ConvexPolygon, ClipAndIntersect) {
  const Polygon half = ClipByHalfPlane(kUnitSquare, Vec2(1, 0), 0.25);
  EXPECT_DOUBLE_EQ(Area(half), 0.25);
  const Polygon shifted = {{0.5, 0.5}, {1.5, 0.5}, {1.5, 1.5}, {0.5, 1.5}};
  EXPECT_DOUBLE_EQ(Area(Intersect(kUnitSquare, shifted)), 0.25);
  EXPECT_TRUE(Intersects(kUnitSquare, shifted));
  const Polygon apart = {{2, 0}, {3, 0}, {3, 1}, {2, 1}};
  EXPECT_FALSE(Intersects(kUnitSquare, apart));
  EXPECT_TRUE(Intersects(kUnitSquare, apart, 1.0));
  EXPECT_DOUBLE_EQ(Distance(kUnitSquare, apart), 1.0);
  const Polygon touching = {{1, 0}, {2, 0}, {2, 1}, {1, 1}};
  EXPECT_TRUE(Intersects(kUnitSquare, touching));
  EXPECT_TRUE(Intersect(kUnitSquare, apart).empty());
}

TEST(ConvexPolygon, ClosestPoint) {
  EXPECT_TRUE(ClosestPoint(kUnitSquare, Vec2(0.3, 0.4)).isApprox(Vec2(0.3, 0.4)));
  EXPECT_TRUE(ClosestPoint(kUnitSquare, Vec2(2, 0.5)).isApprox(Vec2(1, 0.5)));
  EXPECT_TRUE(ClosestPoint(kUnitSquare, Vec2(-1, -1)).isApprox(Vec2(0, 0)));
}

TEST(ConvexPolygon, ErodeMovesEveryEdgeInward) {
  const Polygon eroded = Erode(kUnitSquare, 0.1);
  EXPECT_NEAR(Area(eroded), 0.64, 1e-12);
  EXPECT_TRUE(Erode(kUnitSquare, 0.5).empty());
  EXPECT_TRUE(Erode(kUnitSquare, 0.6).empty());
  const Polygon triangle = {{0, 0}, {4, 0}, {0, 3}};  // inradius 1
  EXPECT_TRUE(Erode(triangle, 1.0 + 1e-9).empty());
  EXPECT_FALSE(Erode(triangle, 0.9).empty());
}

TEST(ConvexPolygon, DilateContainsOriginalWithMargin) {
  const Polygon grown = DilateBySquare(kUnitSquare, 0.01);
  EXPECT_TRUE(Contains(grown, Vec2(1.005, 0.5)));
  EXPECT_TRUE(Contains(grown, Vec2(-0.0099, -0.0099)));
  EXPECT_FALSE(Contains(grown, Vec2(1.02, 0.5)));
}

TEST(ConvexPolygon, WeightedCentroids) {
  const std::vector<Vec2> points = {{0.25, 0.25}, {0.75, 0.75}, {5, 5}};
  const std::vector<double> weights = {1.0, 3.0, 100.0};
  const auto c = WeightedCentroid(kUnitSquare, points, weights);
  ASSERT_TRUE(c.has_value());
  EXPECT_TRUE(c->isApprox(Vec2(0.625, 0.625)));
  EXPECT_FALSE(WeightedCentroid(kUnitSquare, std::vector<Vec2>{{5, 5}}, std::vector<double>{1.0}).has_value());
  // Density φ(x) = x: centroid x̄ = ∫x²/∫x = (1/3)/(1/2) = 2/3, exact for the degree-5 rule.
  const auto d = WeightedCentroid(kUnitSquare, [](const Vec2& x) { return x.x(); });
  ASSERT_TRUE(d.has_value());
  EXPECT_NEAR(d->x(), 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(d->y(), 0.5, 1e-12);
  EXPECT_FALSE(WeightedCentroid(kUnitSquare, [](const Vec2&) { return 0.0; }).has_value());
}

TEST(ConvexPolygon, DirectedHausdorff) {
  const Polygon big = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  EXPECT_DOUBLE_EQ(DirectedHausdorff(kUnitSquare, big), 0.0);
  EXPECT_DOUBLE_EQ(DirectedHausdorff(big, kUnitSquare), std::sqrt(2.0));
}

}  // namespace
}  // namespace cuvtrack::geometry

namespace cuvtrack::geometry {
namespace {

TEST(DeepestPoint, IsTheIncentreOfATriangleAndTheCentreOfARectangle) {
  // 3-4-5 right triangle: inradius (3 + 4 − 5) / 2 = 1, incentre (1, 1).
  const DeepestPointResult t = DeepestPoint({Vec2(0, 0), Vec2(4, 0), Vec2(0, 3)});
  EXPECT_NEAR(t.depth, 1.0, 1e-8);
  EXPECT_NEAR((t.point - Vec2(1, 1)).norm(), 0.0, 1e-6);
  // A 6 × 2 rectangle: depth 1, any point of the middle segment; the centroid is its middle.
  const DeepestPointResult r = DeepestPoint({Vec2(0, 0), Vec2(6, 0), Vec2(6, 2), Vec2(0, 2)});
  EXPECT_NEAR(r.depth, 1.0, 1e-8);
  EXPECT_NEAR((r.point - Vec2(3, 1)).norm(), 0.0, 1e-6);
  EXPECT_EQ(DeepestPoint({}).depth, 0.0);
}

TEST(Depth, IsTheDistanceToTheNearestEdgeLinePositiveInside) {
  const Polygon rectangle = {Vec2(0, 0), Vec2(6, 0), Vec2(6, 2), Vec2(0, 2)};
  EXPECT_DOUBLE_EQ(Depth(rectangle, Vec2(1, 0.5)), 0.5);
  EXPECT_DOUBLE_EQ(Depth(rectangle, Vec2(3, 1)), 1.0);
  EXPECT_DOUBLE_EQ(Depth(rectangle, Vec2(3, -0.25)), -0.25);
  EXPECT_EQ(Depth({Vec2(0, 0), Vec2(1, 0)}, Vec2(0, 0)), -std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace cuvtrack::geometry
