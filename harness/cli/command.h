#pragma once
/// @file
/// What every `cuv` subcommand shares: exit codes, one-line error reporting, and the driver
/// that parses the command line and maps CLI11's own exit codes onto ours.

#include <functional>
#include <ostream>
#include <stdexcept>
#include <string_view>

#include <CLI/CLI.hpp>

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

/// Bad input found while running a subcommand: reported as one error line, kExitBadInput.
class BadInput : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Runs `body` and turns what escapes it into an exit code: BadInput gives one error line and
/// kExitBadInput, any other exception an "internal error" line and kExitFailure.
[[nodiscard]] int RunReportingErrors(const std::function<int()>& body, std::ostream& err);

/// Parses the command line and runs the selected subcommand. `--help` prints to stdout and
/// gives kExitOk; every usage error gives one error line on stderr and kExitBadInput.
[[nodiscard]] int RunApp(CLI::App& app, int argc, const char* const* argv, const CommandResult& result);

}  // namespace cuvtrack::cli
