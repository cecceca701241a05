#include "core/messages/message.h"

#include <bit>
#include <cstdint>
#include <limits>
#include <random>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "core/messages/wire.h"

namespace cuvtrack::messages {
namespace {

Message Sample() {
  Message m;
  m.kind = Kind::kExgVisit;
  m.from = 3;
  m.to = 7;
  m.session = 3;
  m.ids = {0, 3, 5};
  m.region = {geometry::Vec2(0, 0), geometry::Vec2(1.5, 0), geometry::Vec2(0.25, 2)};
  return m;
}

TEST(MessageTest, RoundTrips) {
  const Message m = Sample();
  const DecodeResult decoded = Decode(Encode(m));
  ASSERT_TRUE(decoded) << decoded.error;
  EXPECT_EQ(*decoded.message, m);
}

TEST(MessageTest, RoundTripsEveryKind) {
  for (std::uint8_t k = 1; k <= kMaxKind; ++k) {
    Message m;
    m.kind = static_cast<Kind>(k);
    const DecodeResult decoded = Decode(Encode(m));
    ASSERT_TRUE(decoded) << decoded.error;
    EXPECT_EQ(decoded.message->kind, m.kind);
    EXPECT_EQ(KindFromName(KindName(m.kind)), m.kind);
  }
  EXPECT_FALSE(KindFromName("nope").has_value());
}

TEST(MessageTest, LayoutIsFixed) {
  // 4 magic + version + kind + 3×4 addresses + 4 + 3×4 ids + 4 + 3×16 vertices.
  EXPECT_EQ(Encode(Sample()).size(), 4u + 1 + 1 + 12 + 4 + 12 + 4 + 48);
  const std::vector<std::uint8_t> bytes = Encode(Sample());
  EXPECT_EQ(bytes[4], kWireVersion);
  EXPECT_EQ(bytes[5], static_cast<std::uint8_t>(Kind::kExgVisit));
}

TEST(MessageTest, EveryTruncationIsRejected) {
  const std::vector<std::uint8_t> bytes = Encode(Sample());
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    const DecodeResult decoded = Decode(std::span(bytes.data(), n));
    EXPECT_FALSE(decoded) << "prefix of length " << n;
    EXPECT_FALSE(decoded.error.empty());
  }
}

TEST(MessageTest, RejectsBadHeaderKindAndTrailingBytes) {
  std::vector<std::uint8_t> bytes = Encode(Sample());
  std::vector<std::uint8_t> bad = bytes;
  bad[0] = 'X';
  EXPECT_EQ(Decode(bad).error, "bad magic (not a cuvtrack message)");
  bad = bytes;
  bad[4] = 2;
  EXPECT_EQ(Decode(bad).error, "unsupported version 2 (expected 1)");
  bad = bytes;
  bad[5] = 0;
  EXPECT_EQ(Decode(bad).error, "unknown kind 0");
  bad[5] = kMaxKind + 1;
  EXPECT_FALSE(Decode(bad));
  bad = bytes;
  bad.push_back(0);
  EXPECT_EQ(Decode(bad).error, "1 trailing bytes");
}

TEST(MessageTest, HugeCountsAreRejectedBeforeAllocating) {
  std::string bytes;
  ByteWriter w(&bytes);
  for (const char c : std::string("CUVM")) w.U8(static_cast<std::uint8_t>(c));
  w.U8(kWireVersion);
  w.U8(static_cast<std::uint8_t>(Kind::kReply));
  w.I32(0);
  w.I32(1);
  w.I32(0);
  w.U32(kMaxIds);  // within the limit, but the bytes are not there
  const std::vector<std::uint8_t> v(bytes.begin(), bytes.end());
  EXPECT_EQ(Decode(v).error, "truncated ids (need 262144 bytes, have 0)");
  std::vector<std::uint8_t> over = v;
  ASSERT_EQ(over.size(), 22u);
  for (std::size_t k = 18; k < 22; ++k) over[k] = 0xff;  // the id count
  EXPECT_EQ(Decode(over).error, "id count 4294967295 exceeds the limit 65536");
}

TEST(MessageTest, NonFiniteCoordinatesAreRejected) {
  Message m = Sample();
  m.region[1].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)Encode(m), std::invalid_argument);
  std::vector<std::uint8_t> bytes = Encode(Sample());
  // Overwrite the first vertex's x with +inf.
  const std::size_t x0 = bytes.size() - 48;
  const std::uint64_t inf = 0x7ff0000000000000ULL;
  for (int k = 0; k < 8; ++k) bytes[x0 + k] = static_cast<std::uint8_t>(inf >> (8 * k));
  EXPECT_EQ(Decode(bytes).error, "vertex 0 is not finite");
}

TEST(MessageTest, RandomBytesNeverCrash) {
  std::mt19937_64 rng(42);
  const std::vector<std::uint8_t> valid = Encode(Sample());
  int accepted = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    std::vector<std::uint8_t> bytes = valid;
    const int flips = 1 + static_cast<int>(rng() % 4);
    for (int f = 0; f < flips; ++f) bytes[rng() % bytes.size()] = static_cast<std::uint8_t>(rng());
    bytes.resize(rng() % (bytes.size() + 8), static_cast<std::uint8_t>(rng()));
    const DecodeResult decoded = Decode(bytes);
    if (decoded) {
      ++accepted;
      EXPECT_EQ(Encode(*decoded.message), bytes) << "accepted bytes must re-encode identically";
    } else {
      EXPECT_FALSE(decoded.error.empty());
    }
  }
  EXPECT_GT(accepted, 0);
}

