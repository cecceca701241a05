#pragma once
/// @file
/// What every `cuv` subcommand shares: exit codes, one-line error reporting, and the driver
/// that parses the command line and maps CLI11's own exit codes onto ours.

#include <cstdint>
#include <functional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

#include "harness/io/input_error.h"

namespace cuvtrack::cli {

/// Exit code of a successful run (also of `--help`).
inline constexpr int kExitOk = 0;
/// Exit code when the input was fine but the run failed (an output could not be written, an
/// internal error).
inline constexpr int kExitFailure = 1;
/// Exit code for bad input: malformed or invalid files, and command-line usage errors.
inline constexpr int kExitBadInput = 2;

/// Where a subcommand's callback leaves its exit code for main(). CLI11 runs callbacks inside
/// App::parse, which returns nothing, so the code travels through this object.
struct CommandResult {
  int exit_code = kExitOk;
};

/// Writes `error: <message>` as exactly one line: line breaks and other control characters in
/// the message (e.g. quoted from an input file) become spaces, because callers rely on one
/// stderr line per failure.
void PrintError(std::ostream& err, std::string_view message);

/// Bad input found while running a subcommand: the tool's one input-error type
/// (io::InputError, also network::ScenarioError and cli::InputError).
using BadInput = io::InputError;

/// Runs `body` and turns what escapes it into an exit code, the one place where errors
/// become exit codes: an input error (BadInput, whichever reader threw it) gives one error
/// line and kExitBadInput; an output that could not be written (io::OutputError) or a run that
/// could not finish for a stated reason (io::RunFailure) one line and kExitFailure; any other
/// exception an "internal error" line and kExitFailure. Standard
/// output is flushed and checked before a success is reported, so output lost to a full disk
/// or a closed pipe is a failure, never exit 0.
[[nodiscard]] int RunReportingErrors(const std::function<int()>& body, std::ostream& err);

/// A CLI11 check for an integer option: the text must be a plain decimal integer
/// (io::ParseDecimal: digits only, no sign, no hex prefix, no leading zero, no exponent, no
/// fraction) in [min, max], otherwise a usage error "must be a decimal integer in [min, max],
/// got TEXT" (bounds as io::DecimalBound writes them). CLI11 alone would wrap -1 to 2^64 − 1,
/// saturate 18446744073709551616, accept 0x10 or 1e15, and read 010 as octal 8.
[[nodiscard]] CLI::Validator DecimalInteger(std::uint64_t min, std::uint64_t max);

/// out/<name>, the default output directory of `cuv run` and `cuv sweep`, with the scenario's
/// name made a plain file name (characters other than letters, digits, '-', '_' and '.'
/// become '_', and so does a leading '.'), so that a name like "../../x" stays inside out/.
[[nodiscard]] std::string DefaultOutDir(const std::string& name);

/// Parses the command line and runs the selected subcommand. `--help` prints to stdout and
/// gives kExitOk; every usage error gives one error line on stderr and kExitBadInput.
[[nodiscard]] int RunApp(CLI::App& app, int argc, const char* const* argv, const CommandResult& result);

}  // namespace cuvtrack::cli
