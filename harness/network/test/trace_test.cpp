#include "harness/network/trace.h"

#include <gtest/gtest.h>

namespace cuvtrack::network {
namespace {

// ParseTrace's error message for `text`, or "accepted".
std::string ParseError(const std::string& text) {
  try {
    (void)ParseTrace(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

TEST(TraceTest, FormatsAndParsesBack) {
  const std::vector<TraceEntry> entries = {
      {0, Action::kDeliver, -1, 0, messages::Kind::kStart, 0, 0x0123456789abcdefULL},
      {1, Action::kDrop, 0, 2, messages::Kind::kRequest, 0, 42},
  };
  EXPECT_EQ(FormatTraceEntry(entries[0]),
            R"({"index":0,"action":"deliver","from":-1,"to":0,"kind":"start","session":0,"hash":"0123456789abcdef"})");
  const std::string text = FormatTrace(nlohmann::json{{"strategy", "random"}}, entries);
  const TraceFile file = ParseTrace(text);
  EXPECT_EQ(file.entries, entries);
  EXPECT_EQ(file.header["strategy"], "random");
  EXPECT_EQ(file.Schedule()[1], (Step{{0, 2}, Action::kDrop}));
  EXPECT_EQ(FormatSchedule(file.Schedule()), "start>0 drop(0>2)");
}

TEST(TraceTest, RejectsBadLinesWithTheirNumber) {
  const std::string header = R"({"cuv_trace":1})";
  EXPECT_EQ(ParseError(""), "line 1: empty trace");
  EXPECT_EQ(ParseError(R"({"cuv_trace":3})"), "line 1: cuv_trace: unsupported trace version");
  EXPECT_EQ(ParseError(header + "\nnot json").rfind("line 2: not valid JSON (parse error at line 1", 0), 0u) << ParseError(header + "\nnot json");
  // A number beyond double range and a repeated key are input errors too, not internal ones.
  EXPECT_EQ(ParseError(header + "\n{\"index\": 1e400}").rfind("line 2: not valid JSON (number overflow", 0), 0u);
  EXPECT_EQ(ParseError(header + "\n{\"index\": 0, \"index\": 0}"), "line 2: index: duplicate key");
  EXPECT_EQ(ParseError(header + "\n" + R"({"index":0,"action":"deliver","from":-1,"to":0,"kind":"nope","session":0,"hash":"0000000000000000"})"),
            "line 2: kind: unknown kind");
  EXPECT_EQ(ParseError(header + "\n" + R"({"index":3,"action":"deliver","from":-1,"to":0,"kind":"start","session":0,"hash":"0000000000000000"})"),
            "line 2: index: out of sequence");
  EXPECT_EQ(ParseError(header + "\n" + R"({"index":0,"action":"deliver","from":-1,"to":0,"kind":"start","session":0,"hash":"xyz"})"),
            "line 2: hash: not 16 hex digits");
  EXPECT_EQ(ParseError(header + "\n" + R"({"index":0,"from":-1,"to":0,"kind":"start","session":0,"hash":"0000000000000000"})"),
            "line 2: action: missing");
  // Unsigned values above 2^63 - 1 are refused, not wrapped to negative ones (issue 29).
  EXPECT_EQ(ParseError(header + "\n" + R"({"index":18446744073709551615,"action":"deliver","from":-1,"to":0,"kind":"start","session":0,"hash":"0000000000000000"})"),
            "line 2: index: out of range");
  EXPECT_EQ(ParseError(R"({"cuv_trace":18446744073709551614})"), "line 1: cuv_trace: out of range");
}

// Version 2 (a recorded run): every line carries the event's bytes, what was sent and the
// epoch end; a version-1 reader's fields are unchanged, and both versions parse.
TEST(TraceTest, RecordedLinesRoundTripAndAreChecked) {
  const TraceEntry entry{0, Action::kDeliver, 2, 1, messages::Kind::kBeacon, 3, 0xfeedULL};
  RecordedEvent event{.bytes = {0x43, 0x00, 0xff}, .sent = {{0x01}, {0xab, 0xcd}}, .epoch_end = EpochEnd{}};
  event.epoch_end->epoch = 3;
  event.epoch_end->velocity_x = 0x3ff0000000000000ULL;
  event.epoch_end->particles = 7;
  event.epoch_end->weights = HashParticles(std::vector<int>{1, 2}, std::vector<double>{0.5, 0.25});
  const std::string line = FormatTraceEntry(entry, event);
  EXPECT_EQ(line.rfind(FormatTraceEntry(entry).substr(0, FormatTraceEntry(entry).size() - 1) + R"(,"bytes":"4300ff","sent":["01","abcd"],)", 0), 0U) << line;
  const TraceFile file = ParseTrace(FormatRecordedHeader(nlohmann::json{{"recorded_run", {{"team", 3}}}}) + "\n" + line + "\n");
  EXPECT_EQ(file.header["cuv_trace"], kRecordedTraceVersion);
  ASSERT_EQ(file.entries.size(), 1U);
  EXPECT_EQ(file.entries[0], entry);
  ASSERT_EQ(file.recorded.size(), 1U);
  EXPECT_EQ(file.recorded[0], event);
  // A bit of one weight changes the hash; the ids count too.
  EXPECT_NE(HashParticles(std::vector<int>{1, 2}, std::vector<double>{0.5, 0.25000000000000006}), event.epoch_end->weights);
  EXPECT_NE(HashParticles(std::vector<int>{1, 3}, std::vector<double>{0.5, 0.25}), event.epoch_end->weights);
  // A version-2 file without the recorded fields, or with bad hex, names the field.
  const std::string v2 = R"({"cuv_trace":2})";
  const std::string base = R"({"index":0,"action":"deliver","from":-1,"to":0,"kind":"start","session":0,"hash":"0000000000000000")";
  EXPECT_EQ(ParseError(v2 + "\n" + base + "}"), "line 2: bytes: missing");
  EXPECT_EQ(ParseError(v2 + "\n" + base + R"(,"bytes":"abc","sent":[]})"), "line 2: bytes: not an even number of hex digits");
  EXPECT_EQ(ParseError(v2 + "\n" + base + R"(,"bytes":"ab","sent":["zz"]})"), "line 2: sent: not an even number of hex digits");
  EXPECT_EQ(ParseError(v2 + "\n" + base + R"(,"bytes":"ab","sent":[],"epoch_end":{"epoch":0}})"), "line 2: velocity_x: missing");
  EXPECT_EQ(ParseError(v2 + "\n" + base + R"(,"bytes":"ab","sent":[]})"), "accepted");
}

}  // namespace
}  // namespace cuvtrack::network
