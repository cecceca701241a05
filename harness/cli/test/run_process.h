#pragma once
/// @file
/// Runs a program as a child process and captures what it prints, for end-to-end tests.

#include <string>
#include <vector>

namespace cuvtrack::cli::test {

/// What a finished child process left behind.
struct ProcessResult {
  int exit_code = -1;  ///< The exit status, or 128 + signal number when killed by a signal.
  std::string out;     ///< Everything written to stdout.
  std::string err;     ///< Everything written to stderr.
};

/// Runs `program` with `arguments` (argv[1...], no shell, so no quoting issues), stdin from
/// `stdin_path` (default /dev/null), and waits for it. Throws std::runtime_error when the
/// process cannot be started.
[[nodiscard]] ProcessResult RunProcess(const std::string& program, const std::vector<std::string>& arguments,
                                       const std::string& stdin_path = "/dev/null");

/// Splits text into lines at '\n' (a final line without '\n' counts too).
[[nodiscard]] std::vector<std::string> Lines(const std::string& text);

}  // namespace cuvtrack::cli::test
