#pragma once
/// @file
/// The lines of a trace, as a robot's flight recorder writes them and the harness reads them
/// (harness/network/trace.h parses them and adds the harness's own header fields). One
/// vocabulary for both sides: what a step did (Action), its record (TraceEntry) and, in a
/// recording (version 2), what the robot did with the event (RecordedEvent).
///
///   {"index":0,"action":"deliver","from":-1,"to":0,"kind":"start","session":0,"hash":"…"}
///   {"index":4,...,"hash":"…","bytes":"01…","sent":["02…"],"epoch_end":{"epoch":0,...}}
///
/// Output is byte-stable: fixed key order, no wall-clock values.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/messages/message.h"

namespace cuvtrack::robot {
class RobotAgent;
}

namespace cuvtrack::onboard {

/// Version written into the header's "cuv_trace" field of a harness trace.
inline constexpr int kTraceVersion = 1;
/// Version of a recorded run (every entry carries a RecordedEvent). Readers accept both.
inline constexpr int kRecordedTraceVersion = 2;

/// What a step does to the head message of its channel. Only kDeliver happens without faults;
/// a robot's recording holds only deliveries.
enum class Action : std::uint8_t {
  kDeliver = 0,    ///< Hand the head to its receiver.
  kDrop = 1,       ///< Discard the head (fault).
  kDuplicate = 2,  ///< Hand a copy of the head to its receiver and keep the head (fault).
  kDelay = 3,      ///< Move the head behind the other messages of its channel (fault).
  kLate = 4,       ///< Park the head until the run has moved on (fault).
  kTimer = 5,      ///< Fire a robot's retransmission timer now.
};

/// "deliver", "drop", "dup", "delay", "late", "timer".
[[nodiscard]] std::string_view ActionName(Action action);
/// The Action with that name, or nullopt.
[[nodiscard]] std::optional<Action> ActionFromName(std::string_view name);

/// What a step did: the record that goes into a trace.
struct TraceEntry {
  std::int64_t index = 0;                        ///< Position in the run, from 0.
  Action action = Action::kDeliver;              ///< What the step did.
  int from = 0;                                  ///< Channel sender.
  int to = 0;                                    ///< Channel receiver.
  messages::Kind kind = messages::Kind::kStart;  ///< Kind of the message acted on.
  int session = 0;                               ///< Its session.
  std::uint64_t hash = 0;                        ///< messages::PayloadHash of the message acted on.
  [[nodiscard]] bool operator==(const TraceEntry&) const = default;
};

/// What a robot reported at the end of an epoch, bit for bit: velocity components and the
/// particle weights as their IEEE-754 bit patterns (the weights as one hash, HashParticles).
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

/// What the recorder writes at the end of an epoch: the command and particles of `agent`.
[[nodiscard]] EpochEnd EpochEndOf(const robot::RobotAgent& agent);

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

}  // namespace cuvtrack::onboard
