#include "harness/network/draws.h"

#include <gtest/gtest.h>

#include <vector>

namespace cuvtrack::network {
namespace {

TEST(DrawsTest, BoundedDrawIsInRangeAndPinned) {
  std::mt19937_64 rng(7);
  std::vector<int> counts(5, 0);
  for (int k = 0; k < 5000; ++k) ++counts[BoundedDraw(rng, 5)];
  for (const int c : counts) EXPECT_GT(c, 800);
  std::mt19937_64 a;  // default seed 5489: the standard fixes every output
  EXPECT_EQ(BoundedDraw(a, 1000), 14514284786278117030ULL % 1000);
  EXPECT_EQ(Mix64(0), 0xe220a8397b1dcdafULL);
}

}  // namespace
}  // namespace cuvtrack::network
