#include "core/messages/state_digest.h"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <utility>

namespace cuvtrack::messages {
namespace {

std::pair<std::uint64_t, std::uint64_t> Lanes(const Digest& d) { return {d.a, d.b}; }

TEST(StateDigestTest, EqualBytesEqualDigests) {
  const std::string s = "the same bytes, twice over";
  EXPECT_EQ(DigestOf(s), DigestOf(std::string(s)));
  EXPECT_NE(DigestOf(s).a, DigestOf(s).b);  // the lanes are independent
}

TEST(StateDigestTest, EveryBitFlipAndTrailingZeroChangesTheDigest) {
  // 41 bytes: five whole words and a tail, so both the word loop and the padded tail are hit.
  const std::string base(41, '\x5a');
  std::set<std::pair<std::uint64_t, std::uint64_t>> seen{Lanes(DigestOf(base))};
  std::set<std::uint64_t> lane_a{DigestOf(base).a};
  std::set<std::uint64_t> lane_b{DigestOf(base).b};
  for (std::size_t byte = 0; byte < base.size(); ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      std::string flipped = base;
      flipped[byte] = static_cast<char>(flipped[byte] ^ (1 << bit));
      const Digest d = DigestOf(flipped);
      EXPECT_TRUE(seen.insert(Lanes(d)).second) << byte << ":" << bit;
      EXPECT_TRUE(lane_a.insert(d.a).second) << byte << ":" << bit;
      EXPECT_TRUE(lane_b.insert(d.b).second) << byte << ":" << bit;
    }
  }
  // A zero byte more is a different string (the length is mixed in after the padded tail).
  std::set<std::pair<std::uint64_t, std::uint64_t>> zeros;
  for (std::size_t n = 0; n <= 40; ++n) EXPECT_TRUE(zeros.insert(Lanes(DigestOf(std::string(n, '\0')))).second) << n;
  // Words swapped between the even and the odd chain, or between pairs, differ too.
  const std::string ab = std::string(8, 'a') + std::string(8, 'b');
  const std::string ba = std::string(8, 'b') + std::string(8, 'a');
  EXPECT_NE(DigestOf(ab), DigestOf(ba));
  EXPECT_NE(DigestOf(ab + ba), DigestOf(ba + ab));
}

TEST(StateDigestTest, PartsAreOrdered) {
  DigestBuilder ab;
  ab.Add(DigestOf("a"));
  ab.Add(DigestOf("b"));
  DigestBuilder ba;
  ba.Add(DigestOf("b"));
  ba.Add(DigestOf("a"));
  EXPECT_NE(ab.Finish(), ba.Finish());
}

}  // namespace
}  // namespace cuvtrack::messages
