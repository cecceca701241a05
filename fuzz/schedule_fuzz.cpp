/// @file
/// Fuzz target: arbitrary bytes drive the scheduler. Each byte picks the next channel (low 6
/// bits, modulo the enabled channels) and, for its top two bits, an action (deliver, drop,
/// dup, delay). Checks: the World never throws, the shipped sequential protocol never fails
/// when no fault was taken, and the recorded schedule replays to the identical trace.

#include <cstdint>
#include <cstdlib>

#include "harness/network/protocol_model.h"
#include "harness/network/run.h"

namespace {

const cuvtrack::network::Model& FixedModel() {
  static const cuvtrack::network::Model model = cuvtrack::network::BuildModel(cuvtrack::network::ParseScenario(R"({
    "environment": [[0,0],[10,0],[10,10],[0,10]],
    "robots": [{"id": 0, "position": [1,5], "rho": 0.1}, {"id": 1, "position": [3,5], "rho": 0.1},
               {"id": 2, "position": [5,5], "rho": 0.1}, {"id": 3, "position": [7,5], "rho": 0.1}],
    "protocol": "sequential",
    "exchange_sets": [{"id": 0, "set": [0, 2]}, {"id": 1, "set": [0, 1]}, {"id": 2, "set": [1, 2, 3]},
                      {"id": 3, "set": [0, 1, 2, 3]}]})"));
  return model;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cuvtrack::network;
  const Model& model = FixedModel();
  World world = model.initial;
  RunOutcome outcome;
  bool faulted = false;
  for (std::size_t k = 0; k < size && !world.Quiescent(); ++k) {
    const std::vector<ChannelKey> enabled = world.Enabled();
    const ChannelKey channel = enabled[(data[k] & 0x3f) % enabled.size()];
    const auto action = static_cast<Action>(data[k] >> 6);
    faulted = faulted || action != Action::kDeliver;
    outcome.trace.push_back(world.Apply(Step{channel, action}));
    outcome.schedule.push_back(Step{channel, action});
  }
  while (!world.Quiescent() && world.steps() < 100000) {
    const Step step{world.Enabled().front(), Action::kDeliver};
    outcome.trace.push_back(world.Apply(step));
    outcome.schedule.push_back(step);
  }
  if (!world.Quiescent()) {
    if (!faulted) std::abort();  // the fixed protocol terminates
    return 0;
  }
  CheckEnd(model, world, &outcome);
  if (!faulted && outcome.failed()) std::abort();
  if (Replay(model, outcome.schedule, /*strict=*/true, 1000000).trace != outcome.trace) std::abort();
  return 0;
}
