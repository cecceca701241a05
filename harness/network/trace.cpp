#include "harness/network/trace.h"

#include <bit>
#include <charconv>
#include <cinttypes>
#include <cstdio>
#include <stdexcept>

#include "core/messages/message.h"
#include "harness/network/strict_json.h"

namespace cuvtrack::network {
namespace {

[[noreturn]] void Fail(std::size_t line, const std::string& field, const std::string& problem) {
  throw ScenarioError("line " + std::to_string(line) + (field.empty() ? "" : ": " + field), problem);
}

std::int64_t IntField(const nlohmann::json& object, const char* name, std::size_t line) {
  const auto it = object.find(name);
  if (it == object.end()) Fail(line, name, "missing");
  if (!it->is_number_integer()) Fail(line, name, "not an integer");
  // Above 2^63 - 1 an unsigned value would wrap to a negative one: refused, not read.
  if (it->is_number_unsigned() && it->get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX)) Fail(line, name, "out of range");
  return it->get<std::int64_t>();
}

std::string StringField(const nlohmann::json& object, const char* name, std::size_t line) {
  const auto it = object.find(name);
  if (it == object.end()) Fail(line, name, "missing");
  if (!it->is_string()) Fail(line, name, "not a string");
  return it->get<std::string>();
}

int Checked32(std::int64_t value, const char* name, std::size_t line) {
  if (value < INT32_MIN || value > INT32_MAX) Fail(line, name, "out of range");
  return static_cast<int>(value);
}

std::uint64_t Hex64Field(const nlohmann::json& object, const char* name, std::size_t line) {
  const std::string hex = StringField(object, name, line);
  std::uint64_t value = 0;
  const auto [ptr, ec] = std::from_chars(hex.data(), hex.data() + hex.size(), value, 16);
  if (hex.size() != 16 || ec != std::errc() || ptr != hex.data() + hex.size()) Fail(line, name, "not 16 hex digits");
  return value;
}

std::vector<std::uint8_t> BytesOf(const nlohmann::json& value, const char* name, std::size_t line) {
  if (!value.is_string()) Fail(line, name, "not a string");
  std::optional<std::vector<std::uint8_t>> bytes = ParseHexBytes(value.get<std::string>());
  if (!bytes) Fail(line, name, "not an even number of hex digits");
  return std::move(*bytes);
}

RecordedEvent ParseRecorded(const nlohmann::json& object, std::size_t line) {
  RecordedEvent r;
  const auto bytes = object.find("bytes");
  if (bytes == object.end()) Fail(line, "bytes", "missing");
  r.bytes = BytesOf(*bytes, "bytes", line);
  const auto sent = object.find("sent");
  if (sent == object.end()) Fail(line, "sent", "missing");
  if (!sent->is_array()) Fail(line, "sent", "not an array");
  for (const nlohmann::json& m : *sent) r.sent.push_back(BytesOf(m, "sent", line));
  const auto end = object.find("epoch_end");
  if (end != object.end()) {
    if (!end->is_object()) Fail(line, "epoch_end", "not an object");
    EpochEnd e;
    e.epoch = Checked32(IntField(*end, "epoch", line), "epoch_end.epoch", line);
    e.velocity_x = Hex64Field(*end, "velocity_x", line);
    e.velocity_y = Hex64Field(*end, "velocity_y", line);
    e.mode = Checked32(IntField(*end, "mode", line), "epoch_end.mode", line);
    e.particles = IntField(*end, "particles", line);
    e.weights = Hex64Field(*end, "weights", line);
    r.epoch_end = e;
  }
  return r;
}

TraceEntry ParseEntry(const nlohmann::json& object, std::size_t line) {
  if (!object.is_object()) Fail(line, "", "not a JSON object");
  TraceEntry e;
  e.index = IntField(object, "index", line);
  const std::optional<Action> action = ActionFromName(StringField(object, "action", line));
  if (!action) Fail(line, "action", "unknown action");
  e.action = *action;
  e.from = Checked32(IntField(object, "from", line), "from", line);
  e.to = Checked32(IntField(object, "to", line), "to", line);
  const std::optional<messages::Kind> kind = messages::KindFromName(StringField(object, "kind", line));
  if (!kind) Fail(line, "kind", "unknown kind");
  e.kind = *kind;
  e.session = Checked32(IntField(object, "session", line), "session", line);
  e.hash = Hex64Field(object, "hash", line);
  return e;
}

}  // namespace

std::string FormatTrace(nlohmann::json header, std::span<const TraceEntry> entries) {
  header["cuv_trace"] = kTraceVersion;
  std::string text = header.dump() + "\n";
  for (const TraceEntry& e : entries) text += FormatTraceEntry(e) + "\n";
  return text;
}

std::vector<Step> TraceFile::Schedule() const {
  std::vector<Step> schedule;
  schedule.reserve(entries.size());
  for (const TraceEntry& e : entries) schedule.push_back(Step{ChannelKey{e.from, e.to}, e.action});
  return schedule;
}

TraceFile ParseTrace(std::string_view text) {
  TraceFile file;
  std::int64_t version = 0;
  std::size_t line_number = 0;
  std::size_t position = 0;
  while (position < text.size()) {
    std::size_t end = text.find('\n', position);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(position, end - position);
    position = end + 1;
    ++line_number;
    if (line.empty()) continue;
    nlohmann::json object;
    try {
      object = ParseStrictJson(line);
    } catch (const ScenarioError& e) {
      // Malformed JSON, a number beyond double range (1e400), a repeated key.
      const std::string problem = e.problem().rfind("invalid JSON: ", 0) == 0 ? e.problem().substr(14) : e.problem();
      Fail(line_number, e.field(), e.field().empty() ? "not valid JSON (" + problem + ")" : problem);
    }
    if (line_number == 1) {
      if (!object.is_object()) Fail(1, "", "the header is not a JSON object");
      version = IntField(object, "cuv_trace", 1);
      if (version != kTraceVersion && version != kRecordedTraceVersion) Fail(1, "cuv_trace", "unsupported trace version");
      file.header = std::move(object);
      continue;
    }
    TraceEntry entry = ParseEntry(object, line_number);
    if (entry.index != static_cast<std::int64_t>(file.entries.size())) Fail(line_number, "index", "out of sequence");
    file.entries.push_back(entry);
    if (version == kRecordedTraceVersion) file.recorded.push_back(ParseRecorded(object, line_number));
  }
  if (line_number == 0) Fail(1, "", "empty trace");
  return file;
}

std::string FormatSchedule(std::span<const Step> schedule) {
  std::string text;
  for (const Step& s : schedule) {
    if (!text.empty()) text += ' ';
    const std::string link = s.channel.from == messages::kDriverId ? "start>" + std::to_string(s.channel.to)
                                                                     : std::to_string(s.channel.from) + ">" + std::to_string(s.channel.to);
    text += s.action == Action::kDeliver ? link : std::string(ActionName(s.action)) + "(" + link + ")";
  }
  return text;
}

}  // namespace cuvtrack::network
