#include "harness/cli/command.h"

#include <iostream>
#include <string>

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
    PrintError(std::cerr, std::string(e.what()) + " (run '" + help_command + " --help')");
    return kExitBadInput;
  }
  return result.exit_code;
}

int RunReportingErrors(const std::function<int()>& body, std::ostream& err) {
  try {
    return body();
  } catch (const BadInput& e) {
    PrintError(err, e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    PrintError(err, std::string("internal error: ") + e.what());
    return kExitFailure;
  }
}

}  // namespace cuvtrack::cli
