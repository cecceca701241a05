#include "harness/network/strict_json.h"

#include <algorithm>
#include <cmath>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

namespace cuvtrack::network {

using nlohmann::json;

namespace {

// Tracks where the parser is, so that a duplicate key can be reported by its field path.
// The path is assembled only on error: building it per value would cost O(depth²) on deeply
// nested (hostile) input.
class DuplicateKeyGuard {
 public:
  bool operator()(int /*depth*/, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
        frames_.push_back(Frame{.is_array = false, .index = 0, .key = {}, .keys = {}});
        break;
      case json::parse_event_t::array_start:
        frames_.push_back(Frame{.is_array = true, .index = 0, .key = {}, .keys = {}});
        break;
      case json::parse_event_t::key: {
        Frame& frame = frames_.back();
        frame.key = parsed.get<std::string>();
        if (!frame.keys.insert(frame.key).second) throw ScenarioError(CurrentPath(), "duplicate key");
        break;
      }
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        frames_.pop_back();
        ElementDone();
        break;
      case json::parse_event_t::value:
        ElementDone();
        break;
    }
    return true;
  }

 private:
  struct Frame {
    bool is_array = false;
    std::size_t index = 0;  // Of the array element being parsed.
    std::string key;        // Of the object member being parsed.
    std::set<std::string> keys;
  };

  // Path of the value being parsed in the innermost container: a.b[2].c
  [[nodiscard]] std::string CurrentPath() const {
    std::string path;
    for (const Frame& frame : frames_) {
      path = frame.is_array ? path + "[" + std::to_string(frame.index) + "]" : json_fields::Join(path, frame.key);
    }
    return path;
  }

  void ElementDone() {
    if (!frames_.empty() && frames_.back().is_array) ++frames_.back().index;
  }

  std::vector<Frame> frames_;
};

// nlohmann's messages start with "[json.exception.parse_error.101] "; the tag means nothing
// to a user.
std::string WithoutExceptionTag(const char* what) {
  const std::string message = what;
  const std::size_t end = message.find("] ");
  return message.rfind("[json.exception.", 0) == 0 && end != std::string::npos ? message.substr(end + 2) : message;
}

}  // namespace

json ParseStrictJson(std::string_view text) {
  try {
    return json::parse(text.begin(), text.end(), DuplicateKeyGuard{});
  } catch (const json::exception& e) {
    // Syntax errors (parse_error) and numbers beyond double range (out_of_range.406).
    throw ScenarioError("", "invalid JSON: " + WithoutExceptionTag(e.what()));
  }
}

std::string ReadTextFile(const std::string& path) { return io::ReadInputFile(path); }

namespace json_fields {

std::string Join(const std::string& where, std::string_view key) {
  return where.empty() ? std::string(key) : where + "." + std::string(key);
}

void CheckKeys(const json& object, std::span<const std::string_view> allowed, const std::string& where) {
  for (const auto& [key, value] : object.items()) {
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      throw ScenarioError(Join(where, key), "unknown key");
    }
  }
}

const json& Require(const json& object, const char* key, const std::string& where) {
  const auto it = object.find(key);
  if (it == object.end()) throw ScenarioError(Join(where, key), "missing");
  return *it;
}

double Number(const json& value, const std::string& field) {
  if (!value.is_number()) throw ScenarioError(field, "not a number");
  const double x = value.get<double>();
  if (!std::isfinite(x)) throw ScenarioError(field, "not finite");
  return x;
}

double NonNegative(const json& value, const std::string& field) {
  const double x = Number(value, field);
  if (x < 0.0) throw ScenarioError(field, "must be >= 0");
  return x;
}

int Integer(const json& value, const std::string& field, int lo, int hi) {
  if (!value.is_number_integer()) throw ScenarioError(field, "not an integer");
  // Unsigned values above INT64_MAX must not wrap to negative ones.
  const bool too_big = value.is_number_unsigned() && value.get<std::uint64_t>() > static_cast<std::uint64_t>(hi);
  const auto x = too_big ? std::int64_t{hi} + 1 : value.get<std::int64_t>();
  if (x < lo || x > hi) throw ScenarioError(field, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return static_cast<int>(x);
}

geometry::Vec2 Point(const json& value, const std::string& field) {
  if (!value.is_array() || value.size() != 2) throw ScenarioError(field, "not an [x, y] pair");
  return {Number(value[0], field + "[0]"), Number(value[1], field + "[1]")};
}

std::pair<double, double> Range(const json& value, const std::string& field) {
  if (!value.is_array() || value.size() != 2) throw ScenarioError(field, "not a [min, max] pair");
  const double lo = NonNegative(value[0], field + "[0]");
  const double hi = NonNegative(value[1], field + "[1]");
  if (lo > hi) throw ScenarioError(field, "min > max");
  return {lo, hi};
}

std::size_t Choice(const json& value, std::span<const std::string_view> names, const std::string& field) {
  if (!value.is_string()) throw ScenarioError(field, "not a string");
  const std::string text = value.get<std::string>();
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (names[k] == text) return k;
  }
  std::string expected;
  for (const std::string_view n : names) {
    if (!expected.empty()) expected += ", ";
    expected += n;
  }
  throw ScenarioError(field, "unknown value \"" + text + "\" (expected one of " + expected + ")");
}

double Positive(const json& value, const std::string& field) {
  const double x = Number(value, field);
  if (x <= 0.0) throw ScenarioError(field, "must be > 0");
  return x;
}

}  // namespace json_fields
}  // namespace cuvtrack::network
