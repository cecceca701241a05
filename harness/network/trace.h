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
///
/// Version 2 (a recorded run, turtlebot3/flight_recorder.h) is version 1 plus, on every line,
/// what a robot did with the event: `bytes` (messages::Encode of the message handed to the
/// agent, hex), `sent` (the encoded messages it sent in response, in order) and, when the
/// event finished an epoch, `epoch_end` (motion command and particle weights, bit patterns).
///
///   {"index":4,...,"hash":"…","bytes":"01…","sent":["02…"],"epoch_end":{"epoch":0,...}}

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "harness/network/world.h"
#include "onboard/recording_line.h"

namespace cuvtrack::network {

// The line format is the robots' (onboard/recording_line.h); the harness adds whole files.
using onboard::EpochEnd;
using onboard::FormatRecordedHeader;
using onboard::FormatTraceEntry;
using onboard::HashParticles;
using onboard::HexBytes;
using onboard::kRecordedTraceVersion;
using onboard::kTraceVersion;
using onboard::ParseHexBytes;
using onboard::RecordedEvent;

/// A whole trace file: the header (its "cuv_trace" field is set here) and the entries.
[[nodiscard]] std::string FormatTrace(nlohmann::json header, std::span<const TraceEntry> entries);

/// A parsed trace file.
struct TraceFile {
  nlohmann::json header;
  std::vector<TraceEntry> entries;
  /// Version 2 only: entries[k]'s recorded event at k; empty for a harness trace.
  std::vector<RecordedEvent> recorded;
  /// The schedule the entries encode.
  [[nodiscard]] std::vector<Step> Schedule() const;
};

/// Parses a trace file (version 1 or 2). Throws ScenarioError (an std::invalid_argument)
/// "line N: <field>: <problem>" on malformed JSON, a missing or mistyped field, an unknown
/// kind or action, a wrong version, or indices out of sequence.
[[nodiscard]] TraceFile ParseTrace(std::string_view text);

/// A schedule for people: "start>0 0>1 drop(1>2) ..." (start>N: the harness starts robot N).
[[nodiscard]] std::string FormatSchedule(std::span<const Step> schedule);

}  // namespace cuvtrack::network
