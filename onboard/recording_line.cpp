#include "onboard/recording_line.h"

#include <array>
#include <bit>
#include <charconv>
#include <cinttypes>
#include <cstdio>

#include "core/robot/robot_agent.h"

namespace cuvtrack::onboard {
namespace {

constexpr std::array<std::string_view, 6> kActionNames = {"deliver", "drop", "dup", "delay", "late", "timer"};

std::string Hex16(std::uint64_t value) {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016" PRIx64, value);
  return buffer;
}

}  // namespace

std::string_view ActionName(Action action) { return kActionNames.at(static_cast<std::size_t>(action)); }

std::optional<Action> ActionFromName(std::string_view name) {
  for (std::size_t k = 0; k < kActionNames.size(); ++k) {
    if (kActionNames[k] == name) return static_cast<Action>(k);
  }
  return std::nullopt;
}

std::uint64_t HashParticles(std::span<const int> ids, std::span<const double> weights) {
  std::uint64_t h = 14695981039346656037ULL;
  const auto mix = [&h](std::uint64_t word) {
    for (int k = 0; k < 8; ++k) {
      h ^= (word >> (8 * k)) & 0xffU;
      h *= 1099511628211ULL;
    }
  };
  for (const int id : ids) mix(static_cast<std::uint64_t>(static_cast<std::int64_t>(id)));
  for (const double w : weights) mix(std::bit_cast<std::uint64_t>(w));
  return h;
}

EpochEnd EpochEndOf(const robot::RobotAgent& agent) {
  const robot::EpochOutput& o = agent.last_output();
  EpochEnd e;
  e.epoch = o.epoch;
  e.velocity_x = std::bit_cast<std::uint64_t>(o.command.velocity.x());
  e.velocity_y = std::bit_cast<std::uint64_t>(o.command.velocity.y());
  e.mode = static_cast<int>(o.command.mode);
  if (const agent::PhdAgent* phd = agent.phd()) {
    e.particles = static_cast<std::int64_t>(phd->particle_weights().size());
    e.weights = HashParticles(phd->particle_ids(), phd->particle_weights());
  } else {
    e.weights = HashParticles({}, {});
  }
  return e;
}

std::string HexBytes(std::span<const std::uint8_t> bytes) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string hex;
  hex.reserve(2 * bytes.size());
  for (const std::uint8_t b : bytes) {
    hex += kDigits[b >> 4];
    hex += kDigits[b & 0xfU];
  }
  return hex;
}

std::optional<std::vector<std::uint8_t>> ParseHexBytes(std::string_view hex) {
  if (hex.size() % 2 != 0) return std::nullopt;
  std::vector<std::uint8_t> bytes(hex.size() / 2);
  for (std::size_t k = 0; k < bytes.size(); ++k) {
    const auto [ptr, ec] = std::from_chars(hex.data() + 2 * k, hex.data() + 2 * k + 2, bytes[k], 16);
    if (ec != std::errc() || ptr != hex.data() + 2 * k + 2) return std::nullopt;
  }
  return bytes;
}

std::string FormatTraceEntry(const TraceEntry& entry, const RecordedEvent& recorded) {
  std::string line = FormatTraceEntry(entry);
  line.pop_back();  // the closing brace
  line += ",\"bytes\":\"" + HexBytes(recorded.bytes) + "\",\"sent\":[";
  for (std::size_t k = 0; k < recorded.sent.size(); ++k) line += (k == 0 ? "\"" : ",\"") + HexBytes(recorded.sent[k]) + "\"";
  line += "]";
  if (const std::optional<EpochEnd>& e = recorded.epoch_end) {
    line += ",\"epoch_end\":{\"epoch\":" + std::to_string(e->epoch) + ",\"velocity_x\":\"" + Hex16(e->velocity_x) +
            "\",\"velocity_y\":\"" + Hex16(e->velocity_y) + "\",\"mode\":" + std::to_string(e->mode) +
            ",\"particles\":" + std::to_string(e->particles) + ",\"weights\":\"" + Hex16(e->weights) + "\"}";
  }
  return line + "}";
}

std::string FormatRecordedHeader(nlohmann::json header) {
  header["cuv_trace"] = kRecordedTraceVersion;
  return header.dump();
}

std::string FormatTraceEntry(const TraceEntry& e) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer,
                "{\"index\":%" PRId64 ",\"action\":\"%s\",\"from\":%d,\"to\":%d,\"kind\":\"%s\",\"session\":%d,\"hash\":\"%016" PRIx64 "\"}",
                e.index, std::string(ActionName(e.action)).c_str(), e.from, e.to, std::string(messages::KindName(e.kind)).c_str(),
                e.session, e.hash);
  return buffer;
}

}  // namespace cuvtrack::onboard
