#pragma once
/// @file
/// The one input-error type of the harness. Every reader (scenario files, traces, fault
/// specs, command-line values, the JSON of `cuv cells` and `cuv ospa`) throws it, worker
/// threads hand it on unchanged, and `cuv` maps it to exit code 2 in one place
/// (cli::RunReportingErrors). Anything else that escapes a subcommand is an internal error.

#include <stdexcept>
#include <string>
#include <utility>

namespace cuvtrack::io {

/// Bad input, optionally located by a field path such as `robots[1].covariance` or
/// `line 3: index`. what() is `<field>: <problem>`, or the problem alone without a field.
/// Derives from std::invalid_argument so that older callers catching that still see it.
class InputError : public std::invalid_argument {
 public:
  /// An error about the input as a whole (no field).
  explicit InputError(const std::string& problem) : InputError(std::string(), problem) {}
  /// An error about one field.
  InputError(std::string field, std::string problem)
      : std::invalid_argument(field.empty() ? problem : field + ": " + problem),
        field_(std::move(field)),
        problem_(std::move(problem)) {}

  /// The offending field; empty for the whole input.
  [[nodiscard]] const std::string& field() const { return field_; }
  /// What is wrong with it.
  [[nodiscard]] const std::string& problem() const { return problem_; }

 private:
  std::string field_;
  std::string problem_;
};

}  // namespace cuvtrack::io
