#pragma once
/// @file
/// A run that could not finish for a reason it states, neither bad input nor an output that
/// could not be written nor a bug: faults so heavy (dup and delay near 0.99 together) that the
/// network does not settle within the trial's delivery budget. `cuv` reports it as one line and
/// exit 1 (cli::RunReportingErrors), never as an "internal error".

#include <stdexcept>

namespace cuvtrack::io {

class RunFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace cuvtrack::io
