#include "core/geometry/car.h"

#include <stdexcept>

#include <gtest/gtest.h>

#include "core/geometry/convex_polygon.h"

namespace cuvtrack::geometry {
namespace {

const Polygon kCell = {{0, 0}, {4, 0}, {4, 2}, {0, 2}};

TEST(Car, ErodesEveryEdgeIncludingWalls) {
  const auto car = ComputeCar(kCell, 0.3, 0.2);
  ASSERT_TRUE(car.has_value());
  EXPECT_NEAR(Area(*car), 3.0 * 1.0, 1e-12);
  for (const Vec2& v : *car) {
    EXPECT_GE(v.x(), 0.5 - 1e-12);
    EXPECT_LE(v.y(), 1.5 + 1e-12);
  }
}

TEST(Car, EmptyOrZeroAreaIsAResult) {
  EXPECT_FALSE(ComputeCar(kCell, 0.6, 0.4).has_value());  // exactly a segment
  EXPECT_FALSE(ComputeCar(kCell, 2.0, 0.0).has_value());
}

TEST(Car, RejectsNegativeDistances) {
  EXPECT_THROW((void)ComputeCar(kCell, -0.1, 0.0), std::invalid_argument);
  EXPECT_THROW((void)ComputeCar(kCell, 0.1, -0.1), std::invalid_argument);
}

}  // namespace
}  // namespace cuvtrack::geometry
