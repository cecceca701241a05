#include "harness/cli/cells_command.h"

#include <iostream>
#include <memory>
#include <stdexcept>
#include <vector>

#include "core/geometry/diagram.h"
#include "harness/cli/cells_certify.h"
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

--certify (slow) checks every CUV cell against an exact oracle (exact arithmetic
with square roots): each robot gains "certificate": {"certified", "contains"
(C_i contains the exact conv(U_i)), "gap" (Hausdorff distance to it, metres),
"gap_bound", "outside", "missing" (exact CUV neighbours with an arc above the
resolution not reported), "overlap_disagreements"}; one line per robot on stderr.

Exit codes: 0 success; 2 bad input or usage (one "error: FIELD: problem" line on
stderr, nothing on stdout); 1 the SVG could not be written, an internal error, or
(--certify) a cell that is not certified (the JSON is still printed).)";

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

/// Adds each robot's certificate to the document and reports it on `err`; true when all pass.
bool Certify(const Computed& computed, nlohmann::ordered_json& document, std::ostream& err) {
  const std::vector<oracle::CellCertificate> certificates =
      CertifyCells(computed.input.environment, computed.input.robots, computed.cells);
  bool all = true;
  for (std::size_t k = 0; k < certificates.size(); ++k) {
    const oracle::CellCertificate& c = certificates[k];
    document["robots"][k]["certificate"] = CertificateToJson(c);
    all = all && c.certified();
    err << "certify: robot " << computed.cells[k].id << ": " << (c.certified() ? "yes" : "no") << ", gap "
        << c.hausdorff << " m (bound " << c.hausdorff_bound << " m)";
    if (!c.contains) err << ", an exact corner lies " << c.outside << " m outside";
    if (!c.missing.empty()) err << ", " << c.missing.size() << " neighbour(s) missing";
    if (!c.spurious.empty()) err << ", " << c.spurious.size() << " ball overlap(s) disagree";
    err << '\n';
  }
  return all;
}

// Everything is produced before anything is printed, so that a failure leaves stdout empty.
// Returns false when --certify found a cell that is not certified.
bool Run(const CellsOptions& options, std::ostream& out, std::ostream& err) {
  const Computed computed = Compute(options.input_path);
  nlohmann::ordered_json document = CellsToJson(computed.cells);
  const bool certified = !options.certify || Certify(computed, document, err);
  const std::string json = DumpCellsJson(document);
  if (!options.svg_path.empty()) {
    WriteTextFile(options.svg_path, RenderSvgDiagram(computed.input.environment, computed.input.robots, computed.cells));
  }
  out << json << '\n' << std::flush;
  if (!out) throw std::runtime_error("cannot write the JSON to standard output");
  return certified;
}

}  // namespace

int RunCells(const CellsOptions& options, std::ostream& out, std::ostream& err) {
  try {
    return Run(options, out, err) ? kExitOk : kExitFailure;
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
  cells->add_flag("--certify", options->certify,
                  "Check every CUV cell against the exact oracle (slow); exit 1 if one fails");
  cells->footer(kFooter);
  cells->callback([options, &result] { result.exit_code = RunCells(*options, std::cout, std::cerr); });
}

}  // namespace cuvtrack::cli
