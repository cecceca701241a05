#include "harness/cli/json_input.h"


#include "harness/io/input_file.h"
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

std::string AllowedKeys(std::span<const std::string_view> allowed) {
  std::string list;
  for (const std::string_view key : allowed) list += (list.empty() ? "" : ", ") + std::string(key);
  return list;
}

}  // namespace

std::string MemberPath(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

std::string IndexPath(const std::string& parent, std::size_t index) {
  return parent + "[" + std::to_string(index) + "]";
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
  if (path == "-") return io::ReadInputStream(std::cin, InputName(path));
  return io::ReadInputFile(path);
}

}  // namespace cuvtrack::cli
