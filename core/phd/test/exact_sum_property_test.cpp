// Properties of ExactSum: order independence and correct rounding on adversarial inputs.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "core/phd/exact_sum.h"
#include "testing/bits.h"
#include "testing/shuffled.h"

namespace cuvtrack::phd {
namespace {

// Finite doubles over the whole range, biased to hard cases: any bit pattern, subnormals,
// powers of two near the extremes, values with full mantissas.
rc::Gen<double> AdversarialDouble() {
  const auto any_bits = rc::gen::map(rc::gen::arbitrary<std::uint64_t>(), [](std::uint64_t bits) {
    const double x = std::bit_cast<double>(bits);
    return std::isfinite(x) ? x : 1.0;
  });
  const auto power_of_two = rc::gen::map(
      rc::gen::pair(rc::gen::inRange(-1074, 1024), rc::gen::element(1.0, -1.0)),
      [](const std::pair<int, double>& p) { return std::ldexp(p.second, p.first); });
  const auto subnormal = rc::gen::map(rc::gen::inRange<std::uint64_t>(1, std::uint64_t{1} << 52),
                                      [](std::uint64_t m) { return std::bit_cast<double>(m); });
  const auto ordinary = rc::gen::map(rc::gen::inRange(-1000000, 1000000), [](int k) { return k * 0.001; });
  return rc::gen::oneOf(any_bits, power_of_two, subnormal, ordinary, rc::gen::element(
      std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(), 0.0, -0.0, 1.0));
}

// Values plus the negations of some of them: massive cancellations.
rc::Gen<std::vector<double>> CancellingValues() {
  return rc::gen::map(rc::gen::pair(rc::gen::container<std::vector<double>>(AdversarialDouble()),
                                    rc::gen::container<std::vector<bool>>(rc::gen::arbitrary<bool>())),
                      [](const std::pair<std::vector<double>, std::vector<bool>>& p) {
                        std::vector<double> values = p.first;
                        for (std::size_t k = 0; k < p.first.size() && k < p.second.size(); ++k) {
                          if (p.second[k]) values.push_back(-p.first[k]);
                        }
                        return values;
                      });
}

using test_support::Shuffled;
using test_support::Bits;

// Equal bits, or both NaN.
bool Same(double a, double b) { return Bits(a) == Bits(b) || (std::isnan(a) && std::isnan(b)); }

RC_GTEST_PROP(ExactSumProperty, ResultIsIndependentOfOrderAndGrouping, ()) {
  const std::vector<double> values = *CancellingValues();
  const std::vector<double> shuffled = Shuffled(values);
  const ExactSum reference(values);
  RC_ASSERT(Same(ExactSum(shuffled).Round(), reference.Round()));
  const auto groups = *rc::gen::container<std::vector<int>>(shuffled.size(), rc::gen::inRange(0, 5));
  std::vector<ExactSum> parts(5);
  for (std::size_t k = 0; k < shuffled.size(); ++k) parts[static_cast<std::size_t>(groups[k])].Add(shuffled[k]);
  ExactSum merged;
  for (int k = 4; k >= 0; --k) merged.Add(parts[static_cast<std::size_t>(k)]);
  RC_ASSERT(merged == reference);
  RC_ASSERT(Same(merged.Round(), reference.Round()));
}

RC_GTEST_PROP(ExactSumProperty, TwoTermsRoundLikeIeeeAddition, ()) {
  const double x = *AdversarialDouble();
  const double y = *AdversarialDouble();
  const double ieee = x + y;
  const double exact = ExactTotal(std::vector<double>{x, y});
  // IEEE gives −0 for (−0) + (−0); the exact sum of zeros is +0 by definition.
  const bool ok = ieee == 0.0 ? exact == 0.0 : Same(exact, ieee);
  RC_ASSERT(ok);
}

RC_GTEST_PROP(ExactSumProperty, RecoversTheRoundingErrorOfASum, ()) {
  // x + y − fl(x + y) is exactly representable (TwoSum) unless fl(x + y) overflowed.
  const double x = *AdversarialDouble();
  const double y = *AdversarialDouble();
  const double s = x + y;
  RC_PRE(std::isfinite(s));
  const double bb = s - x;
  const double error = (x - (s - bb)) + (y - bb);
  RC_PRE(std::isfinite(bb) && std::isfinite(error));
  const double exact = ExactTotal(std::vector<double>{y, -s, x});
  const bool ok = error == 0.0 ? exact == 0.0 : Same(exact, error);
  RC_ASSERT(ok);
}

RC_GTEST_PROP(ExactSumProperty, CancelledTermsLeaveTheRest, ()) {
  const std::vector<double> noise = *rc::gen::container<std::vector<double>>(AdversarialDouble());
  const double kept = *AdversarialDouble();
  std::vector<double> values = noise;
  values.push_back(kept);
  for (const double v : noise) values.push_back(-v);
  values = Shuffled(values);
  const double total = ExactTotal(values);
  const bool ok = kept == 0.0 ? total == 0.0 : Same(total, kept);
  RC_ASSERT(ok);
}

}  // namespace
}  // namespace cuvtrack::phd
