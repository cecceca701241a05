#include "onboard/recording_line.h"

#include <gtest/gtest.h>

namespace cuvtrack::onboard {
namespace {

TEST(RecordingLine, FormatsAnEntryWithWhatTheRobotDid) {
  const TraceEntry entry{.index = 3, .action = Action::kDeliver, .from = 1, .to = 0, .kind = messages::Kind::kBeacon, .session = 2, .hash = 0xabc};
  RecordedEvent event{.bytes = {0x01, 0xff}, .sent = {{0x02}}, .epoch_end = EpochEnd{.epoch = 2, .velocity_x = 1, .mode = 3, .particles = 4}};
  EXPECT_EQ(FormatTraceEntry(entry), R"({"index":3,"action":"deliver","from":1,"to":0,"kind":"beacon","session":2,"hash":"0000000000000abc"})");
  EXPECT_EQ(FormatTraceEntry(entry, event),
            R"({"index":3,"action":"deliver","from":1,"to":0,"kind":"beacon","session":2,"hash":"0000000000000abc","bytes":"01ff","sent":["02"],)"
            R"("epoch_end":{"epoch":2,"velocity_x":"0000000000000001","velocity_y":"0000000000000000","mode":3,"particles":4,"weights":"0000000000000000"}})");
}

TEST(RecordingLine, HexBytesRoundTripAndRefuseOddOrNonHex) {
  const std::vector<std::uint8_t> bytes = {0x00, 0x7f, 0x80, 0xff};
  EXPECT_EQ(HexBytes(bytes), "007f80ff");
  EXPECT_EQ(ParseHexBytes("007f80ff"), bytes);
  EXPECT_FALSE(ParseHexBytes("0"));
  EXPECT_FALSE(ParseHexBytes("zz"));
}

TEST(RecordingLine, ParticleHashSeesOrderAndBits) {
  const std::vector<int> ids = {1, 2};
  const std::vector<double> w = {0.5, 0.25};
  const std::vector<double> swapped = {0.25, 0.5};
  const std::vector<double> negative_zero = {0.5, -0.0};
  const std::vector<double> zero = {0.5, 0.0};
  EXPECT_NE(HashParticles(ids, w), HashParticles(ids, swapped));
  EXPECT_NE(HashParticles(ids, zero), HashParticles(ids, negative_zero));
  EXPECT_EQ(ActionFromName("dup"), Action::kDuplicate);
  EXPECT_EQ(ActionName(Action::kTimer), "timer");
  EXPECT_FALSE(ActionFromName("bogus"));
}

}  // namespace
}  // namespace cuvtrack::onboard
