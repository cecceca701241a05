#include "harness/cli/command.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <iostream>
#include <optional>
#include <string>

#include "harness/io/decimal.h"
#include "harness/io/output_file.h"
#include "harness/io/run_failure.h"

namespace cuvtrack::cli {

void PrintError(std::ostream& err, std::string_view message) {
  std::string line = "error: ";
  line.reserve(line.size() + message.size());
  for (const char ch : message) {
    const auto byte = static_cast<unsigned char>(ch);
    line.push_back(byte < 0x20 || byte == 0x7f ? ' ' : ch);
  }
  err << line << '\n' << std::flush;
}

CLI::Validator DecimalInteger(std::uint64_t min, std::uint64_t max) {
  const std::string range = "[" + io::DecimalBound(min) + ", " + io::DecimalBound(max) + "]";
  return CLI::Validator(
      [min, max, range](const std::string& text) -> std::string {
        const std::optional<std::uint64_t> value = io::ParseDecimal(text, max);
        if (!value || *value < min) {
          return "must be a decimal integer in " + range + ", got \"" + text + "\"";
        }
        return {};
      },
      "INT in " + range);
}

std::string DefaultOutDir(const std::string& name) {
  std::string safe = name.empty() ? std::string("_") : name;
  for (char& c : safe) {
    const bool ok = std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '-' || c == '_' || c == '.';
    if (!ok) c = '_';
  }
  if (safe.front() == '.') safe.front() = '_';
  return "out/" + safe;
}

int RunApp(CLI::App& app, int argc, const char* const* argv, const CommandResult& result) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 signals --help through a ParseError whose exit code is 0; let it print the help.
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) {
      return app.exit(e, std::cout, std::cerr);
    }
    // CLI11's own codes (105–120) would make "bad usage" indistinguishable from other
    // failures for scripts; usage errors are bad input like any other.
    std::string help_command = app.get_name();
    for (const CLI::App* sub : app.get_subcommands()) help_command += " " + sub->get_name();
    std::string message = e.what();
    // `cuv bogus`: CLI11 only says that a subcommand is required; name the word it did not know.
    if (app.get_subcommands().empty() && argc > 1 && argv[1][0] != '-') {
      std::string names;
      for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
        names += (names.empty() ? "" : ", ") + sub->get_name();
      }
      message = "unknown subcommand '" + std::string(argv[1]) + "' (expected " + names + ")";
    }
    PrintError(std::cerr, message + " (run '" + help_command + " --help')");
    return kExitBadInput;
  }
  return result.exit_code;
}

int RunReportingErrors(const std::function<int()>& body, std::ostream& err) {
  try {
    const int code = body();
    io::FlushStandardOutput();
    return code;
  } catch (const BadInput& e) {
    PrintError(err, e.what());
    return kExitBadInput;
  } catch (const io::OutputError& e) {
    PrintError(err, e.what());
    return kExitFailure;
  } catch (const io::RunFailure& e) {
    PrintError(err, e.what());
    return kExitFailure;
  } catch (const std::exception& e) {
    PrintError(err, std::string("internal error: ") + e.what());
    return kExitFailure;
  }
}

}  // namespace cuvtrack::cli
