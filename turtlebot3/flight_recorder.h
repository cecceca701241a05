#pragma once
/// @file
/// The flight recorder of cuvtrack_node: every event the AgentPort hands to the agent, in
/// order, with what the agent did in response, as a recorded trace (onboard/recording_line.h,
/// version 2) that `cuv replay` re-runs in the virtual network bit for bit.
///
/// A tick is recorded as the kStart message that carries it (robot::EncodeTick: epoch,
/// q̂, ρ, scan), a message as its wire bytes and sender, the link layer's kReach report as the
/// message the port built. Each line also holds the bytes the agent sent and, when the event
/// finished an epoch, its motion command and a hash of its particle weights (bit patterns).
///
/// Files: <directory>/robot_<id>.part<k>.jsonl, k = 0, 1, …; each part starts with a header
/// {"cuv_trace":2,"recorded_run":{"robot":id,"team":n,"part":k,"first_index":i},"scenario":{…}}
/// and holds the entries i, i+1, … (renumbered from 0 inside the part, as every trace is). A
/// part is closed when the next line would take it past `part_bytes`; recording stops, and
/// `truncated()` turns true, when the next line would take all parts past `max_bytes` (the
/// beginning of a run is what a replay needs: agents have no snapshot to start from). Every
/// line is flushed to the kernel as it is written, so a killed node loses at most the event
/// being written. Starting a recorder removes that robot's parts of an earlier run.

#include <cstdint>
#include <cstdio>
#include <span>
#include <string>

#include <nlohmann/json.hpp>

#include "turtlebot3/agent_port.h"

namespace cuvtrack::tb3 {

/// Where and how much the recorder writes.
struct RecorderLimits {
  std::int64_t part_bytes = 8 << 20;  ///< A part is rotated before it exceeds this (≥ 4096).
  std::int64_t max_bytes = 64 << 20;  ///< All parts of one robot together (≥ part_bytes).
};

/// The name of robot `robot`'s part `part` in `directory`.
[[nodiscard]] std::string RecordPartPath(const std::string& directory, int robot, int part);

class FlightRecorder final : public EventObserver {
 public:
  /// Opens part 0 for robot `robot` of a team of `team` in `directory` (created if missing);
  /// `scenario` (the document the agent was built from: the team file, or a protocol
  /// scenario) goes into every header.
  /// Throws std::invalid_argument on bad limits, std::runtime_error when it cannot write.
  FlightRecorder(std::string directory, int robot, int team, nlohmann::json scenario, RecorderLimits limits);
  ~FlightRecorder() override;
  FlightRecorder(const FlightRecorder&) = delete;
  FlightRecorder& operator=(const FlightRecorder&) = delete;

  void OnEvent(const messages::Message& input, std::span<const Bytes> sent, const AgentPort& port, bool epoch_finished) override;

  /// Events recorded so far.
  [[nodiscard]] std::int64_t events() const { return next_index_; }
  /// Bytes written over all parts.
  [[nodiscard]] std::int64_t bytes() const { return total_bytes_; }
  /// Parts opened so far.
  [[nodiscard]] int parts() const { return part_ + 1; }
  /// True once max_bytes stopped the recording.
  [[nodiscard]] bool truncated() const { return truncated_; }
  /// True when a write failed (recording stopped; the node keeps running).
  [[nodiscard]] bool failed() const { return failed_; }

 private:
  [[nodiscard]] std::string Header(int part) const;
  void OpenPart(const std::string& header);
  void Write(const std::string& line);

  std::string directory_;
  int robot_;
  int team_;
  nlohmann::json scenario_;
  RecorderLimits limits_;
  std::FILE* file_ = nullptr;
  int part_ = -1;
  std::int64_t part_index_ = 0;   // entries in the current part
  std::int64_t next_index_ = 0;   // entries over all parts
  std::int64_t part_bytes_ = 0;
  std::int64_t total_bytes_ = 0;
  bool truncated_ = false;
  bool failed_ = false;
};

}  // namespace cuvtrack::tb3
