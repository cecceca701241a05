#include "harness/io/decimal.h"

#include <gtest/gtest.h>

namespace cuvtrack::io {
namespace {

TEST(ParseDecimal, TakesPlainDecimalsUpToTheBound) {
  EXPECT_EQ(ParseDecimal("0"), 0u);
  EXPECT_EQ(ParseDecimal("42"), 42u);
  EXPECT_EQ(ParseDecimal("18446744073709551615"), UINT64_MAX);
  EXPECT_EQ(ParseDecimal("1000", 1000), 1000u);
}

// "010" is eight to CLI11 and strtol and ten to from_chars; "0x10" sixteen to strtol.
TEST(ParseDecimal, RefusesEverythingElse) {
  for (const char* text : {"", "010", "00", "0x10", "+1", "-1", " 1", "1 ", "1e3", "1.0", "18446744073709551616",
                           "99999999999999999999999"}) {
    EXPECT_FALSE(ParseDecimal(text).has_value()) << text;
  }
  EXPECT_FALSE(ParseDecimal("1001", 1000).has_value());
  EXPECT_FALSE(ParseDecimal("4294967296", 4294967295u).has_value());
}

TEST(DecimalBound, NamesThePowersOfTwo) {
  EXPECT_EQ(DecimalBound(UINT64_MAX), "2^64 - 1");
  EXPECT_EQ(DecimalBound(INT64_MAX), "2^63 - 1");
  EXPECT_EQ(DecimalBound(256), "256");
}

}  // namespace
}  // namespace cuvtrack::io
