#include "turtlebot3/flight_recorder.h"

#include <filesystem>
#include <stdexcept>

#include "onboard/recording_line.h"

namespace cuvtrack::tb3 {

std::string RecordPartPath(const std::string& directory, int robot, int part) {
  return (std::filesystem::path(directory) / ("robot_" + std::to_string(robot) + ".part" + std::to_string(part) + ".jsonl")).string();
}

FlightRecorder::FlightRecorder(std::string directory, int robot, int team, nlohmann::json scenario, RecorderLimits limits)
    : directory_(std::move(directory)), robot_(robot), team_(team), scenario_(std::move(scenario)), limits_(limits) {
  if (limits_.part_bytes < 4096 || limits_.max_bytes < limits_.part_bytes) {
    throw std::invalid_argument("flight recorder: need 4096 <= part_bytes <= max_bytes");
  }
  std::error_code ec;
  std::filesystem::create_directories(directory_, ec);
  if (ec) throw std::runtime_error("flight recorder: cannot create " + directory_ + ": " + ec.message());
  // The parts of an earlier run would be merged with this one's.
  for (int k = 0; std::filesystem::remove(RecordPartPath(directory_, robot_, k), ec); ++k) {
  }
  OpenPart(Header(0));
  if (file_ == nullptr) throw std::runtime_error("flight recorder: cannot write " + RecordPartPath(directory_, robot_, 0));
}

FlightRecorder::~FlightRecorder() {
  if (file_ != nullptr) std::fclose(file_);
}

std::string FlightRecorder::Header(int part) const {
  nlohmann::json header;
  header["recorded_run"] = {{"robot", robot_}, {"team", team_}, {"part", part}, {"first_index", next_index_}};
  header["scenario"] = scenario_;
  return onboard::FormatRecordedHeader(std::move(header));
}

void FlightRecorder::OpenPart(const std::string& header) {
  if (file_ != nullptr) std::fclose(file_);
  ++part_;
  part_index_ = 0;
  part_bytes_ = 0;
  file_ = std::fopen(RecordPartPath(directory_, robot_, part_).c_str(), "wb");
  if (file_ == nullptr) {
    failed_ = true;
    return;
  }
  Write(header);
}

void FlightRecorder::Write(const std::string& line) {
  const auto size = static_cast<std::int64_t>(line.size() + 1);
  if (std::fwrite(line.data(), 1, line.size(), file_) != line.size() || std::fputc('\n', file_) == EOF || std::fflush(file_) != 0) {
    failed_ = true;
  }
  part_bytes_ += size;
  total_bytes_ += size;
}

void FlightRecorder::OnEvent(const messages::Message& input, std::span<const Bytes> sent, const AgentPort& port, bool epoch_finished) {
  if (truncated_ || failed_) return;
  onboard::RecordedEvent event;
  event.bytes = messages::Encode(input);
  event.sent.assign(sent.begin(), sent.end());
  if (epoch_finished && port.robot_agent() != nullptr) event.epoch_end = onboard::EpochEndOf(*port.robot_agent());
  onboard::TraceEntry entry{.index = part_index_, .action = onboard::Action::kDeliver, .from = input.from, .to = input.to,
                            .kind = input.kind, .session = input.session, .hash = messages::PayloadHash(input)};
  std::string line = onboard::FormatTraceEntry(entry, event);
  auto size = static_cast<std::int64_t>(line.size() + 1);
  const bool rotate = part_index_ > 0 && part_bytes_ + size > limits_.part_bytes;
  std::string header;
  if (rotate) {
    header = Header(part_ + 1);
    entry.index = 0;
    line = onboard::FormatTraceEntry(entry, event);
    size = static_cast<std::int64_t>(line.size() + header.size() + 2);
  }
  if (total_bytes_ + size > limits_.max_bytes) {
    truncated_ = true;
    return;
  }
  if (rotate) {
    OpenPart(header);
    if (failed_) return;
  }
  Write(line);
  ++part_index_;
  ++next_index_;
}

}  // namespace cuvtrack::tb3
