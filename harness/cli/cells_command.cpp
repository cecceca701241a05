#include "harness/cli/cells_command.h"

#include <iostream>
#include <memory>
#include <stdexcept>
#include <vector>

#include "core/geometry/diagram.h"
#include "harness/cli/cells_input.h"
#include "harness/cli/cells_output.h"
#include "harness/cli/svg_diagram.h"

namespace cuvtrack::cli {
namespace {

constexpr const char* kDescription =
    "Voronoi, CUV and CAR cells of a team of robots with uncertain positions, as JSON (and SVG)";

constexpr const char* kFooter = R"(Input (FILE.json):
  {"environment": [[0,0],[10,0],[10,10],[0,10]],
   "robots": [{"id": 0, "position": [2,3], "rho": 0.3},
              {"id": 1, "position": [7,3], "covariance": [[0.01,0],[0,0.02]]}],
   "c": 3.0, "b_buffer": 0.05}
  environment  convex polygon, >= 3 vertices, either orientation
  robots       unique integer ids; position inside the environment, no two equal;
               exactly one of rho (>= 0) or covariance (symmetric PSD 2x2),
               which gives rho = c * sqrt(largest eigenvalue)
  c            > 0, default 3;  b_buffer  >= 0, default 0 (CAR safety margin)
  No other keys are allowed.

Output (stdout): one JSON object, one robot per line, robots in input order,
polygons counter-clockwise [[x,y],...] without the closing vertex, numbers
printed so that they parse back to the same doubles:
  {"robots": [{"id": 0, "rho": 0.3, "voronoi": [...], "cuv": [...],
               "car": [...] or null, "voronoi_neighbors": [1],
               "cuv_neighbors": [1], "ball_overlaps": []}]}
  car is null when the CAR is empty or the robot's ball overlaps another
  (ball_overlaps lists those ids).

Exit codes: 0 success; 2 bad input or usage (one "error: FIELD: problem" line on
stderr, nothing on stdout); 1 the SVG could not be written or an internal error.)";

struct Computed {
  CellsInput input;
  std::vector<geometry::RobotCells> cells;
};

Computed Compute(const std::string& input_path) {
  CellsInput input = ReadCellsInput(input_path);
  try {
    std::vector<geometry::RobotCells> cells = geometry::ComputeDiagram(input.environment, input.robots, input.b_buffer);
    return Computed{.input = std::move(input), .cells = std::move(cells)};
  } catch (const std::invalid_argument& e) {
    // Validation should have caught everything; geometry's own checks are the last word.
    throw InputError("", e.what());
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("internal error in the geometry: ") + e.what());
  }
}

// Everything is produced before anything is printed, so that a failure leaves stdout empty.
void Run(const CellsOptions& options, std::ostream& out) {
  const Computed computed = Compute(options.input_path);
  const std::string json = DumpCellsJson(CellsToJson(computed.cells));
  if (!options.svg_path.empty()) {
    WriteTextFile(options.svg_path, RenderSvgDiagram(computed.input.environment, computed.input.robots, computed.cells));
  }
  out << json << '\n' << std::flush;
  if (!out) throw std::runtime_error("cannot write the JSON to standard output");
}

}  // namespace

int RunCells(const CellsOptions& options, std::ostream& out, std::ostream& err) {
  try {
    Run(options, out);
    return kExitOk;
  } catch (const InputError& e) {
    PrintError(err, e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    PrintError(err, e.what());
    return kExitFailure;
  }
}

void AddCellsCommand(CLI::App& app, CommandResult& result) {
  CLI::App* cells = app.add_subcommand("cells", kDescription);
  auto options = std::make_shared<CellsOptions>();
  cells->add_option("FILE", options->input_path, "Scenario JSON file (see below); '-' reads standard input")
      ->type_name("PATH")
      ->required();
  cells->add_option("--svg", options->svg_path, "Also draw the diagram (like the paper's Fig. 2 and 4) to this SVG file")
      ->type_name("OUT.svg");
  cells->footer(kFooter);
  cells->callback([options, &result] { result.exit_code = RunCells(*options, std::cout, std::cerr); });
}

}  // namespace cuvtrack::cli
