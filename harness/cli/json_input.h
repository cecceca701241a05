#pragma once
/// @file
/// Strict reading of JSON input files, shared by the `cuv` subcommands: repeated keys and
/// unknown keys are errors, numbers must be finite, and every error names the offending field
/// by its path (`robots[1].covariance`, `Y[3]`).

#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/geometry/types.h"
#include "harness/io/input_error.h"
#include "harness/network/strict_json.h"

namespace cuvtrack::cli {

/// Bad input, located by a field path such as `robots[1].covariance` (empty for the document
/// as a whole): the tool's one input-error type.
using InputError = io::InputError;

/// The path of member `key` of the value at `parent`: `parent.key`, or `key` at the top.
[[nodiscard]] std::string MemberPath(const std::string& parent, std::string_view key);

/// The path of element `index` of the array at `parent`: `parent[index]`.
[[nodiscard]] std::string IndexPath(const std::string& parent, std::size_t index);

/// The tool's one strict JSON reader (see network::ParseStrictJson).
using network::ParseStrictJson;

/// "a number", "an array", ..., for error messages.
[[nodiscard]] std::string JsonTypeName(const nlohmann::json& value);

/// Throws InputError(path) unless `value` is an object whose keys are all in `allowed`.
void RequireObject(const nlohmann::json& value, const std::string& path, std::span<const std::string_view> allowed);

/// The member `key` of `object` (at `path`); throws InputError("path.key", "missing").
[[nodiscard]] const nlohmann::json& RequireMember(const nlohmann::json& object, std::string_view key,
                                                  const std::string& path);

/// The member `key` of `object`, or nullptr.
[[nodiscard]] const nlohmann::json* OptionalMember(const nlohmann::json& object, std::string_view key);

/// `value` as a finite double; throws InputError(path) otherwise.
[[nodiscard]] double RequireFiniteNumber(const nlohmann::json& value, const std::string& path);

/// `value` if it is an array; throws InputError(path) otherwise.
[[nodiscard]] const nlohmann::json& RequireArray(const nlohmann::json& value, const std::string& path);

/// Exactly [x, y] with finite numbers; throws InputError(path) otherwise.
[[nodiscard]] geometry::Vec2 RequirePoint(const nlohmann::json& value, const std::string& path);

/// The whole text of the file at `path`, or of standard input for "-". Throws InputError
/// (field = the path, or `<stdin>`) when it cannot be opened or read, or is a directory.
[[nodiscard]] std::string ReadInputText(const std::string& path);

/// How an error about the whole document read from `path` names it: the path, `<stdin>` for "-".
[[nodiscard]] std::string InputName(const std::string& path);

/// parse(ReadInputText(path)), with errors about the whole document (empty field, e.g. a
/// syntax error) located by InputName(path); errors about a field keep their field.
template <typename Parse>
[[nodiscard]] auto ReadAndParseInput(const std::string& path, Parse&& parse) {
  const std::string text = ReadInputText(path);
  try {
    return parse(std::string_view(text));
  } catch (const InputError& e) {
    if (e.field().empty()) throw InputError(InputName(path), e.problem());
    throw;
  }
}

}  // namespace cuvtrack::cli
