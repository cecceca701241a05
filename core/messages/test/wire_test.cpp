#include "core/messages/wire.h"

#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace cuvtrack::messages {
namespace {

TEST(WireTest, WritesLittleEndianAndReadsBack) {
  std::string out;
  ByteWriter w(&out);
  w.U8(0xab);
  w.U32(0x01020304u);
  w.I32(-2);
  w.U64(0x1122334455667788ULL);
  w.F64(-0.5);
  const std::vector<std::int32_t> list = {7, -1};
  w.I32List(list);
  ASSERT_EQ(out.size(), 1u + 4 + 4 + 8 + 8 + 4 + 8);
  EXPECT_EQ(static_cast<std::uint8_t>(out[1]), 0x04);
  const std::vector<std::uint8_t> bytes(out.begin(), out.end());
  ByteReader r(bytes);
  EXPECT_EQ(r.U8(), 0xab);
  EXPECT_EQ(r.U32(), 0x01020304u);
  EXPECT_EQ(r.I32(), -2);
  EXPECT_EQ(r.U64(), 0x1122334455667788ULL);
  EXPECT_EQ(r.F64(), -0.5);
  EXPECT_EQ(r.U32(), 2u);
  EXPECT_EQ(r.I32(), 7);
  EXPECT_EQ(r.I32(), -1);
  EXPECT_EQ(r.remaining(), 0u);
  EXPECT_FALSE(r.U8().has_value());
}

TEST(WireTest, ShortReadsFailWithoutConsuming) {
  const std::vector<std::uint8_t> bytes = {1, 2, 3};
  ByteReader r(bytes);
  EXPECT_FALSE(r.U32().has_value());
  EXPECT_EQ(r.position(), 0u);
  EXPECT_FALSE(r.U64().has_value());
  EXPECT_EQ(r.U8(), 1);
}

}  // namespace
}  // namespace cuvtrack::messages
