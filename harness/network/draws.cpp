#include "harness/network/draws.h"

#include <limits>

#include "core/messages/wire.h"

namespace cuvtrack::network {

std::uint64_t Mix64(std::uint64_t x) { return messages::SplitMix64Finalize(x + 0x9e3779b97f4a7c15ULL); }

std::uint64_t BoundedDraw(std::mt19937_64& rng, std::uint64_t bound) {
  // Reject the top partial block so every residue is equally likely.
  const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % bound;
  std::uint64_t x = rng();
  while (x >= limit) x = rng();
  return x % bound;
}

}  // namespace cuvtrack::network
