#include "core/oracle/team_geometry.h"

#include <stdexcept>

#include <gtest/gtest.h>

namespace cuvtrack::oracle {
namespace {

using geometry::Polygon;
using geometry::Vec2;

Polygon Square(double x0, double y0, double side) {
  return {Vec2(x0, y0), Vec2(x0 + side, y0), Vec2(x0 + side, y0 + side), Vec2(x0, y0 + side)};
}

TEST(ExchangeSetTest, BruteForceListsCellsMeetingTheRegion) {
  const std::vector<int> ids = {5, 1, 3};
  const std::vector<Polygon> cells = {Square(0, 0, 1), Square(3, 0, 1), Square(1, 0, 1)};  // 5 and 3 touch
  EXPECT_EQ(BruteForceExchangeSet(ids, cells, Square(0.5, 0.5, 0.2)), (std::vector<std::int32_t>{5}));
  EXPECT_EQ(BruteForceExchangeSet(ids, cells, Square(0.9, 0.2, 0.2)), (std::vector<std::int32_t>{3, 5}));
  EXPECT_EQ(BruteForceExchangeSet(ids, cells, Square(0.5, 0.5, 3.0)), (std::vector<std::int32_t>{1, 3, 5}));
  EXPECT_TRUE(BruteForceExchangeSet(ids, cells, Polygon{}).empty());
  EXPECT_THROW((void)BruteForceExchangeSet(std::vector<int>{1}, cells, Square(0, 0, 1)), std::invalid_argument);
}

}  // namespace
}  // namespace cuvtrack::oracle
