#pragma once
/// @file
/// Trace files: a header object, then one JSON object per step, one per line.
///
///   {"cuv_trace":1,"scenario":{...},"strategy":"random","seed":7,"schedule_index":3,...}
///   {"index":0,"action":"deliver","from":-1,"to":0,"kind":"start","session":0,"hash":"…"}
///   ...
///
/// `hash` is messages::PayloadHash as 16 hex digits; `from` = -1 is the harness (start
/// events). The (action, from, to) of the lines is the schedule that replays the run; the
/// rest is what the replay must reproduce. Output is byte-stable: fixed key order, no
/// wall-clock values.

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "harness/network/world.h"

namespace cuvtrack::network {

/// Version written into the header's "cuv_trace" field and required when reading.
inline constexpr int kTraceVersion = 1;

/// One trace line without the newline.
[[nodiscard]] std::string FormatTraceEntry(const TraceEntry& entry);

/// A whole trace file: the header (its "cuv_trace" field is set here) and the entries.
[[nodiscard]] std::string FormatTrace(nlohmann::json header, std::span<const TraceEntry> entries);

/// A parsed trace file.
struct TraceFile {
  nlohmann::json header;
  std::vector<TraceEntry> entries;
  /// The schedule the entries encode.
  [[nodiscard]] std::vector<Step> Schedule() const;
};

/// Parses a trace file. Throws ScenarioError (an std::invalid_argument) "line N: <field>: <problem>" on
/// malformed JSON, a missing or mistyped field, an unknown kind or action, a wrong version,
/// or indices out of sequence.
[[nodiscard]] TraceFile ParseTrace(std::string_view text);

/// A schedule for people: "start>0 0>1 drop(1>2) ..." (start>N: the harness starts robot N).
[[nodiscard]] std::string FormatSchedule(std::span<const Step> schedule);

}  // namespace cuvtrack::network
