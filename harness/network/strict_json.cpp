#include "harness/network/strict_json.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

namespace cuvtrack::network {

using nlohmann::json;

ScenarioError::ScenarioError(const std::string& field, const std::string& problem)
    : std::runtime_error(field.empty() ? problem : field + ": " + problem) {}

// Rejects duplicate keys, which JSON parsers silently resolve in different ways.
json ParseStrictJson(std::string_view text) {
  std::vector<std::set<std::string>> open;
  std::string duplicate;
  const json::parser_callback_t callback = [&open, &duplicate](int, json::parse_event_t event, json& parsed) {
    if (event == json::parse_event_t::object_start) open.emplace_back();
    if (event == json::parse_event_t::object_end && !open.empty()) open.pop_back();
    if (event == json::parse_event_t::key && !open.empty() && !open.back().insert(parsed.get<std::string>()).second &&
        duplicate.empty()) {
      duplicate = parsed.get<std::string>();
    }
    return true;
  };
  json document;
  try {
    document = json::parse(text, callback);
  } catch (const json::parse_error& e) {
    throw ScenarioError("", std::string("not valid JSON (") + e.what() + ")");
  } catch (const json::out_of_range& e) {  // e.g. a number literal that overflows a double
    throw ScenarioError("", std::string("not valid JSON (") + e.what() + ")");
  }
  if (!duplicate.empty()) throw ScenarioError(duplicate, "duplicate key");
  return document;
}

std::string ReadTextFile(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw ScenarioError(path, "cannot be read");
  std::stringstream text;
  text << file.rdbuf();
  if (file.bad()) throw ScenarioError(path, "cannot be read");
  return text.str();
}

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

int Integer(const json& value, const std::string& field) {
  if (!value.is_number_integer()) throw ScenarioError(field, "not an integer");
  const auto x = value.get<std::int64_t>();
  if (x < 0 || x > 1'000'000) throw ScenarioError(field, "must be in [0, 1000000]");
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
