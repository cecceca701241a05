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

// A 1e300-wide square has an area beyond double range; it used to be called "zero area". At
// 1e40 the area is fine but the cells were wrong (issue 29): refused as well.
TEST(Environment, TooLargeIsNamedAsSuch) {
  for (const double side : {1e300, 1e40, 1e30}) {
    try {
      const Environment e({{0, 0}, {side, 0}, {side, side}, {0, side}});
      FAIL() << "accepted " << side;
    } catch (const std::invalid_argument& e) {
      EXPECT_STREQ(e.what(), "is too large: its diameter must be at most 1e30");
    }
  }
  const Environment big({{0, 0}, {7e29, 0}, {7e29, 7e29}, {0, 7e29}});
  EXPECT_EQ(big.polygon().size(), 4u);
}

// Below 1e-30 the cells were wrong long before the area underflowed ("zero area" near 1e-150).
TEST(Environment, TooSmallIsNamedAsSuch) {
  for (const double side : {1e-200, 1e-50, 7e-31}) {
    try {
      const Environment e({{0, 0}, {side, 0}, {side, side}, {0, side}});
      FAIL() << "accepted " << side;
    } catch (const std::invalid_argument& e) {
      EXPECT_STREQ(e.what(), "is too small: its diameter must be at least 1e-30");
    }
  }
  const Environment tiny({{0, 0}, {1e-30, 0}, {1e-30, 1e-30}, {0, 1e-30}});
  EXPECT_EQ(tiny.polygon().size(), 4u);
}

}  // namespace
}  // namespace cuvtrack::geometry
