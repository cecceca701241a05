#include "harness/network/draws.h"

#include <limits>

#include "core/messages/wire.h"

namespace cuvtrack::network {

std::uint64_t Mix64(std::uint64_t x) { return messages::SplitMix64Finalize(x + 0x9e3779b97f4a7c15ULL); }

std::uint64_t BoundedDraw(std::mt19937_64& rng, std::uint64_t bound) {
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
