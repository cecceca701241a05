#include "harness/cli/json_input.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <set>
#include <utility>
#include <vector>

namespace cuvtrack::cli {
namespace {

using nlohmann::json;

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
        if (!frame.keys.insert(frame.key).second) throw InputError(CurrentPath(), "duplicate key");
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

  // Path of the value being parsed in the innermost container.
  [[nodiscard]] std::string CurrentPath() const {
    std::string path;
    for (const Frame& frame : frames_) path = frame.is_array ? IndexPath(path, frame.index) : MemberPath(path, frame.key);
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

std::string AllowedKeys(std::span<const std::string_view> allowed) {
  std::string list;
  for (const std::string_view key : allowed) list += (list.empty() ? "" : ", ") + std::string(key);
  return list;
}

std::string ReadAll(std::istream& in) {
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

InputError::InputError(std::string field, std::string problem)
    : std::runtime_error(field.empty() ? problem : field + ": " + problem),
      field_(std::move(field)),
      problem_(std::move(problem)) {}

std::string MemberPath(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

std::string IndexPath(const std::string& parent, std::size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

json ParseStrictJson(std::string_view text) {
  try {
    return json::parse(text.begin(), text.end(), DuplicateKeyGuard{});
  } catch (const json::exception& e) {
    // Syntax errors (parse_error) and numbers beyond double range (out_of_range.406).
    throw InputError("", "invalid JSON: " + WithoutExceptionTag(e.what()));
  }
}

std::string JsonTypeName(const json& value) {
  if (value.is_number()) return "a number";
  if (value.is_boolean()) return "a boolean";
  if (value.is_string()) return "a string";
  if (value.is_array()) return "an array";
  if (value.is_object()) return "an object";
  return "null";
}

void RequireObject(const json& value, const std::string& path, std::span<const std::string_view> allowed) {
  if (!value.is_object()) throw InputError(path, "expected an object, got " + JsonTypeName(value));
  for (const auto& [key, member] : value.items()) {
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      throw InputError(MemberPath(path, key), "unknown key (allowed: " + AllowedKeys(allowed) + ")");
    }
  }
}

const json& RequireMember(const json& object, std::string_view key, const std::string& path) {
  const auto it = object.find(key);
  if (it == object.end()) throw InputError(MemberPath(path, key), "missing");
  return *it;
}

const json* OptionalMember(const json& object, std::string_view key) {
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

double RequireFiniteNumber(const json& value, const std::string& path) {
  if (!value.is_number()) throw InputError(path, "expected a number, got " + JsonTypeName(value));
  const double number = value.get<double>();
  if (!std::isfinite(number)) throw InputError(path, "not a finite number");
  return number;
}

const json& RequireArray(const json& value, const std::string& path) {
  if (!value.is_array()) throw InputError(path, "expected an array, got " + JsonTypeName(value));
  return value;
}

geometry::Vec2 RequirePoint(const json& value, const std::string& path) {
  if (!value.is_array() || value.size() != 2) {
    throw InputError(path, "expected a point [x, y], got " +
                               (value.is_array() ? "an array of " + std::to_string(value.size()) : JsonTypeName(value)));
  }
  return {RequireFiniteNumber(value[0], IndexPath(path, 0)), RequireFiniteNumber(value[1], IndexPath(path, 1))};
}

std::string InputName(const std::string& path) { return path == "-" ? "<stdin>" : path; }

std::string ReadInputText(const std::string& path) {
  if (path == "-") {
    std::string text = ReadAll(std::cin);
    if (std::cin.bad()) throw InputError(InputName(path), "cannot read");
    return text;
  }
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "cannot read: is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, std::string("cannot open: ") + std::strerror(errno));
  std::string text = ReadAll(in);
  if (in.bad()) throw InputError(path, std::string("cannot read: ") + std::strerror(errno));
  return text;
}

}  // namespace cuvtrack::cli
