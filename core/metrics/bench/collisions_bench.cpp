// One CollisionCounter::Observe of n robots spread over the paper's 100 m × 100 m mission
// space (Sec. 5.1), ρ ≈ 3σ with σ ∈ [0.1, 0.4] m, bodies of 0.1 m.
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "core/metrics/collisions.h"

namespace cuvtrack::metrics {
namespace {

std::vector<RobotSample> MakeTeam(int n) {
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> coordinate(0.0, 100.0);
  std::uniform_real_distribution<double> rho(0.3, 1.2);
  std::vector<RobotSample> team;
  for (int id = 0; id < n; ++id) {
    const double x = coordinate(rng);
    const double y = coordinate(rng);
    const geometry::Vec2 q(x, y);
    team.push_back(RobotSample{.id = id, .estimate = q, .rho = rho(rng), .truth = q});
  }
  return team;
}

void BM_Observe(benchmark::State& state) {
  const std::vector<RobotSample> team = MakeTeam(static_cast<int>(state.range(0)));
  CollisionCounter counter(0.1);
  for (auto _ : state) {
    counter.Observe(team);
    benchmark::DoNotOptimize(counter.stats().min_ball_gap);
  }
}
BENCHMARK(BM_Observe)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace cuvtrack::metrics

BENCHMARK_MAIN();
