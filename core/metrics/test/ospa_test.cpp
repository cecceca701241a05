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

}  // namespace
}  // namespace cuvtrack::metrics
