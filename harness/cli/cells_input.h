#pragma once
/// @file
/// The input of `cuv cells`: a JSON scenario, strictly validated.
///
/// @code{.json}
/// {"environment": [[0,0],[10,0],[10,10],[0,10]],
///  "robots": [{"id": 0, "position": [2,3], "rho": 0.3},
///             {"id": 1, "position": [7,3], "covariance": [[0.01,0],[0,0.02]]}],
///  "c": 3.0, "b_buffer": 0.05}
/// @endcode
///
/// Every robot gives exactly one of `rho` (ρ ≥ 0) or `covariance` (a symmetric positive
/// semi-definite 2×2 matrix, ρ = c·sqrt(λ_max)); `c` > 0 defaults to 3 and `b_buffer` ≥ 0 to 0.

#include <string>
#include <string_view>
#include <vector>

#include "core/geometry/environment.h"
#include "core/geometry/types.h"
#include "harness/cli/json_input.h"

namespace cuvtrack::cli {

/// A validated `cuv cells` scenario.
struct CellsInput {
  geometry::Environment environment;
  std::vector<geometry::RobotEstimate> robots;  ///< In input order, ρ resolved.
  double c = 3.0;
  double b_buffer = 0.0;
};

/// The keys of the top-level object, in documentation order.
inline constexpr std::string_view kTopLevelKeys[] = {"environment", "robots", "c", "b_buffer"};
/// The keys of one robot object, in documentation order.
inline constexpr std::string_view kRobotKeys[] = {"id", "position", "rho", "covariance"};

/// Parses and validates a scenario from JSON text. Throws InputError on malformed JSON
/// (including duplicate keys, which JSON parsers disagree on), unknown or missing keys,
/// wrong types, non-finite numbers, and every invalid value: non-integer or duplicate ids,
/// robots outside E, coincident estimates, a non-convex or degenerate E, ρ < 0, a covariance
/// that is not symmetric positive semi-definite, both or neither of rho and covariance,
/// c ≤ 0, b_buffer < 0.
[[nodiscard]] CellsInput ParseCellsInput(std::string_view json_text);

/// Reads the file at `path` ("-" reads standard input) and parses it with ParseCellsInput.
/// Unreadable files and malformed JSON throw InputError with the path as the field.
[[nodiscard]] CellsInput ReadCellsInput(const std::string& path);

}  // namespace cuvtrack::cli
