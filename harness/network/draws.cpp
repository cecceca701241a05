#include "harness/network/draws.h"

#include "core/messages/wire.h"

namespace cuvtrack::network {

std::uint64_t Mix64(std::uint64_t x) { return messages::SplitMix64Finalize(x + 0x9e3779b97f4a7c15ULL); }

Mt19937Lazy::Mt19937Lazy(std::uint64_t seed) {
  constexpr std::uint64_t kFactor = 6364136223846793005ULL;
  x_[0] = seed;
  for (std::size_t i = 1; i < kWords; ++i) x_[i] = kFactor * (x_[i - 1] ^ (x_[i - 1] >> 62)) + i;
}

}  // namespace cuvtrack::network
