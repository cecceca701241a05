#pragma once
/// @file
/// `cuv cells FILE.json [--svg OUT.svg] [--certify]`: the Voronoi, CUV and CAR cells of a team.

#include <ostream>
#include <string>

#include <CLI/CLI.hpp>

#include "harness/cli/command.h"

namespace cuvtrack::cli {

/// What `cuv cells` was asked to do.
struct CellsOptions {
  std::string input_path;  ///< Scenario JSON; "-" reads standard input.
  std::string svg_path;    ///< Where to draw the diagram; empty draws nothing.
  bool certify = false;    ///< Check every cell against the exact oracle (cells_certify.h).
};

/// Runs `cuv cells`: reads and validates the scenario, computes the diagram
/// (geometry::ComputeDiagram), writes the SVG if asked, then the JSON document to `out`.
/// Returns kExitOk, kExitBadInput (one error line on `err`, nothing on `out`), or
/// kExitFailure when the SVG cannot be written or the computation fails internally (also one
/// line on `err` and nothing on `out`). With `certify`, each robot's JSON gains a "certificate"
/// object (CertificateToJson), `err` gets one line per robot ("certify: robot ID: yes|no, gap G
/// m (bound B m)"), and the result is kExitFailure when any cell is not certified.
[[nodiscard]] int RunCells(const CellsOptions& options, std::ostream& out, std::ostream& err);

/// Registers the `cells` subcommand on `app`; when it runs, its exit code lands in `result`.
void AddCellsCommand(CLI::App& app, CommandResult& result);

}  // namespace cuvtrack::cli
