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

namespace cuvtrack::network {

/// Version written into the header's "cuv_trace" field of a harness trace.
inline constexpr int kTraceVersion = 1;
/// Version of a recorded run (every entry carries a RecordedEvent). Readers accept both.
inline constexpr int kRecordedTraceVersion = 2;

/// What a robot reported at the end of an epoch, bit for bit: velocity components and the
/// particle weights as their IEEE-754 bit patterns (the weights as one hash,
/// HashParticles).
struct EpochEnd {
  int epoch = 0;
  std::uint64_t velocity_x = 0;  ///< std::bit_cast<std::uint64_t>(u_x).
  std::uint64_t velocity_y = 0;  ///< std::bit_cast<std::uint64_t>(u_y).
  int mode = 0;                  ///< control::MotionMode as an integer.
  std::int64_t particles = 0;    ///< Number of particles held.
  std::uint64_t weights = 0;     ///< HashParticles of ids and weights.
  [[nodiscard]] bool operator==(const EpochEnd&) const = default;
};

/// FNV-1a over the particle ids and the bit patterns of their weights, in order.
[[nodiscard]] std::uint64_t HashParticles(std::span<const int> ids, std::span<const double> weights);

/// What a recording adds to a trace line: the event's message and the robot's response.
struct RecordedEvent {
  std::vector<std::uint8_t> bytes;              ///< messages::Encode of the message handed over.
  std::vector<std::vector<std::uint8_t>> sent;  ///< What the robot sent in response, encoded, in order.
  std::optional<EpochEnd> epoch_end;            ///< Set when the event finished an epoch.
  [[nodiscard]] bool operator==(const RecordedEvent&) const = default;
};

/// One trace line without the newline.
[[nodiscard]] std::string FormatTraceEntry(const TraceEntry& entry);
/// One line of a recorded trace (version 2) without the newline.
[[nodiscard]] std::string FormatTraceEntry(const TraceEntry& entry, const RecordedEvent& recorded);
/// The header line of a recorded trace (its "cuv_trace" field set to kRecordedTraceVersion).
[[nodiscard]] std::string FormatRecordedHeader(nlohmann::json header);
/// Lower-case hex of bytes, and back (nullopt unless an even number of hex digits).
[[nodiscard]] std::string HexBytes(std::span<const std::uint8_t> bytes);
[[nodiscard]] std::optional<std::vector<std::uint8_t>> ParseHexBytes(std::string_view hex);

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
