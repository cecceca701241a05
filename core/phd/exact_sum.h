#pragma once
/// @file
/// Exact, order-independent summation of doubles.

#include <array>
#include <bit>
#include <cstdint>
#include <span>

namespace cuvtrack::phd {

/// Exact accumulator of doubles. The state holds S = Σ_k x_k exactly, as an integer multiple
/// of 2⁻¹⁰⁷⁴ (the smallest subnormal) in 32-bit limbs, S = Σ_i L_i · 2^(32 i − 1074);
/// Round() returns fl(S), S rounded once to the nearest double, ties to even.
///
/// Integer addition is associative and commutative, so the state, and hence Round(), depends
/// only on the multiset of addends: any order, any grouping into partial sums combined with
/// Add(const ExactSum&), gives a bitwise identical result. This is what lets the distributed
/// PHD update (partial normalizers η_z summed over robots) match the centralized filter bit
/// for bit.
///
/// Non-finite addends: any NaN, or both +∞ and −∞, make the sum NaN; otherwise an infinite
/// addend makes it that infinity. A finite exact sum of magnitude ≥ 2¹⁰²⁴ − 2⁹⁷⁰ rounds to ±∞.
/// Up to 2²⁹ additions are carry-free; the accumulator then propagates carries itself, so
/// there is no limit on the number of addends.
class ExactSum {
 public:
  /// Bits per limb.
  static constexpr int kLimbBits = 32;
  /// Number of limbs: bit positions 0 … 2143 ≥ 2098 (the finite double range) plus carries.
  static constexpr int kLimbs = 67;

  /// Canonical form: limbs 0 … kLimbs−2 in [0, 2³²), the top limb signed, and the flags of
  /// non-finite addends. Two sums are equal exactly when their canonical forms are equal.
  struct Canonical {
    std::array<std::int64_t, kLimbs> limbs{};
    bool has_nan = false;
    bool has_positive_infinity = false;
    bool has_negative_infinity = false;
    friend bool operator==(const Canonical&, const Canonical&) = default;
  };

  /// The empty sum S = 0.
  ExactSum() = default;

  /// S = Σ_k values_k.
  explicit ExactSum(std::span<const double> values);

  /// Restores a sum from its canonical form.
  /// @throws std::invalid_argument ("canonical") if a lower limb lies outside [0, 2³²).
  explicit ExactSum(const Canonical& canonical);

  /// S ← S + x, exactly. Inline: the PHD update adds one term per likelihood.
  void Add(double x) {
    const auto bits = std::bit_cast<std::uint64_t>(x);
    const auto exponent_field = static_cast<int>((bits >> 52) & 0x7FF);
    if (exponent_field == 0x7FF) {
      AddNonFinite(x);
      return;
    }
    std::uint64_t mantissa = bits & ((std::uint64_t{1} << 52) - 1);
    if (mantissa == 0 && exponent_field == 0) return;  // ±0
    int position = 0;  // bit position of the mantissa's lowest bit, in units of 2⁻¹⁰⁷⁴
    if (exponent_field != 0) {
      mantissa |= std::uint64_t{1} << 52;
      position = exponent_field - 1;
    }
    constexpr std::uint64_t kMask = (std::uint64_t{1} << kLimbBits) - 1;
    const int limb = position / kLimbBits;
    const int shift = position % kLimbBits;
    const std::uint64_t low = (mantissa & kMask) << shift;           // < 2⁶⁴
    const std::uint64_t high = (mantissa >> kLimbBits) << shift;     // < 2⁵³
    const auto part0 = static_cast<std::int64_t>(low & kMask);
    const auto part1 = static_cast<std::int64_t>((low >> kLimbBits) + (high & kMask));
    const auto part2 = static_cast<std::int64_t>(high >> kLimbBits);
    if ((bits >> 63) != 0) {
      limbs_[limb] -= part0;
      limbs_[limb + 1] -= part1;
      limbs_[limb + 2] -= part2;
    } else {
      limbs_[limb] += part0;
      limbs_[limb + 1] += part1;
      limbs_[limb + 2] += part2;
    }
    if (++pending_ >= kMaxPending) Normalize();
  }

  /// S ← S + T, exactly (merging a partial sum).
  void Add(const ExactSum& other);

  /// S ← S + x.
  ExactSum& operator+=(double x) {
    Add(x);
    return *this;
  }

  /// S ← S + T.
  ExactSum& operator+=(const ExactSum& other) {
    Add(other);
    return *this;
  }

  /// fl(S): the exact sum rounded once to the nearest double, ties to even.
  [[nodiscard]] double Round() const;

  /// sign(S) ∈ {−1, 0, 1} of the exact sum (no rounding, so never 0 for a non-zero sum);
  /// for non-finite sums the sign of Round(), 0 for NaN.
  [[nodiscard]] int Sign() const;

  /// The canonical form (carries propagated).
  [[nodiscard]] Canonical ToCanonical() const;

  /// Equality of the exact values (and of the non-finite flags).
  friend bool operator==(const ExactSum& a, const ExactSum& b) { return a.ToCanonical() == b.ToCanonical(); }

 private:
  // Each Add changes one limb by less than 2³³, so 2²⁹ adds keep |limb| < 2⁶³ with a margin.
  static constexpr std::int64_t kMaxPending = std::int64_t{1} << 29;

  // Carry propagation: limbs 0 … kLimbs−2 into [0, 2³²), the value unchanged.
  void Normalize();

  // Add(x) for x = ±∞ or NaN: the flags.
  void AddNonFinite(double x);

  std::array<std::int64_t, kLimbs> limbs_{};
  std::int64_t pending_ = 0;
  bool has_nan_ = false;
  bool has_positive_infinity_ = false;
  bool has_negative_infinity_ = false;
};

/// fl(Σ_k values_k), rounded once; bitwise independent of the order of `values`.
[[nodiscard]] double ExactTotal(std::span<const double> values);

}  // namespace cuvtrack::phd
