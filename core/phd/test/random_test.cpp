// The draws are the project's portability promise: the same seed gives the same numbers with
// every compiler and standard library. These tests pin them to std::mt19937_64's output, whose
// sequence the C++ standard fixes, and pin the order of the draws inside a point.
#include "core/phd/random.h"

#include <cmath>
#include <cstdint>
#include <numbers>

#include <gtest/gtest.h>

namespace cuvtrack::phd {
namespace {

// [rand.predef]: the 10000th output of a default-constructed mt19937_64.
constexpr std::uint64_t kTenThousandthOutput = 9981545732273789042ULL;

TEST(RandomTest, UniformUnitKeepsTheTop53BitsOfOneOutput) {
  std::mt19937_64 rng;
  rng.discard(9999);
  const double expected = static_cast<double>(kTenThousandthOutput >> 11) / 9007199254740992.0;
  EXPECT_EQ(UniformUnit(rng), expected);
}

TEST(RandomTest, UniformRealScalesOneUnitDraw) {
  std::mt19937_64 rng(7);
  std::mt19937_64 copy = rng;
  const double u = UniformUnit(copy);
  EXPECT_EQ(UniformReal(rng, -2.0, 6.0), -2.0 + 8.0 * u);
  EXPECT_EQ(rng, copy);  // exactly one output consumed
}

TEST(RandomTest, UniformInBoxDrawsXBeforeY) {
  const geometry::Vec2 lo(-1.0, 10.0);
  const geometry::Vec2 hi(3.0, 12.0);
  std::mt19937_64 rng(11);
  std::mt19937_64 copy = rng;
  const double x = UniformReal(copy, lo.x(), hi.x());
  const double y = UniformReal(copy, lo.y(), hi.y());
  const geometry::Vec2 p = UniformInBox(rng, lo, hi);
  EXPECT_EQ(p.x(), x);
  EXPECT_EQ(p.y(), y);
  EXPECT_EQ(rng, copy);
}

TEST(RandomTest, StandardNormalUsesTwoDrawsInOrder) {
  std::mt19937_64 rng(3);
  std::mt19937_64 copy = rng;
  const double u1 = 1.0 - UniformUnit(copy);
  const double u2 = UniformUnit(copy);
  EXPECT_EQ(StandardNormal(rng), std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2));
  EXPECT_EQ(rng, copy);
}

}  // namespace
}  // namespace cuvtrack::phd
