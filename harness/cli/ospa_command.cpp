#include "harness/cli/ospa_command.h"

#include <cmath>
#include <iostream>
#include <memory>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "core/metrics/ospa.h"
#include "harness/io/output_file.h"

namespace cuvtrack::cli {
namespace {

using nlohmann::json;

constexpr const char* kDescription = "OSPA distance (eq. 11) between two point sets X and Y, as JSON";

constexpr const char* kFooter = R"(Input (FILE.json):
  {"X": [[0,0]], "Y": [[3,4],[100,100]]}
  X, Y   arrays of points [x, y] (finite numbers), either may be empty, at most
         2000 points each (the optimal assignment takes O(n^3) time).
  No other keys are allowed. --c: finite, > 0; --p: finite, >= 1 (any size: the
  sum is formed in units of c, so c^p never overflows).

Output (stdout): {"ospa": d}, d printed so that it parses back to the same
double. With |X| = m <= |Y| = n, d_c(x, y) = min(c, |x - y|):
  d = ((1/n) min over assignments (sum d_c(x_i, y_pi(i))^p + c^p (n - m)))^(1/p),
and 0 when both sets are empty. The example gives {"ospa": 7.5}.

Exit codes: 0 success; 2 bad input or usage (one "error: FIELD: problem" line on
stderr, nothing on stdout); 1 an internal error.)";

// Most points per set: the assignment is O(n^3) time and O(n^2) memory (2000: ~1 s).
constexpr std::size_t kMaxOspaPoints = 2000;

std::vector<geometry::Vec2> ParseSet(const json& root, std::string_view key) {
  const std::string path(key);
  const json& array = RequireArray(RequireMember(root, key, ""), path);
  if (array.size() > kMaxOspaPoints) {
    throw InputError(path, "more than " + std::to_string(kMaxOspaPoints) + " points (got " + std::to_string(array.size()) + ")");
  }
  std::vector<geometry::Vec2> points;
  points.reserve(array.size());
  for (std::size_t k = 0; k < array.size(); ++k) points.push_back(RequirePoint(array[k], IndexPath(path, k)));
  return points;
}

// Everything is computed before anything is printed, so that a failure leaves stdout empty.
int Run(const OspaOptions& options, std::ostream& out) {
  const auto [x, y] = [&] {
    try {
      ValidateOspaOptions(options);
      return ReadOspaInput(options.input_path);
    } catch (const InputError& e) {
      throw BadInput(e.what());
    }
  }();
  const std::string text = OspaToJson(metrics::Ospa(x, y, options.cutoff, options.order));
  out << text << '\n' << std::flush;
  if (!out) throw io::OutputError("cannot write standard output");
  return kExitOk;
}

}  // namespace

OspaInput ParseOspaInput(std::string_view json_text) {
  const json root = ParseStrictJson(json_text);
  RequireObject(root, "", kOspaInputKeys);
  OspaInput input;
  input.x = ParseSet(root, "X");
  input.y = ParseSet(root, "Y");
  return input;
}

OspaInput ReadOspaInput(const std::string& path) { return ReadAndParseInput(path, ParseOspaInput); }

void ValidateOspaOptions(const OspaOptions& options) {
  if (!std::isfinite(options.cutoff) || options.cutoff <= 0.0) throw InputError("--c", "must be finite and > 0");
  if (!std::isfinite(options.order) || options.order < 1.0) throw InputError("--p", "must be finite and >= 1");
}

std::string OspaToJson(double distance) {
  if (!std::isfinite(distance)) throw std::logic_error("internal error: non-finite OSPA distance");
  // nlohmann's dtoa prints the shortest digits that read back to the same double, as `cuv
  // cells` does.
  return "{\"ospa\": " + json(distance).dump() + "}";
}

int RunOspa(const OspaOptions& options, std::ostream& out, std::ostream& err) {
  return RunReportingErrors([&] { return Run(options, out); }, err);
}

void AddOspaCommand(CLI::App& app, CommandResult& result) {
  CLI::App* ospa = app.add_subcommand("ospa", kDescription);
  auto options = std::make_shared<OspaOptions>();
  ospa->add_option("FILE", options->input_path, "The two sets as JSON (see below); '-' reads standard input")
      ->type_name("PATH")
      ->required();
  ospa->add_option("--c", options->cutoff, "Cutoff distance c > 0")->type_name("C")->capture_default_str();
  ospa->add_option("--p", options->order, "Order p >= 1")->type_name("P")->capture_default_str();
  ospa->footer(kFooter);
  ospa->callback([options, &result] { result.exit_code = RunOspa(*options, std::cout, std::cerr); });
}

}  // namespace cuvtrack::cli
