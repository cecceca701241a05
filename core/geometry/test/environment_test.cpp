#include "core/geometry/environment.h"

#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "core/geometry/convex_polygon.h"

namespace cuvtrack::geometry {
namespace {

TEST(Environment, NormalisesClockwiseInputAndDropsCollinearVertices) {
  const Environment e({{0, 0}, {0, 10}, {10, 10}, {10, 5}, {10, 0}});
  EXPECT_EQ(e.polygon().size(), 4u);
  EXPECT_GT(SignedArea(e.polygon()), 0.0);
  EXPECT_DOUBLE_EQ(Area(e.polygon()), 100.0);
  EXPECT_NEAR(e.diameter(), std::sqrt(200.0), 1e-12);
}

TEST(Environment, ContainsClosedSet) {
  const Environment e({{0, 0}, {10, 0}, {10, 10}, {0, 10}});
  EXPECT_TRUE(e.Contains({0, 0}));
  EXPECT_TRUE(e.Contains({5, 10}));
  EXPECT_FALSE(e.Contains({5, 10.001}));
}

TEST(Environment, RejectsDegenerateOrNonConvex) {
  EXPECT_THROW(Environment({{0, 0}, {1, 0}}), std::invalid_argument);
  EXPECT_THROW(Environment({{0, 0}, {1, 0}, {2, 0}}), std::invalid_argument);
  EXPECT_THROW(Environment({{0, 0}, {1, 0}, {1, 0}, {0, 1}}), std::invalid_argument);
  EXPECT_THROW(Environment({{0, 0}, {4, 0}, {1, 1}, {0, 4}}), std::invalid_argument);
  EXPECT_THROW(Environment({{0, 0}, {2, 2}, {2, 0}, {0, 2}}), std::invalid_argument);  // bow tie
  EXPECT_THROW(Environment({{0, 0}, {std::numeric_limits<double>::infinity(), 0}, {0, 1}}), std::invalid_argument);
}

}  // namespace
}  // namespace cuvtrack::geometry
