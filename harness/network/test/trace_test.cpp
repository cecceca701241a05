#include "harness/network/trace.h"

#include <gtest/gtest.h>

namespace cuvtrack::network {
namespace {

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
  auto error = [](const std::string& text) {
    try {
      (void)ParseTrace(text);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(error(""), "line 1: empty trace");
  EXPECT_EQ(error(R"({"cuv_trace":2})"), "line 1: cuv_trace: unsupported trace version");
  EXPECT_EQ(error(header + "\nnot json").rfind("line 2: not valid JSON (parse error at line 1", 0), 0u) << error(header + "\nnot json");
  // A number beyond double range and a repeated key are input errors too, not internal ones.
  EXPECT_EQ(error(header + "\n{\"index\": 1e400}").rfind("line 2: not valid JSON (number overflow", 0), 0u);
  EXPECT_EQ(error(header + "\n{\"index\": 0, \"index\": 0}"), "line 2: index: duplicate key");
  EXPECT_EQ(error(header + "\n" + R"({"index":0,"action":"deliver","from":-1,"to":0,"kind":"nope","session":0,"hash":"0000000000000000"})"),
            "line 2: kind: unknown kind");
  EXPECT_EQ(error(header + "\n" + R"({"index":3,"action":"deliver","from":-1,"to":0,"kind":"start","session":0,"hash":"0000000000000000"})"),
            "line 2: index: out of sequence");
  EXPECT_EQ(error(header + "\n" + R"({"index":0,"action":"deliver","from":-1,"to":0,"kind":"start","session":0,"hash":"xyz"})"),
            "line 2: hash: not 16 hex digits");
  EXPECT_EQ(error(header + "\n" + R"({"index":0,"from":-1,"to":0,"kind":"start","session":0,"hash":"0000000000000000"})"),
            "line 2: action: missing");
}

}  // namespace
}  // namespace cuvtrack::network
