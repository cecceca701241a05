#include "core/messages/state_digest.h"

#include <bit>
#include <cstring>

#include "core/messages/wire.h"

namespace cuvtrack::messages {
namespace {

constexpr std::uint64_t kA = 0x9fb21c651e98df25ULL;
constexpr std::uint64_t kB = 0xd6e8feb86659fd93ULL;

}  // namespace

void DigestBuilder::Word(std::uint64_t w) {
  a_ = messages::SplitMix64Finalize(a_ + w * kA);
  b_ = messages::SplitMix64Finalize(std::rotl(b_, 23) ^ (w * kB));
}

void DigestBuilder::Bytes(std::string_view bytes) {
  // Whole pairs of words go to two chains per lane, even and odd words, so that four
  // independent multiply chains overlap; each pair of chains then folds into its own lane.
  std::uint64_t a0 = a_;
  std::uint64_t b0 = b_;
  std::uint64_t a1 = a_ ^ kB;
  std::uint64_t b1 = b_ ^ kA;
  std::size_t k = 0;
  for (; k + 16 <= bytes.size(); k += 16) {
    std::uint64_t w0 = 0;
    std::uint64_t w1 = 0;
    std::memcpy(&w0, bytes.data() + k, 8);
    std::memcpy(&w1, bytes.data() + k + 8, 8);
    a0 = messages::SplitMix64Finalize(a0 + w0 * kA);
    b0 = messages::SplitMix64Finalize(std::rotl(b0, 23) ^ (w0 * kB));
    a1 = messages::SplitMix64Finalize(a1 + w1 * kA);
    b1 = messages::SplitMix64Finalize(std::rotl(b1, 23) ^ (w1 * kB));
  }
  a_ = messages::SplitMix64Finalize(a0 ^ std::rotl(a1, 29));
  b_ = messages::SplitMix64Finalize(b0 + std::rotl(b1, 41) * kA);
  for (; k + 8 <= bytes.size(); k += 8) {
    std::uint64_t w = 0;
    std::memcpy(&w, bytes.data() + k, 8);
    Word(w);
  }
  if (k < bytes.size()) {
    std::uint64_t w = 0;
    std::memcpy(&w, bytes.data() + k, bytes.size() - k);
    Word(w);
  }
  Word(bytes.size());
}

Digest DigestBuilder::Finish() const {
  // One more round each, crossing the lanes, so that the last words reach every output bit.
  return Digest{messages::SplitMix64Finalize(a_ ^ std::rotl(b_, 32)), messages::SplitMix64Finalize(b_ + a_ * kB)};
}

Digest DigestOf(std::string_view bytes) {
  DigestBuilder builder;
  builder.Bytes(bytes);
  return builder.Finish();
}

}  // namespace cuvtrack::messages
