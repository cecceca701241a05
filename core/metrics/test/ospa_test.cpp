#include "core/metrics/ospa.h"

#include <cmath>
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

}  // namespace
}  // namespace cuvtrack::metrics
