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
#include "harness/io/input_error.h"
#include "harness/io/input_file.h"

namespace cuvtrack::network {

/// Bad scenario input: the harness's one input-error type (io::InputError), under the name
/// the scenario readers use. what() is "<field>: <problem>" (the problem alone without field).
using ScenarioError = io::InputError;

/// The one strict JSON reader of the tool (scenarios, traces, `cuv cells`, `cuv ospa`).
/// Throws InputError on a syntax error or a number beyond double range (field empty,
/// "invalid JSON: ..."), and on a repeated key in any object (field = the key's path, e.g.
/// `robots[1].sigma`, "duplicate key"): nlohmann::json keeps the last of repeated keys,
/// other parsers the first, so such a file means different things to different tools.
[[nodiscard]] nlohmann::json ParseStrictJson(std::string_view text);

/// The whole file at `path`, which must be a regular file within io::kMaxInputBytes
/// (io::ReadInputFile). Throws ScenarioError(path, why).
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
/// An integer in [lo, hi] (by default [0, 1000000]); the error message states the bound that
/// applies to this field, so callers with a tighter limit pass it here.
[[nodiscard]] int Integer(const nlohmann::json& value, const std::string& field, int lo = 0, int hi = 1'000'000);
/// An [x, y] pair of finite numbers.
[[nodiscard]] geometry::Vec2 Point(const nlohmann::json& value, const std::string& field);
/// A [min, max] pair with 0 ≤ min ≤ max.
[[nodiscard]] std::pair<double, double> Range(const nlohmann::json& value, const std::string& field);
/// The index of the string value in `names`, or "unknown value … (expected one of …)".
[[nodiscard]] std::size_t Choice(const nlohmann::json& value, std::span<const std::string_view> names,
                                 const std::string& field);

}  // namespace json_fields
}  // namespace cuvtrack::network
