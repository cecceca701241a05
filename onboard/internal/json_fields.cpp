#include "onboard/internal/json_fields.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "onboard/team_file.h"

namespace cuvtrack::onboard::internal {

using nlohmann::json;

void FailAt(const std::string& field, const std::string& problem) { throw TeamFileError(field + ": " + problem); }

json ParseJsonWithoutRepeats(std::string_view text) {
  std::vector<std::set<std::string>> open;
  std::string repeated;
  const json::parser_callback_t check = [&](int /*depth*/, json::parse_event_t event, json& parsed) {
    if (event == json::parse_event_t::object_start) open.emplace_back();
    if (event == json::parse_event_t::object_end && !open.empty()) open.pop_back();
    if (event == json::parse_event_t::key && !open.empty() && !open.back().insert(parsed.get<std::string>()).second && repeated.empty()) {
      repeated = parsed.get<std::string>();
    }
    return true;
  };
  json value;
  try {
    value = json::parse(text.begin(), text.end(), check);
  } catch (const json::exception& e) {
    FailAt("team file", std::string("not valid JSON (") + e.what() + ")");
  }
  if (!repeated.empty()) FailAt(repeated, "repeated key");
  return value;
}

Fields::Fields(const json& object, std::string where, std::initializer_list<std::string_view> keys)
    : object_(object), where_(std::move(where)) {
  if (!object_.is_object()) FailAt(where_.empty() ? "team file" : where_, "not a JSON object");
  for (const auto& [key, value] : object_.items()) {
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) FailAt(name(key), "unknown key");
  }
  for (const std::string_view key : keys) {
    if (!object_.contains(key)) FailAt(name(key), "missing");
  }
}

const json& Fields::at(std::string_view key) const { return object_.at(std::string(key)); }

std::string Fields::name(std::string_view key) const { return where_.empty() ? std::string(key) : where_ + "." + std::string(key); }

double Fields::Number(std::string_view key) const {
  const json& v = at(key);
  if (!v.is_number()) FailAt(name(key), "not a number");
  const double x = v.get<double>();
  if (!std::isfinite(x)) FailAt(name(key), "not finite");
  return x;
}

double Fields::Positive(std::string_view key) const {
  const double x = Number(key);
  if (!(x > 0.0)) FailAt(name(key), "must be > 0");
  return x;
}

double Fields::NonNegative(std::string_view key) const {
  const double x = Number(key);
  if (x < 0.0) FailAt(name(key), "must be >= 0");
  return x;
}

double Fields::Probability(std::string_view key) const {
  const double x = Number(key);
  if (x < 0.0 || x > 1.0) FailAt(name(key), "must lie in [0, 1]");
  return x;
}

int Fields::Integer(std::string_view key, int low, int high) const {
  const json& v = at(key);
  if (!v.is_number_integer()) FailAt(name(key), "not an integer");
  const bool below = v.is_number_unsigned() ? false : v.get<std::int64_t>() < low;
  const bool above = v.is_number_unsigned() ? v.get<std::uint64_t>() > static_cast<std::uint64_t>(high) : v.get<std::int64_t>() > high;
  if (below || above) FailAt(name(key), "must lie in [" + std::to_string(low) + ", " + std::to_string(high) + "]");
  return static_cast<int>(v.get<std::int64_t>());
}

bool Fields::Boolean(std::string_view key) const {
  const json& v = at(key);
  if (!v.is_boolean()) FailAt(name(key), "not true or false");
  return v.get<bool>();
}

std::string Fields::String(std::string_view key) const {
  const json& v = at(key);
  if (!v.is_string()) FailAt(name(key), "not a string");
  return v.get<std::string>();
}

std::vector<double> Fields::Numbers(std::string_view key) const {
  const json& v = at(key);
  if (!v.is_array()) FailAt(name(key), "not an array");
  std::vector<double> out;
  for (const json& x : v) {
    if (!x.is_number() || !std::isfinite(x.get<double>())) FailAt(name(key), "not an array of finite numbers");
    out.push_back(x.get<double>());
  }
  return out;
}

geometry::Vec2 Fields::Point(std::string_view key) const { return PointOf(at(key), name(key)); }

geometry::Vec2 PointOf(const json& value, const std::string& name) {
  if (!value.is_array() || value.size() != 2 || !value[0].is_number() || !value[1].is_number()) FailAt(name, "not a point [x, y]");
  const geometry::Vec2 p(value[0].get<double>(), value[1].get<double>());
  if (!p.allFinite()) FailAt(name, "not finite");
  return p;
}

}  // namespace cuvtrack::onboard::internal
