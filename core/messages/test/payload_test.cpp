/// @file
/// The PHD payload extension of the wire format: weights, normalizers and exact sums.

#include <cstdint>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "core/messages/message.h"

namespace cuvtrack::messages {
namespace {

Message WithPayload() {
  Message m;
  m.kind = Kind::kPartial;
  m.from = 2;
  m.to = 5;
  m.session = 4;
  m.ids = {7, 9};
  m.values = {2.7e-4, -0.0};
  m.sums = {ExactSumPayload{.flags = 0, .limbs = {{3, 17}, {66, -1}}}, ExactSumPayload{.flags = 2, .limbs = {}}};
  return m;
}

TEST(PayloadTest, RoundTripsBitForBit) {
  const Message m = WithPayload();
  const DecodeResult decoded = Decode(Encode(m));
  ASSERT_TRUE(decoded) << decoded.error;
  EXPECT_EQ(*decoded.message, m);
  EXPECT_TRUE(std::signbit(decoded.message->values[1]));
  EXPECT_EQ(EncodedSize(m), Encode(m).size());
  EXPECT_EQ(EncodedSize(Message{}), Encode(Message{}).size());
}

TEST(PayloadTest, MessagesWithoutPayloadEncodeAsBefore) {
  Message m;
  m.kind = Kind::kReply;
  m.ids = {1, 2};
  // 4 magic + version + kind + 12 addresses + 4 + 8 ids + 4 vertex count: no extension.
  EXPECT_EQ(Encode(m).size(), 4u + 1 + 1 + 12 + 4 + 8 + 4);
  m.values = {1.0};
  // + tag + 4 + 8 value + 4 sum count.
  EXPECT_EQ(Encode(m).size(), 4u + 1 + 1 + 12 + 4 + 8 + 4 + 1 + 4 + 8 + 4);
}

TEST(PayloadTest, EncodeRejectsNonFiniteValuesAndNonCanonicalSums) {
  Message m = WithPayload();
  m.values[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)Encode(m), std::invalid_argument);
  m = WithPayload();
  m.sums[0].limbs = {{5, 1}, {3, 1}};  // not ascending
  EXPECT_THROW((void)Encode(m), std::invalid_argument);
  m.sums[0].limbs = {{3, std::int64_t{1} << 32}};  // lower limb out of range
  EXPECT_THROW((void)Encode(m), std::invalid_argument);
  m.sums[0].limbs = {{3, 0}};  // zero limb
  EXPECT_THROW((void)Encode(m), std::invalid_argument);
  m.sums[0].limbs = {{67, 1}};  // beyond the top limb
  EXPECT_THROW((void)Encode(m), std::invalid_argument);
}

TEST(PayloadTest, DecodeRejectsEveryTruncationAndEmptyExtension) {
  const std::vector<std::uint8_t> bytes = Encode(WithPayload());
  Message base = WithPayload();
  base.values.clear();
  base.sums.clear();
  const std::size_t base_size = Encode(base).size();  // that prefix is the message without payload
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    if (n == base_size) continue;
    const std::vector<std::uint8_t> cut(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n));
    const DecodeResult decoded = Decode(cut);
    EXPECT_FALSE(decoded) << n;
    EXPECT_FALSE(decoded.error.empty());
  }
  Message plain;
  std::vector<std::uint8_t> empty = Encode(plain);
  empty.push_back(kPayloadTag);
  for (int k = 0; k < 8; ++k) empty.push_back(0);
  EXPECT_EQ(Decode(empty).error, "empty payload extension");
}

TEST(PayloadTest, HugeCountsAreRejectedBeforeAllocating) {
  Message m;
  m.values = {1.0};
  std::vector<std::uint8_t> bytes = Encode(m);
  const std::size_t count = bytes.size() - 4 - 8 - 4;  // the value count
  for (std::size_t k = count; k < count + 4; ++k) bytes[k] = 0xff;
  EXPECT_NE(Decode(bytes).error.find("exceeds the limit"), std::string::npos);
  bytes[count + 3] = 0x00;  // 2^24 − 1: under no limit but far beyond the input
  bytes[count + 2] = 0x00;
  bytes[count + 1] = 0x01;
  EXPECT_NE(Decode(bytes).error.find("truncated values"), std::string::npos);
}

TEST(PayloadTest, CorruptLimbsAreRejected) {
  Message m;
  m.sums = {ExactSumPayload{.flags = 0, .limbs = {{3, 17}}}};
  std::vector<std::uint8_t> bytes = Encode(m);
  std::vector<std::uint8_t> bad = bytes;
  bad[bad.size() - 9] = 70;  // limb index beyond the top
  EXPECT_EQ(Decode(bad).error, "sum is not canonical");
  bad = bytes;
  bad[bad.size() - 11] = 9;  // flags
  EXPECT_EQ(Decode(bad).error, "sum flags 9 unknown");
}

}  // namespace
}  // namespace cuvtrack::messages
