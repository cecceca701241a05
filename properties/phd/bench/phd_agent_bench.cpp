/// @file
/// One full PHD filter step of 20 robots on the paper's 60 m × 60 m, 1 m grid with 20
/// random-walk targets: the distributed filter (all agents, lockstep, through the virtual
/// network) and the centralized oracle, in the same run. The plan (CUV cells and exchange sets
/// for the step, computed centrally) is timed separately.

#include <benchmark/benchmark.h>

#include "harness/network/phd_model.h"
#include "harness/network/scheduler.h"

namespace {

namespace net = cuvtrack::network;

net::PhdScenario Field(int epochs) {
  net::PhdGeneratorOptions o;
  o.robots = 20;
  o.epochs = epochs;
  o.targets = 20;
  o.seed = 2024;
  o.width = o.height = 60.0;
  o.sensor_range = 6.0;
  o.rho_min = 0.1;
  o.rho_max = 0.5;
  o.robot_step = 2.0;
  return net::GeneratePhdScenario(o);
}

void BM_DistributedStepLockstep(benchmark::State& state) {
  const net::Model model = net::BuildPhdModel(Field(1));
  std::int64_t deliveries = 0;
  std::vector<net::ChannelKey> enabled;
  for (auto _ : state) {
    net::World world = model.initial;
    net::LockstepPolicy lockstep;
    while (!world.Quiescent()) {
      world.Enabled(&enabled);
      (void)world.Apply(net::Step{lockstep.Choose(world, enabled), net::Action::kDeliver});
      ++deliveries;
    }
    benchmark::DoNotOptimize(world);
  }
  state.counters["messages"] = benchmark::Counter(static_cast<double>(deliveries), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_DistributedStepLockstep)->Unit(benchmark::kMillisecond);

void BM_CentralizedStep(benchmark::State& state) {
  const net::PhdScenario scenario = Field(1);
  const net::PhdSetup setup = net::ComputePhdSetup(scenario);
  std::vector<cuvtrack::phd::SensorScan> scans;
  for (const auto& c : setup.configs) scans.push_back((*c.steps)[0].scan);
  for (auto _ : state) {
    cuvtrack::phd::PhdFilter filter(scenario.params);
    filter.Step(scans);
    benchmark::DoNotOptimize(filter.weights().data());
  }
}
BENCHMARK(BM_CentralizedStep)->Unit(benchmark::kMillisecond);

// Cells (exact CUV, all robots) and exchange sets for one step: what Alg. 1 and Alg. 3 give
// the agents; the plan covers epochs 0 and 1, so this is two diagrams.
void BM_PlanOneStep(benchmark::State& state) {
  const net::PhdScenario scenario = Field(1);
  for (auto _ : state) benchmark::DoNotOptimize(net::ComputePhdSetup(scenario));
}
BENCHMARK(BM_PlanOneStep)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
