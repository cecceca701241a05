#pragma once
/// @file
/// The harness's portable random draws: seed derivation (Mix64) and bounded integers
/// (BoundedDraw). std::uniform_int_distribution is implementation-defined, so output that must
/// be byte-identical everywhere never goes through it; the unit draw, u ∈ [0, 1), is
/// phd::UniformUnit (core/phd/random.h), which the core's own draws share.

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>

namespace cuvtrack::network {

/// std::mt19937_64's sequence, bit for bit, twisting each word of the state when it is drawn
/// instead of all 312 at the first draw: a random schedule of a few hundred steps twists only
/// the words it draws. Seeding is the standard's (x_0 = seed, x_i = f · (x_{i−1} ⊕ (x_{i−1} ≫
/// 62)) + i); word i's twist reads x_i, x_{i+1} and x_{i+156} (indices mod 312), and the ones
/// below i are already twisted in either order, so twisting word by word gives the words the
/// standard's batch gives.
class Mt19937Lazy {
 public:
  using result_type = std::uint64_t;
  explicit Mt19937Lazy(std::uint64_t seed);
  [[nodiscard]] static constexpr result_type min() { return 0; }
  [[nodiscard]] static constexpr result_type max() { return std::numeric_limits<result_type>::max(); }
  /// The next number of std::mt19937_64(seed).
  result_type operator()() {
    const std::size_t i = next_;
    const std::size_t after = i + 1 == kWords ? 0 : i + 1;
    next_ = after;
    const std::size_t far = i < kWords - kShift ? i + kShift : i + kShift - kWords;
    const std::uint64_t y = (x_[i] & kUpper) | (x_[after] & ~kUpper);
    const std::uint64_t twisted = x_[far] ^ (y >> 1) ^ ((y & 1) != 0 ? kMatrix : 0);
    x_[i] = twisted;
    return Temper(twisted);
  }

 private:
  static constexpr std::size_t kWords = 312;
  static constexpr std::size_t kShift = 156;
  static constexpr std::uint64_t kUpper = ~((std::uint64_t{1} << 31) - 1);
  static constexpr std::uint64_t kMatrix = 0xb5026f5aa96619e9ULL;
  [[nodiscard]] static constexpr std::uint64_t Temper(std::uint64_t z) {
    z ^= (z >> 29) & 0x5555555555555555ULL;
    z ^= (z << 17) & 0x71d67fffeda60000ULL;
    z ^= (z << 37) & 0xfff7eee000000000ULL;
    return z ^ (z >> 43);
  }
  std::array<std::uint64_t, kWords> x_;
  std::size_t next_ = 0;  // the word the next draw twists
};

/// SplitMix64 finaliser: derives independent seeds (seed of schedule k = Mix(seed + k)).
[[nodiscard]] std::uint64_t Mix64(std::uint64_t x);

/// Uniform integer in [0, bound) by rejecting the top partial block of 2^64, then taking
/// the remainder; the same numbers on every platform. Precondition: bound > 0. `Engine` is
/// std::mt19937_64 or Mt19937Lazy (the same numbers from either).
template <typename Engine>
[[nodiscard]] std::uint64_t BoundedDraw(Engine& rng, std::uint64_t bound) {
  // Reject x ≥ limit = max − max mod bound = ⌊max / bound⌋ · bound (the top partial block),
  // so every residue is equally likely. With q = ⌊x / bound⌋ and r = x mod bound, x < limit
  // ⟺ q < ⌊max / bound⌋ ⟺ (q + 1) · bound ≤ max ⟺ x − r ≤ max − bound: one division per
  // draw (r) instead of two, and the same draws (BoundedDrawOf in the test is the old form).
  constexpr std::uint64_t kMax = std::numeric_limits<std::uint64_t>::max();
  for (;;) {
    const std::uint64_t x = rng();
    const std::uint64_t r = x % bound;
    if (x - r <= kMax - bound) return r;
  }
}

}  // namespace cuvtrack::network
