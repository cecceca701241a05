// One centralized PHD step (prediction + multi-sensor update) on the paper's 60 m × 60 m,
// 1 m grid with 20 robots and 20 targets (Sec. 5.2).
#include <cstdint>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "core/phd/phd_filter.h"
#include "core/phd/random.h"

namespace cuvtrack::phd {
namespace {

struct Setup {
  PhdFilter filter{PhdParams{}};
  std::vector<SensorScan> scans;
};

Setup MakeSetup(int robots, int targets) {
  Setup setup;
  std::mt19937_64 rng(2026);
  std::vector<Vec2> truth;
  for (int k = 0; k < targets; ++k) truth.emplace_back(UniformReal(rng, 0.0, 60.0), UniformReal(rng, 0.0, 60.0));
  for (int r = 0; r < robots; ++r) {
    const Vec2 q(UniformReal(rng, 0.0, 60.0), UniformReal(rng, 0.0, 60.0));
    setup.scans.push_back({r, q, setup.filter.sensor_model().Simulate(q, truth, rng)});
  }
  return setup;
}

void BM_CentralizedStep(benchmark::State& state) {
  Setup setup = MakeSetup(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  for (auto _ : state) {
    setup.filter.Step(setup.scans);
    benchmark::DoNotOptimize(setup.filter.weights().data());
  }
}
BENCHMARK(BM_CentralizedStep)->Args({20, 20})->Unit(benchmark::kMicrosecond);

void BM_Predict(benchmark::State& state) {
  Setup setup = MakeSetup(20, 20);
  for (auto _ : state) {
    setup.filter.Predict();
    benchmark::DoNotOptimize(setup.filter.weights().data());
  }
}
BENCHMARK(BM_Predict)->Unit(benchmark::kMicrosecond);

void BM_Update(benchmark::State& state) {
  Setup setup = MakeSetup(20, 20);
  for (auto _ : state) {
    setup.filter.Update(setup.scans);
    benchmark::DoNotOptimize(setup.filter.weights().data());
  }
}
BENCHMARK(BM_Update)->Unit(benchmark::kMicrosecond);

void BM_ExactSumAdd(benchmark::State& state) {
  std::mt19937_64 rng(1);
  std::vector<double> values(4096);
  for (double& v : values) v = UniformReal(rng, -1.0, 1.0) * 1e-4;
  for (auto _ : state) {
    ExactSum sum;
    for (const double v : values) sum.Add(v);
    benchmark::DoNotOptimize(sum.Round());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(values.size()));
}
BENCHMARK(BM_ExactSumAdd);

}  // namespace
}  // namespace cuvtrack::phd

BENCHMARK_MAIN();
