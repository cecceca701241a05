/// @file
/// Per-step cost of the closed loop (issue: the Fig. 11 sweep must run in minutes).
///  - BM_FilterStepWithCells: one full filter step of 20 robots on the paper's 60 m × 60 m,
///    1 m grid with 20 targets, as the experiments run it: the CUV diagram of the new
///    estimates (local discovery), the exchange sets and plans, and the distributed agents
///    (gather, prediction, update) in lockstep over the virtual network.
///  - BM_CentralizedFilterStep: the oracle's step on the same scans (no cells needed).
///  - BM_ClosedLoopStep/<task>/<robots>: a whole trial (world, control, filter or density,
///    metrics) divided by its steps; items/s is steps per second.

#include <random>

#include <benchmark/benchmark.h>

#include "core/geometry/diagram.h"
#include "core/geometry/environment.h"
#include "core/oracle/phd_plans.h"
#include "harness/network/strict_json.h"
#include "harness/sim/trial.h"
#include "harness/sim/world_models.h"

namespace {

namespace sim = cuvtrack::sim;
namespace geometry = cuvtrack::geometry;

// 20 robots at random with disjoint balls (ρ = 0.3–0.6 m), 20 static targets, measurements
// drawn at the estimates; each epoch every robot moves by up to 2 m.
struct Field {
  sim::SimScenario scenario;
  geometry::Environment environment{sim::EnvironmentPolygon(sim::SimScenario{})};
  std::vector<geometry::RobotEstimate> team;
  std::vector<geometry::Vec2> targets;
};

Field MakeField() {
  Field f;
  f.scenario.robots.count = 20;
  f.scenario.robots.placement = sim::Placement::kRandom;
  f.scenario.filter.target = cuvtrack::phd::DynamicTargetParams();
  std::mt19937_64 rng(2024);
  std::vector<double> clearance(20, 1.0);
  const std::vector<geometry::Vec2> positions = sim::InitialPositions(f.scenario, clearance, rng);
  for (int k = 0; k < 20; ++k) f.team.push_back({k, positions[static_cast<std::size_t>(k)], 0.3 + 0.015 * k});
  for (int k = 0; k < 20; ++k) f.targets.emplace_back(3.0 * k, 60.0 - 2.9 * k);
  return f;
}

void Move(Field* f, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> step(-1.0, 1.0);
  for (geometry::RobotEstimate& r : f->team) {
    const geometry::Vec2 next = sim::ClampToEnvironment(f->scenario, r.position + geometry::Vec2(step(rng), step(rng)));
    bool clear = true;
    for (const geometry::RobotEstimate& o : f->team) {
      if (o.id != r.id && (o.position - next).norm() <= r.rho + o.rho + 0.2) clear = false;
    }
    if (clear && next.x() > r.rho && next.y() > r.rho && next.x() < 60 - r.rho && next.y() < 60 - r.rho) r.position = next;
  }
}

std::vector<cuvtrack::oracle::PhdRobotStep> Scans(const Field& f, const cuvtrack::phd::SensorModel& sensor, std::mt19937_64& rng) {
  std::vector<cuvtrack::oracle::PhdRobotStep> scans;
  for (const geometry::RobotEstimate& r : f.team) scans.push_back({r, sensor.Simulate(r.position, f.targets, rng)});
  return scans;
}

void BM_CentralizedFilterStep(benchmark::State& state) {
  Field f = MakeField();
  cuvtrack::phd::PhdFilter filter(f.scenario.filter);
  const cuvtrack::phd::SensorModel& sensor = filter.sensor_model();
  std::mt19937_64 rng(7);
  for (auto _ : state) {
    state.PauseTiming();
    Move(&f, rng);
    std::vector<cuvtrack::phd::SensorScan> scans;
    for (const auto& s : Scans(f, sensor, rng)) scans.push_back({s.estimate.id, s.estimate.position, s.measurements});
    state.ResumeTiming();
    filter.Step(scans);
    benchmark::DoNotOptimize(filter.weights().data());
  }
}
BENCHMARK(BM_CentralizedFilterStep)->Unit(benchmark::kMillisecond);

sim::SimScenario Trial(const char* file, int robots, int steps) {
  nlohmann::json d = cuvtrack::network::ParseStrictJson(
      cuvtrack::network::ReadTextFile(std::string(CUVTRACK_SOURCE_DIR) + "/scenarios/" + file));
  d.erase("sweep");
  d["robots"]["count"] = robots;
  d["robots"]["sigma"] = 0.2;
  d["duration"] = steps * d["time_step"].get<double>();
  d["metrics"]["from"] = 0;
  return sim::ParseSimScenarioJson(d);
}

void ClosedLoop(benchmark::State& state, const char* file) {
  const int steps = 100;
  const sim::SimScenario s = Trial(file, static_cast<int>(state.range(0)), steps);
  sim::TrialOptions options;
  options.record_frames = false;
  for (auto _ : state) benchmark::DoNotOptimize(sim::RunTrial(s, options).metrics.steps);
  state.SetItemsProcessed(state.iterations() * steps);
}
void BM_ClosedLoopStepTracking(benchmark::State& state) { ClosedLoop(state, "fig11_ospa_dynamic.json"); }
void BM_ClosedLoopStepDensity(benchmark::State& state) { ClosedLoop(state, "fig9_coverage.json"); }
BENCHMARK(BM_ClosedLoopStepTracking)->Arg(10)->Arg(20)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ClosedLoopStepDensity)->Arg(20)->Arg(50)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
