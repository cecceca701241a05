#pragma once
/// @file
/// Strict reading of JSON input files (scenarios of `cuv explore`, `cuv run` and `cuv sweep`):
/// duplicate keys, unknown keys, missing keys and mistyped values are errors that name the
/// field ("robots.sigma[1]: must be >= 0"), never silently resolved or defaulted.

#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include <nlohmann/json.hpp>

#include "core/geometry/types.h"

namespace cuvtrack::network {

/// Bad scenario input; what() is "<field>: <problem>" (just the problem when field is empty).
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(const std::string& field, const std::string& problem);
};

/// Parses JSON text; a syntax error, a number beyond double range or a duplicate key (which
/// parsers resolve in different ways) is a ScenarioError.
[[nodiscard]] nlohmann::json ParseStrictJson(std::string_view text);

/// The whole file at `path`. Throws ScenarioError(path, "cannot be read").
[[nodiscard]] std::string ReadTextFile(const std::string& path);

/// Readers of one field each: `field` is the dotted path used in the error message.
namespace json_fields {

/// "where.key", or "key" at the top level.
[[nodiscard]] std::string Join(const std::string& where, std::string_view key);
/// Throws "unknown key" for the first key of `object` not in `allowed`.
void CheckKeys(const nlohmann::json& object, std::span<const std::string_view> allowed, const std::string& where);
/// object[key], or "missing".
[[nodiscard]] const nlohmann::json& Require(const nlohmann::json& object, const char* key, const std::string& where);
/// A finite number.
[[nodiscard]] double Number(const nlohmann::json& value, const std::string& field);
/// A finite number ≥ 0.
[[nodiscard]] double NonNegative(const nlohmann::json& value, const std::string& field);
/// A finite number > 0.
[[nodiscard]] double Positive(const nlohmann::json& value, const std::string& field);
/// An integer in [0, 1000000].
[[nodiscard]] int Integer(const nlohmann::json& value, const std::string& field);
/// An [x, y] pair of finite numbers.
[[nodiscard]] geometry::Vec2 Point(const nlohmann::json& value, const std::string& field);
/// A [min, max] pair with 0 ≤ min ≤ max.
[[nodiscard]] std::pair<double, double> Range(const nlohmann::json& value, const std::string& field);
/// The index of the string value in `names`, or "unknown value … (expected one of …)".
[[nodiscard]] std::size_t Choice(const nlohmann::json& value, std::span<const std::string_view> names,
                                 const std::string& field);

}  // namespace json_fields
}  // namespace cuvtrack::network