TEST(MessageTest, PayloadHashIsStable) {
  // Pinned: traces written by one build must replay on another.
  EXPECT_EQ(PayloadHash(Sample()), PayloadHash(Sample()));
  Message other = Sample();
  other.ids.push_back(9);
  EXPECT_NE(PayloadHash(other), PayloadHash(Sample()));
  EXPECT_EQ(Fnv1a64(std::string("a")), 0xaf63dc4c8601ec8cULL);
}

TEST(MessageTest, PayloadHashIsTheHashOfTheEncoding) {
  // PayloadHash hashes the bytes as it would write them, from a precomputed header state.
  Message with_sum = Sample();
  with_sum.values = {0.5, -1.0};
  with_sum.sums = {ExactSumPayload{.flags = 2, .limbs = {ExactSumLimb{.index = 66, .value = -3}}}};
  Message start;
  start.kind = Kind::kStart;
  start.from = kDriverId;
  for (const Message& m : {Sample(), with_sum, start, Message{}}) {
    const std::vector<std::uint8_t> bytes = Encode(m);
    EXPECT_EQ(PayloadHash(m), Fnv1a64(bytes));
  }
}

// A random integer whose bytes are each zero half the time (PayloadHash skips zero runs).
std::uint64_t SparseBytes(std::mt19937_64& rng) {
  const std::uint64_t bits = rng();
  const std::uint64_t keep = rng();
  std::uint64_t value = 0;
  for (int k = 0; k < 8; ++k) {
    if ((keep >> k) & 1) value |= bits & (std::uint64_t{0xff} << (8 * k));
  }
  return value;
}

TEST(MessageTest, PayloadHashIsTheHashOfTheEncodingForEveryBytePattern) {
  std::mt19937_64 rng(28);
  for (int trial = 0; trial < 2000; ++trial) {
    Message m;
    m.kind = static_cast<Kind>(1 + trial % kMaxKind);
    m.from = static_cast<std::int32_t>(SparseBytes(rng));
    m.to = static_cast<std::int32_t>(SparseBytes(rng));
    m.session = trial % 3 == 0 ? -1 : static_cast<std::int32_t>(SparseBytes(rng));
    const std::uint64_t sizes = rng();
    for (std::uint64_t k = 0; k < sizes % 5; ++k) m.ids.push_back(static_cast<std::int32_t>(SparseBytes(rng)));
    for (std::uint64_t k = 0; k < (sizes >> 8) % 4; ++k) {
      const double x = std::bit_cast<double>(SparseBytes(rng) & 0x3fffffffffffffffULL);  // finite
      const double round = static_cast<double>(static_cast<int>((sizes >> (16 + k)) % 9)) * 0.25;
      m.region.emplace_back(x, k % 2 == 0 ? round : -round);
    }
    for (std::uint64_t k = 0; k < (sizes >> 24) % 3; ++k) m.values.push_back(static_cast<double>(k) - 0.5);
    if ((sizes >> 32) % 2 == 1) {
      m.sums.push_back(ExactSumPayload{.flags = static_cast<std::uint8_t>((sizes >> 40) % 8),
                                       .limbs = {ExactSumLimb{.index = 3, .value = static_cast<std::int64_t>(1 + SparseBytes(rng) % 0xffffffffULL)},
                                                 ExactSumLimb{.index = 66, .value = -static_cast<std::int64_t>(1 + (SparseBytes(rng) >> 1))}}});
    }
    const std::vector<std::uint8_t> bytes = Encode(m);
    ASSERT_EQ(PayloadHash(m), Fnv1a64(bytes)) << "trial " << trial;
  }
}

TEST(MessageTest, ContentHashTellsApartEveryField) {
  Message with_sum = Sample();
  with_sum.values = {0.5, -1.0};
  with_sum.sums = {ExactSumPayload{.flags = 0, .limbs = {ExactSumLimb{.index = 2, .value = 7}}}};
  EXPECT_EQ(ContentHash(with_sum), ContentHash(Message(with_sum)));
  // One change per field, including moving an item from one field to the next: each must
  // give a hash different from the original and from every other change.
  std::vector<Message> changed(13, with_sum);
  changed[0].kind = Kind::kExgReturn;
  changed[1].from = 4;
  changed[2].to = 8;
  changed[3].session = 4;
  changed[4].ids.push_back(9);
  changed[5].ids.back() = 6;
  changed[6].region[1].y() = -0.0;  // bit for bit: −0 is not +0
  changed[7].region.pop_back();
  changed[8].values[0] = 0.25;
  changed[9].values.clear();
  changed[10].sums[0].limbs[0].value = 8;
  changed[11].sums[0].flags = 1;
  changed[12].ids = {0, 3};
  std::set<std::uint64_t> hashes = {ContentHash(with_sum)};
  for (std::size_t k = 0; k < changed.size(); ++k) EXPECT_TRUE(hashes.insert(ContentHash(changed[k])).second) << "change " << k;
}

TEST(MessageTest, ContentHashIsPinned) {
  // Integer arithmetic only: every compiler gives this value.
  EXPECT_EQ(ContentHash(Sample()), 0xc58bfcf8425ecaaeULL);
}

}  // namespace
}  // namespace cuvtrack::messages
