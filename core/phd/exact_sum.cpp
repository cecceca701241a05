#include "core/phd/exact_sum.h"

#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cuvtrack::phd {
namespace {

constexpr std::int64_t kLimbMask = (std::int64_t{1} << ExactSum::kLimbBits) - 1;
constexpr int kMantissaBits = 53;
constexpr int kLowestExponent = -1074;

using Limbs = std::array<std::int64_t, ExactSum::kLimbs>;

// Propagates carries: limbs 0 … n−2 into [0, 2³²), the top limb absorbs the rest (signed).
void PropagateCarries(Limbs& limbs) {
  for (int i = 0; i + 1 < ExactSum::kLimbs; ++i) {
    const std::int64_t carry = limbs[i] >> ExactSum::kLimbBits;  // floor division (C++20)
    limbs[i] &= kLimbMask;
    limbs[i + 1] += carry;
  }
}

// Bit `position` of the non-negative normalized magnitude.
bool Bit(const Limbs& limbs, int position) {
  return ((limbs[position / ExactSum::kLimbBits] >> (position % ExactSum::kLimbBits)) & 1) != 0;
}

// True when any bit below `position` is set.
bool AnyBitBelow(const Limbs& limbs, int position) {
  if (position <= 0) return false;
  const int limb = position / ExactSum::kLimbBits;
  for (int i = 0; i < limb; ++i) {
    if (limbs[i] != 0) return true;
  }
  const int bits = position % ExactSum::kLimbBits;
  return bits > 0 && (limbs[limb] & ((std::int64_t{1} << bits) - 1)) != 0;
}

// Bits [low, low + 53) of the magnitude as an integer: the three limbs they lie in (limbs of a
// normalized magnitude are in [0, 2³²)), shifted down and masked, in place of 53 single bits.
// Precondition: low ≥ 0 and low + 53 ≤ 32 · kLimbs.
std::uint64_t Mantissa(const Limbs& limbs, int low) {
  const int limb = low / ExactSum::kLimbBits;
  const int shift = low % ExactSum::kLimbBits;
  const auto word = [&](int i) { return i < ExactSum::kLimbs ? static_cast<std::uint64_t>(limbs[i]) : std::uint64_t{0}; };
  const std::uint64_t below = word(limb) | (word(limb + 1) << ExactSum::kLimbBits);  // bits [32 limb, 32 limb + 64)
  const std::uint64_t above = word(limb + 2);
  const std::uint64_t bits = (below >> shift) | (shift == 0 ? 0 : above << (64 - shift));
  return bits & ((std::uint64_t{1} << kMantissaBits) - 1);
}

// Rounds a non-negative normalized magnitude to the nearest double, ties to even.
double RoundMagnitude(const Limbs& limbs) {
  if (limbs[ExactSum::kLimbs - 1] != 0) return std::numeric_limits<double>::infinity();
  int top_limb = ExactSum::kLimbs - 2;
  while (top_limb >= 0 && limbs[top_limb] == 0) --top_limb;
  if (top_limb < 0) return 0.0;
  const auto top_word = static_cast<std::uint32_t>(limbs[top_limb]);
  const int top_bit = top_limb * ExactSum::kLimbBits + (31 - std::countl_zero(top_word));
  if (top_bit < kMantissaBits) {
    // Exactly representable: below 2⁵³ · 2⁻¹⁰⁷⁴ every multiple of 2⁻¹⁰⁷⁴ is a double.
    return std::ldexp(static_cast<double>(Mantissa(limbs, 0)), kLowestExponent);
  }
  const int low = top_bit - (kMantissaBits - 1);
  std::uint64_t m = Mantissa(limbs, low);
  const bool round_bit = Bit(limbs, low - 1);
  const bool sticky = AnyBitBelow(limbs, low - 1);
  if (round_bit && (sticky || (m & 1) != 0)) ++m;  // 2⁵³ after carry is still exact in double
  return std::ldexp(static_cast<double>(m), low + kLowestExponent);
}

}  // namespace

ExactSum::ExactSum(std::span<const double> values) {
  for (const double x : values) Add(x);
}

ExactSum::ExactSum(const Canonical& canonical)
    : limbs_(canonical.limbs),
      has_nan_(canonical.has_nan),
      has_positive_infinity_(canonical.has_positive_infinity),
      has_negative_infinity_(canonical.has_negative_infinity) {
  for (int i = 0; i + 1 < kLimbs; ++i) {
    if (limbs_[i] < 0 || limbs_[i] > kLimbMask) {
      throw std::invalid_argument("ExactSum: canonical limbs below the top must lie in [0, 2^32)");
    }
  }
}

void ExactSum::AddNonFinite(double x) {
  if (std::isnan(x)) {
    has_nan_ = true;
  } else if (x > 0) {
    has_positive_infinity_ = true;
  } else {
    has_negative_infinity_ = true;
  }
}

void ExactSum::Add(const ExactSum& other) {
  Normalize();
  const Canonical theirs = other.ToCanonical();
  for (int i = 0; i < kLimbs; ++i) limbs_[i] += theirs.limbs[i];
  pending_ = 2;
  has_nan_ = has_nan_ || theirs.has_nan;
  has_positive_infinity_ = has_positive_infinity_ || theirs.has_positive_infinity;
  has_negative_infinity_ = has_negative_infinity_ || theirs.has_negative_infinity;
}

void ExactSum::Normalize() {
  PropagateCarries(limbs_);
  pending_ = 0;
}

ExactSum::Canonical ExactSum::ToCanonical() const {
  Canonical canonical;
  canonical.limbs = limbs_;
  PropagateCarries(canonical.limbs);
  canonical.has_nan = has_nan_;
  canonical.has_positive_infinity = has_positive_infinity_;
  canonical.has_negative_infinity = has_negative_infinity_;
  return canonical;
}

double ExactSum::Round() const {
  if (has_nan_ || (has_positive_infinity_ && has_negative_infinity_)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  if (has_positive_infinity_) return std::numeric_limits<double>::infinity();
  if (has_negative_infinity_) return -std::numeric_limits<double>::infinity();
  Limbs magnitude = ToCanonical().limbs;
  if (magnitude[kLimbs - 1] >= 0) return RoundMagnitude(magnitude);
  for (auto& limb : magnitude) limb = -limb;
  PropagateCarries(magnitude);
  return -RoundMagnitude(magnitude);
}

int ExactSum::Sign() const {
  if (has_nan_ || has_positive_infinity_ || has_negative_infinity_) {
    const double rounded = Round();
    return std::isnan(rounded) ? 0 : (rounded > 0 ? 1 : -1);
  }
  const Canonical canonical = ToCanonical();
  if (canonical.limbs[kLimbs - 1] < 0) return -1;
  for (const std::int64_t limb : canonical.limbs) {
    if (limb != 0) return 1;
  }
  return 0;
}

double ExactTotal(std::span<const double> values) { return ExactSum(values).Round(); }

}  // namespace cuvtrack::phd
