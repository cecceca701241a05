/// @file
/// Exploration speed and the size of the interleaving space.
///
///  - BM_RandomSchedule10Robots: one exchange round (fixed Alg. 7) of 10 robots with
///    geometric, asymmetric sensor-disc exchange sets, one random schedule per iteration,
///    every property checked; items/s = schedules explored per second (goal ≥ 1000).
///  - BM_Exhaustive/<n>/<reduction>: complete exhaustive search of the fixed protocol with
///    all-to-all exchange sets (the densest case) for n = 3, 4, 5 robots; counters give the
///    interleavings in the model (`interleavings`, counted by memoized path counting), and
///    what the search executed (`executions`, `transitions`, `states`). Reduction 0: none
///    and 1: sleep sets are capped at 200000 executions (complete = 0 when cut), 2: sleep sets
//    + state cache.

#include <benchmark/benchmark.h>

#include "harness/network/explorer.h"
#include "harness/network/protocol_model.h"

namespace cuvtrack::network {
namespace {

Scenario TenRobots() {
  return ParseScenario(R"({"environment": [[0,0],[12,0],[12,12],[0,12]],
    "generator": {"count": 10, "seed": 4, "rho": [0.05, 0.4], "sensor_range": [1.5, 4.0]},
    "protocol": "sequential", "region": "sensor"})");
}

Scenario AllToAll(int n) {
  nlohmann::json doc;
  doc["environment"] = {{0, 0}, {100, 0}, {100, 10}, {0, 10}};
  doc["protocol"] = "sequential";
  nlohmann::json robots = nlohmann::json::array();
  nlohmann::json sets = nlohmann::json::array();
  std::vector<int> all;
  for (int k = 0; k < n; ++k) all.push_back(k);
  for (int k = 0; k < n; ++k) {
    robots.push_back({{"id", k}, {"position", {1.0 + 4.0 * k, 5.0}}, {"rho", 0.1}});
    sets.push_back({{"id", k}, {"set", all}});
  }
  doc["robots"] = robots;
  doc["exchange_sets"] = sets;
  return ParseScenarioJson(doc);
}

void BM_RandomSchedule10Robots(benchmark::State& state) {
  const Model model = BuildModel(TenRobots());
  std::uint64_t seed = 0;
  std::int64_t steps = 0;
  for (auto _ : state) {
    RandomPolicy policy(Mix64(++seed));
    const RunOutcome run = RunWithPolicy(model, policy, nullptr, 1'000'000);
    if (run.failed()) state.SkipWithError("the shipped protocol failed");
    steps += static_cast<std::int64_t>(run.trace.size());
    benchmark::DoNotOptimize(run);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["steps_per_schedule"] = static_cast<double>(steps) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_RandomSchedule10Robots)->Unit(benchmark::kMicrosecond);

void BM_Exhaustive(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto reduction = static_cast<Reduction>(state.range(1));
  const Model model = BuildModel(AllToAll(n));
  ExploreOptions options;
  options.strategy = Strategy::kExhaustive;
  options.reduction = reduction;
  options.schedules = reduction == Reduction::kSleepSetsStateCache ? 50'000'000 : 200'000;
  ExploreResult result;
  for (auto _ : state) {
    result = Explore(model, options);
    if (!result.deadlocks.empty() || !result.violations.empty()) state.SkipWithError("the shipped protocol failed");
  }
  state.counters["interleavings"] = CountInterleavings(model);
  state.counters["executions"] = static_cast<double>(result.schedules_run);
  state.counters["transitions"] = static_cast<double>(result.transitions);
  state.counters["states"] = static_cast<double>(result.states);
  state.counters["complete"] = result.complete ? 1 : 0;
}
BENCHMARK(BM_Exhaustive)
    ->ArgsProduct({{3, 4, 5}, {0, 1, 2}})
    ->ArgNames({"robots", "reduction"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
}  // namespace cuvtrack::network

BENCHMARK_MAIN();
