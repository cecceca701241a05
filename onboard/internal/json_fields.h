#pragma once
/// @file
/// Reads the fields of one JSON object of a team file strictly: every key of the list is
/// required, no other is allowed, and each value is checked as it is read. Errors are
/// TeamFileError "<where>.<key>: <problem>".

#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/geometry/types.h"

namespace cuvtrack::onboard::internal {

[[noreturn]] void FailAt(const std::string& field, const std::string& problem);

/// Parses JSON text, refusing a repeated key in any object (the parser alone keeps the last).
[[nodiscard]] nlohmann::json ParseJsonWithoutRepeats(std::string_view text);

class Fields {
 public:
  /// Throws unless `object` is an object with exactly `keys`.
  Fields(const nlohmann::json& object, std::string where, std::initializer_list<std::string_view> keys);

  [[nodiscard]] const nlohmann::json& at(std::string_view key) const;
  /// The dotted name of a key ("tracking.sensor.range").
  [[nodiscard]] std::string name(std::string_view key) const;
  [[nodiscard]] double Number(std::string_view key) const;              ///< Finite.
  [[nodiscard]] double Positive(std::string_view key) const;            ///< Finite, > 0.
  [[nodiscard]] double NonNegative(std::string_view key) const;         ///< Finite, ≥ 0.
  [[nodiscard]] double Probability(std::string_view key) const;         ///< In [0, 1].
  [[nodiscard]] int Integer(std::string_view key, int low, int high) const;
  [[nodiscard]] bool Boolean(std::string_view key) const;
  [[nodiscard]] std::string String(std::string_view key) const;
  [[nodiscard]] std::vector<double> Numbers(std::string_view key) const;  ///< An array of finite numbers.
  [[nodiscard]] geometry::Vec2 Point(std::string_view key) const;         ///< [x, y], finite.
  [[nodiscard]] bool IsNull(std::string_view key) const { return at(key).is_null(); }

 private:
  const nlohmann::json& object_;
  std::string where_;
};

/// [x, y] with finite coordinates; `name` for errors.
[[nodiscard]] geometry::Vec2 PointOf(const nlohmann::json& value, const std::string& name);

}  // namespace cuvtrack::onboard::internal
