#include "core/phd/exact_sum.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "testing/bits.h"

namespace cuvtrack::phd {
namespace {

constexpr double kMax = std::numeric_limits<double>::max();
constexpr double kTiny = std::numeric_limits<double>::denorm_min();
constexpr double kInf = std::numeric_limits<double>::infinity();

using test_support::Bits;

// Every permutation of `values` rounds to the same bits, equal to `expected`.
void ExpectAllOrders(std::vector<double> values, double expected) {
  std::sort(values.begin(), values.end());
  do {
    EXPECT_EQ(Bits(ExactTotal(values)), Bits(expected));
  } while (std::next_permutation(values.begin(), values.end()));
}

TEST(ExactSum, EmptyAndZeroSums) {
  EXPECT_EQ(Bits(ExactSum().Round()), Bits(0.0));
  EXPECT_EQ(ExactSum().Sign(), 0);
  EXPECT_EQ(Bits(ExactTotal(std::vector<double>{-0.0, 0.0, -0.0})), Bits(0.0));
}

TEST(ExactSum, HugeCancellationsKeepTinyTerms) {
  ExpectAllOrders({1e308, 1e308, -1e308, -1e308, 1e-308}, 1e-308);
  ExpectAllOrders({1.0, 1e100, 1.0, -1e100}, 2.0);
  ExpectAllOrders({kMax, -kMax, kTiny, kTiny, -kTiny}, kTiny);
  // 3 + 2⁻¹⁰⁰⁰ rounds to 3, whatever order cancels the 2¹⁰⁰⁰ terms.
  ExpectAllOrders({std::ldexp(1.0, 1000), 3.0, -std::ldexp(1.0, 1000), std::ldexp(1.0, -1000)}, 3.0);
  // Sums whose exact value is a tie only by the tiny term: 1 + 2⁻⁵³ + 2⁻¹⁰⁷⁴ rounds up.
  ExpectAllOrders({1.0, std::ldexp(1.0, -53), kTiny, 1e300, -1e300}, std::nextafter(1.0, 2.0));
}

TEST(ExactSum, IntermediateOverflowIsHarmless) {
  // Naive left-to-right: max + max = ∞; the exact sum is max.
  EXPECT_EQ(ExactTotal(std::vector<double>{kMax, kMax, -kMax}), kMax);
  EXPECT_EQ(ExactTotal(std::vector<double>{kMax, kMax}), kInf);
  EXPECT_EQ(ExactTotal(std::vector<double>{-kMax, -kMax}), -kInf);
}

TEST(ExactSum, RoundsOnceToNearestTiesToEven) {
  const double half_ulp = std::ldexp(1.0, -53);
  EXPECT_EQ(ExactTotal(std::vector<double>{1.0, half_ulp}), 1.0);  // tie → even
  EXPECT_EQ(ExactTotal(std::vector<double>{1.0, half_ulp, std::ldexp(1.0, -200)}), 1.0 + 2 * half_ulp);  // sticky
  EXPECT_EQ(ExactTotal(std::vector<double>{1.0 + 2 * half_ulp, half_ulp}), 1.0 + 4 * half_ulp);  // tie → even (up)
  EXPECT_EQ(ExactTotal(std::vector<double>{-1.0, -half_ulp, -std::ldexp(1.0, -200)}), -(1.0 + 2 * half_ulp));
  // Ten copies of fl(0.1) sum exactly to 1 + 5.55e-17, which rounds to 1; naive gives 1 − 2⁻⁵³·2.
  EXPECT_EQ(ExactTotal(std::vector<double>(10, 0.1)), 1.0);
}

TEST(ExactSum, SubnormalsAreExact) {
  std::vector<double> values(1000, kTiny);
  EXPECT_EQ(ExactTotal(values), 1000 * kTiny);
  values.push_back(-std::numeric_limits<double>::min());
  EXPECT_EQ(ExactTotal(values), 1000 * kTiny - std::numeric_limits<double>::min());
}

TEST(ExactSum, SignIsExact) {
  ExactSum s;
  s.Add(1e300);
  s.Add(kTiny);
  s.Add(-1e300);
  EXPECT_EQ(s.Sign(), 1);
  s.Add(-2 * kTiny);
  EXPECT_EQ(s.Sign(), -1);
  s.Add(kTiny);
  EXPECT_EQ(s.Sign(), 0);
}

TEST(ExactSum, NonFiniteAddends) {
  EXPECT_EQ(ExactTotal(std::vector<double>{1.0, kInf}), kInf);
  EXPECT_EQ(ExactTotal(std::vector<double>{1.0, -kInf}), -kInf);
  EXPECT_TRUE(std::isnan(ExactTotal(std::vector<double>{kInf, -kInf})));
  EXPECT_TRUE(std::isnan(ExactTotal(std::vector<double>{1.0, std::nan("")})));
}

TEST(ExactSum, PartialSumsMergeToTheSameBits) {
  std::mt19937_64 rng(7);
  std::vector<double> values;
  for (int k = 0; k < 3000; ++k) {
    const double mantissa = static_cast<double>(rng() >> 11) / 9007199254740992.0 - 0.5;
    values.push_back(std::ldexp(mantissa, static_cast<int>(rng() % 2000) - 1000));
    values.push_back(-values.back() * 0.999999);
  }
  const ExactSum whole(values);
  for (int trial = 0; trial < 20; ++trial) {
    std::shuffle(values.begin(), values.end(), rng);
    std::vector<ExactSum> parts(1 + rng() % 7);
    for (const double v : values) parts[rng() % parts.size()].Add(v);
    ExactSum merged;
    for (const ExactSum& part : parts) merged.Add(part);
    EXPECT_TRUE(merged == whole);
    EXPECT_EQ(Bits(merged.Round()), Bits(whole.Round()));
  }
}

TEST(ExactSum, CanonicalRoundTrip) {
  ExactSum s(std::vector<double>{3.5, -1e-300, 1e200});
  const ExactSum restored(s.ToCanonical());
  EXPECT_TRUE(restored == s);
  EXPECT_EQ(Bits(restored.Round()), Bits(s.Round()));
  ExactSum::Canonical bad;
  bad.limbs[0] = -1;
  EXPECT_THROW(ExactSum{bad}, std::invalid_argument);
}

TEST(ExactSum, ManyAddendsPropagateCarries) {
  // More than 2²⁹ additions of a full-mantissa value force the automatic carry propagation.
  const double x = std::nextafter(2.0, 0.0);  // 2 − 2⁻⁵², all mantissa bits set
  const std::int64_t n = (std::int64_t{1} << 29) + 3;
  ExactSum s;
  for (std::int64_t k = 0; k < n; ++k) s.Add(x);
  // The exact sum is n · x; the double product fl(n · x) is that value rounded once.
  EXPECT_EQ(s.Round(), static_cast<double>(n) * x);
}

}  // namespace
}  // namespace cuvtrack::phd
