#include "harness/network/draws.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>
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

// BoundedDraw as first written, two divisions a draw; `rejected` counts the redraws.
std::uint64_t TwoDivisionDraw(std::mt19937_64& rng, std::uint64_t bound, int* rejected) {
  const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % bound;
  std::uint64_t x = rng();
  while (x >= limit) {
    ++*rejected;
    x = rng();
  }
  return x % bound;
}

TEST(DrawsTest, BoundedDrawDrawsAsTheTwoDivisionForm) {
  constexpr std::uint64_t kMax = std::numeric_limits<std::uint64_t>::max();
  // Small bounds, powers of two (whose top block is whole and still rejected) and bounds just
  // above 2^63 and 2^64 / 3 · 2, where nearly half or a third of all draws are rejected.
  std::vector<std::uint64_t> bounds = {1, 2, 3, 5, 10, 1000, kMax / 3, kMax - 1, kMax};
  for (int e = 1; e < 64; e += 6) {
    bounds.push_back(std::uint64_t{1} << e);
    bounds.push_back((std::uint64_t{1} << e) + 1);
  }
  for (std::uint64_t offset = 1; offset < 6; ++offset) {
    bounds.push_back((std::uint64_t{1} << 63) + offset);
    bounds.push_back(kMax / 3 * 2 + offset);
  }
  int rejected = 0;
  for (const std::uint64_t bound : bounds) {
    std::mt19937_64 a(bound);
    std::mt19937_64 b(bound);
    for (int k = 0; k < 200; ++k) ASSERT_EQ(BoundedDraw(a, bound), TwoDivisionDraw(b, bound, &rejected)) << "bound " << bound;
    EXPECT_EQ(a(), b()) << "both drew as many numbers, bound " << bound;
  }
  EXPECT_GT(rejected, 1000);  // the rejection was exercised, not only the common case
}

TEST(DrawsTest, LazyTwisterDrawsAsStdMt19937_64) {
  // The seeds of random schedules (Mix64 of the schedule index) and edge seeds; 700 draws
  // cross two twists of the 312-word state, where the word-by-word twist wraps around.
  std::vector<std::uint64_t> seeds = {0, 1, 5489, std::numeric_limits<std::uint64_t>::max()};
  for (std::uint64_t k = 0; k < 2000; ++k) seeds.push_back(Mix64(k));
  for (const std::uint64_t seed : seeds) {
    std::mt19937_64 expected(seed);
    Mt19937Lazy lazy(seed);
    for (int k = 0; k < 700; ++k) ASSERT_EQ(lazy(), expected()) << "seed " << seed << ", draw " << k;
  }
  std::mt19937_64 expected(Mix64(7));
  Mt19937Lazy lazy(Mix64(7));
  for (int k = 0; k < 100'000; ++k) ASSERT_EQ(lazy(), expected()) << "draw " << k;
  Mt19937Lazy a(11);
  std::mt19937_64 b(11);
  for (const std::uint64_t bound : std::vector<std::uint64_t>{1, 7, 1000, std::numeric_limits<std::uint64_t>::max()}) {
    for (int k = 0; k < 500; ++k) ASSERT_EQ(BoundedDraw(a, bound), BoundedDraw(b, bound)) << "bound " << bound;
  }
}

}  // namespace
}  // namespace cuvtrack::network
