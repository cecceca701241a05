/// @file
/// Fuzz target: experiment scenarios (`cuv run`, `cuv sweep` input) are accepted or rejected
/// with a ScenarioError naming the problem, never another exception, a crash or a hang; a
/// sweep object is expanded too (every configuration validated), and small accepted trials
/// run a few steps.

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "harness/network/strict_json.h"
#include "harness/sim/sweep.h"
#include "harness/sim/trial.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cuvtrack;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const nlohmann::json document = network::ParseStrictJson(text);
    sim::SimScenario scenario = sim::ParseSimScenarioJson(document);
    if (!scenario.sweep.is_null()) static_cast<void>(sim::ExpandSweep(document, 1));
    // Keep each input fast: a small team, a coarse grid, a few steps.
    const double particles = scenario.width * scenario.height / (scenario.filter.grid.resolution * scenario.filter.grid.resolution);
    if (scenario.robots.count > 6 || particles > 2500 || scenario.density.components > 20) return 0;
    scenario.duration = std::min(scenario.duration, 3.0 * scenario.time_step);
    scenario.metrics.from = 0.0;
    sim::TrialOptions options;
    options.record_frames = false;
    static_cast<void>(sim::RunTrial(scenario, options));
  } catch (const network::ScenarioError& e) {
    if (std::string_view(e.what()).empty()) std::abort();  // a rejection must say why
  }
  return 0;
}
