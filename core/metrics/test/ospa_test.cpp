#include "core/metrics/ospa.h"

#include <algorithm>
#include <limits>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace cuvtrack::metrics {
namespace {

using Set = std::vector<Vec2>;

TEST(Ospa, KnownValues) {
  EXPECT_EQ(Ospa(Set{}, Set{}, 10.0, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(Ospa(Set{{0, 0}}, Set{{3, 4}}, 10.0, 1.0), 5.0);
  EXPECT_DOUBLE_EQ(Ospa(Set{{0, 0}}, Set{{30, 40}}, 10.0, 1.0), 10.0);  // cut off
  EXPECT_DOUBLE_EQ(Ospa(Set{}, Set{{1, 1}, {2, 2}}, 10.0, 1.0), 10.0);
  EXPECT_DOUBLE_EQ(Ospa(Set{{0, 0}}, Set{{0, 0}, {100, 0}}, 10.0, 1.0), 5.0);
  EXPECT_DOUBLE_EQ(Ospa(Set{{0, 0}}, Set{{0, 0}, {100, 0}}, 10.0, 2.0), std::sqrt(50.0));
  // The assignment matters: crossing pairs.
  EXPECT_DOUBLE_EQ(Ospa(Set{{0, 0}, {10, 0}}, Set{{9, 0}, {1, 0}}, 10.0, 1.0), 1.0);
}

TEST(Ospa, ComponentsAddUpInThePthPower) {
  const Set x = {{0, 0}, {5, 5}};
  const Set y = {{1, 0}, {5, 7}, {40, 40}};
  const OspaResult r = OspaComponents(x, y, 10.0, 2.0);
  EXPECT_NEAR(r.distance * r.distance, r.localization * r.localization + r.cardinality * r.cardinality, 1e-12);
  EXPECT_NEAR(r.localization, std::sqrt((1.0 + 4.0) / 3.0), 1e-12);
  EXPECT_NEAR(r.cardinality, std::sqrt(100.0 / 3.0), 1e-12);
  const OspaResult swapped = OspaComponents(y, x, 10.0, 2.0);
  EXPECT_EQ(swapped.distance, r.distance);
}

TEST(Ospa, RejectsBadParameters) {
  const Set x = {{0, 0}};
  EXPECT_THROW((void)Ospa(x, x, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW((void)Ospa(x, x, 10.0, 0.5), std::invalid_argument);
  EXPECT_THROW((void)Ospa(x, Set{{std::nan(""), 0}}, 10.0, 1.0), std::invalid_argument);
}

// c^p beyond double range: computed in units of the cutoff, never clamped (issue 14: c = 1e200,
// p = 2 printed 1e200 instead of 1e200 / sqrt(2); p = 1000 was an internal error).
TEST(Ospa, HugeCutoffPowersDoNotOverflow) {
  const Set x = {{0, 0}};
  const Set y = {{3, 4}, {100, 100}};
  EXPECT_DOUBLE_EQ(Ospa(x, y, 1e200, 2.0), 1e200 / std::sqrt(2.0));
  // p = 1000, c = 10: ((5^1000 + 10^1000) / 2)^(1/1000) = 10 (1/2 + (1/2)^1001)^(1/1000).
  EXPECT_NEAR(Ospa(x, y, 10.0, 1000.0), 10.0 * std::pow(0.5, 1.0 / 1000.0), 1e-12);
  EXPECT_DOUBLE_EQ(Ospa(x, Set{{3, 4}}, 10.0, 1000.0), 5.0);
  const OspaResult r = OspaComponents(x, y, 1e300, 1e6);
  EXPECT_DOUBLE_EQ(r.localization, 5.0 * std::pow(0.5, 1e-6));
  EXPECT_DOUBLE_EQ(r.cardinality, 1e300 * std::pow(0.5, 1e-6));
}

// Terms far below the largest distance underflow when raised to a large p; the scale is
// refined, so the matched part is still right (here 10^-400 of the largest distance).
TEST(Ospa, LargeOrdersKeepSmallMatchedDistances) {
  const Set x = {{0, 0}, {1000, 0}};
  const Set y = {{0.5, 0}, {1000.25, 0}};
  const OspaResult r = OspaComponents(x, y, 1e6, 1000.0);
  EXPECT_NEAR(r.distance, std::pow((std::pow(0.5, 1000.0) + std::pow(0.25, 1000.0)) / 2.0, 1e-3), 1e-12);
  EXPECT_GT(r.distance, 0.49);
}

// Brute force over every assignment, each sum scaled by its own largest term (so no power
// over- or underflows): ((1/n) min_π (Σ d_c^p + c^p (n − m)))^{1/p} for |X| ≤ |Y| ≤ 5.
double BruteForceOspa(Set x, Set y, double c, double p) {
  if (x.size() > y.size()) std::swap(x, y);
  const std::size_t m = x.size();
  const std::size_t n = y.size();
  if (n == 0) return 0.0;
  std::vector<int> columns(n);
  std::iota(columns.begin(), columns.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    std::vector<double> terms(n - m, c);
    for (std::size_t i = 0; i < m; ++i) terms.push_back(std::min(c, (x[i] - y[static_cast<std::size_t>(columns[i])]).norm()));
    const double top = *std::max_element(terms.begin(), terms.end());
    double sum = 0.0;
    for (const double t : terms) sum += top > 0.0 ? std::pow(t / top, p) : 0.0;
    best = std::min(best, top * std::pow(sum / static_cast<double>(n), 1.0 / p));
  } while (std::next_permutation(columns.begin(), columns.end()));
  return std::min(c, best);
}

TEST(Ospa, MatchesBruteForceForExtremeCutoffsAndOrders) {
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> coordinate(0.0, 1.0);
  for (const double spread : {1e-3, 1.0, 1e6}) {
    for (const double c : {0.5, 10.0, 1e200}) {
      for (const double p : {1.0, 2.0, 50.0, 1000.0}) {
        for (int trial = 0; trial < 3; ++trial) {
          Set x(static_cast<std::size_t>(trial + 1));
          Set y(4);
          for (Vec2& v : x) v = spread * Vec2(coordinate(rng), coordinate(rng));
          for (Vec2& v : y) v = spread * Vec2(coordinate(rng), coordinate(rng));
          const double expected = BruteForceOspa(x, y, c, p);
          EXPECT_NEAR(Ospa(x, y, c, p), expected, 1e-9 * expected) << "spread " << spread << " c " << c << " p " << p;
        }
      }
    }
  }
}

}  // namespace
}  // namespace cuvtrack::metrics
