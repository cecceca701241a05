#pragma once
/// @file
/// `cuv ospa [--c 10] [--p 1] FILE.json`: the OSPA distance (eq. 11) between two point sets.
///
/// @code{.json}
/// {"X": [[0, 0]], "Y": [[3, 4], [100, 100]]}
/// @endcode
/// prints `{"ospa": 7.5}`: with c = 10, p = 1, ((min(10, 5) + 10 (2 − 1)) / 2)^{1/1} = 7.5.

#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/geometry/types.h"
#include "harness/cli/command.h"
#include "harness/cli/json_input.h"

namespace cuvtrack::cli {

/// What `cuv ospa` was asked to do.
struct OspaOptions {
  std::string input_path;  ///< The two sets as JSON; "-" reads standard input.
  double cutoff = 10.0;    ///< c > 0 (`--c`), the paper's 10 m.
  double order = 1.0;      ///< p ≥ 1 (`--p`), the paper's 1.
};

/// The two point sets of a `cuv ospa` input, in file order.
struct OspaInput {
  std::vector<geometry::Vec2> x;  ///< X.
  std::vector<geometry::Vec2> y;  ///< Y.
};

/// The keys of the input object; both are required.
inline constexpr std::string_view kOspaInputKeys[] = {"X", "Y"};

/// Parses `{"X": [[x, y], ...], "Y": [[x, y], ...]}` strictly. Throws InputError naming the
/// field (`Y[3]`, `Y[3][1]`, `X`) on malformed JSON or a repeated key (ParseStrictJson), a
/// top-level value that is not an object, an unknown key, a missing X or Y, a set that is not
/// an array, or an element that is not an array of two finite numbers. Empty sets are fine.
[[nodiscard]] OspaInput ParseOspaInput(std::string_view json_text);

/// Reads the file at `path` ("-" reads standard input) and parses it with ParseOspaInput;
/// unreadable files and errors about the whole document are located by the path.
[[nodiscard]] OspaInput ReadOspaInput(const std::string& path);

/// Throws InputError("--c") unless 0 < c < ∞, InputError("--p") unless 1 ≤ p < ∞.
void ValidateOspaOptions(const OspaOptions& options);

/// The output document `{"ospa": d}` without a final newline, d = metrics::Ospa(X, Y, c, p)
/// printed in the shortest form that parses back to the same double.
[[nodiscard]] std::string OspaToJson(double distance);

/// Runs `cuv ospa`: validates the options, reads the input, writes `{"ospa": d}` and a newline
/// to `out`. Returns kExitOk, or kExitBadInput with one error line on `err` and nothing on
/// `out` (kExitFailure when `out` cannot be written or on an internal error).
[[nodiscard]] int RunOspa(const OspaOptions& options, std::ostream& out, std::ostream& err);

/// Registers the `ospa` subcommand on `app`; when it runs, its exit code lands in `result`.
void AddOspaCommand(CLI::App& app, CommandResult& result);

}  // namespace cuvtrack::cli
