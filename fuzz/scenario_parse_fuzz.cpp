/// @file
/// Fuzz target: scenario parsing (`cuv explore` input) accepts or rejects any text with a
/// ScenarioError, never another exception or a crash; small accepted scenarios also build
/// their model and run one lockstep round to the end.

#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "harness/network/protocol_model.h"
#include "harness/network/scheduler.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cuvtrack::network;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const Scenario scenario = ParseScenario(text);
    if (scenario.robots.size() > 8) return 0;  // keep each input fast
    const Model model = BuildModel(scenario);
    LockstepPolicy lockstep;
    (void)RunWithPolicy(model, lockstep, nullptr, 100000);
  } catch (const ScenarioError& e) {
    if (std::string_view(e.what()).empty()) std::abort();  // a rejection must say why
  }
  return 0;
}
