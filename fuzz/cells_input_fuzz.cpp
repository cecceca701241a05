/// @file
/// Fuzz target: the `cuv cells` parser either accepts a scenario, and then the diagram can be
/// computed without error, or throws InputError whose message `cuv` prints as one line naming the problem.

#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include <string_view>

#include "core/geometry/diagram.h"
#include "harness/cli/cells_input.h"
#include "harness/cli/command.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cuvtrack;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const cli::CellsInput input = cli::ParseCellsInput(text);
    if (input.robots.size() > 64) return 0;  // keep each run fast; size is not what is fuzzed
    const auto cells = geometry::ComputeDiagram(input.environment, input.robots, input.b_buffer);
    if (cells.size() != input.robots.size()) std::abort();
    for (const auto& cell : cells)
      if (cell.cuv.size() < 3) std::abort();
  } catch (const cli::InputError& e) {
    // The message may quote input verbatim (a key with a line break); `cuv` prints it through
    // PrintError, which must make it exactly one line.
    std::ostringstream printed;
    cli::PrintError(printed, e.what());
    const std::string line = printed.str();
    if (std::string_view(e.what()).empty() || line.find('\n') != line.size() - 1) std::abort();
  }
  return 0;
}
