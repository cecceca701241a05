/// @file
/// Per-step cost of the closed loop (issue: the Fig. 11 sweep must run in minutes, and a swarm
/// of 1,000 robots must be feasible). Every robot is one robot::RobotAgent (beacons, cells,
/// FindExgSet walks, the distributed PHD protocol, control); sim::ClosedLoop is the world.
///
///  - BM_RobotFilterStep: the TOTAL CPU of one closed-loop filter step of ALL 20 robots on the
///    paper's 60 m × 60 m field, 1 m grid (3,600 particles), 20 dynamic targets, random
///    placement, every robot in radio range (no comm_range, as the paper): one iteration is one
///    epoch t ≥ 2 of the robot agents (epochs 2 … 301), i.e. network::DeliverInLockstep from the ticks of epoch t
///    until every robot has decided its motion. It includes the virtual network's own work
///    (World::Deliver: queues, broadcast copies, and Driver::Reach, the radio model, also
///    reported alone as reach_us per step). It EXCLUDES the world simulation: ClosedLoop::OnQuiet
///    (metrics incl. OSPA over the team's PHD, target/robot/localization motion, scan
///    simulation, tick encoding) runs with the timer paused; its CPU is reported as world_ms.
///    Counters (per robot per step, over the timed epochs): msgs and bytes the robots sent (a
///    broadcast counts once, as RobotAgent::traffic and metrics.json count them), deliveries
///    (messages received, a broadcast once per receiver), uncertified_pct (% of robot-epochs
///    whose knowledge the radio range did not certify, robot::EpochOutput::certified); per
///    robot-epoch, what a robot's work grows with: heard (robots whose beacons it used),
///    overlaps (overlap neighbours) and exchanges (entries of its suppliers, customers, scan
///    holders and scans applied).
///  - BM_CentralizedFilterStep: the oracle's phd::PhdFilter::Step on the same kind of field
///    (20 robots, 60 m × 60 m, 1 m grid, 20 targets, dynamic target model), scans simulated
///    at the robots' positions (no cells, no network). Its arithmetic floor (counter floor_us,
///    issue 28): the work it cannot avoid, at the cost of that work alone.
///      - Prediction: every particle (3,600) sums its kernel taps (travel 1 m on a 1 m grid: the
///        cell and its 4 neighbours, 5 taps), 18,000 multiply-adds; measured alone (phd_bench's
///        BM_Predict, interior particles) 0.64 ns a tap: 11.5 µs.
///      - Update: every particle in a robot's field of view (a 6 m disc, ~113 cells) times every
///        measurement of its scan is one likelihood term: two Gaussians (exp), the bearing
///        (atan2) and its wrap (remainder), then an exact-sum add. Counted per step
///        (counter terms), at 1.3 ns a term (the four transcendentals vectorised, 4 lanes of
///        ~5 ns scalar libm, plus the multiply-adds); the p_d per particle in view is
///        counted in at the same rate.
///    floor_us = (taps · 0.64 ns + (terms + particles in view) · 1.3 ns) per step; the issue's
///    estimate of about 25 µs is this with ~10k terms.
///    Its scene is not BM_RobotFilterStep's: its robots move at random and its targets stand
///    still, while the closed loop's robots close in on the targets, so the loop's scans see
///    more particles and hold more measurements (compare the two benchmarks' terms counters).
///  - BM_CentralizedFilterOnRobotScans: phd::PhdFilter::Step on the scans of the very epochs
///    BM_RobotFilterStep times (the same scenario and ticks, epochs 2 … 301 in both); the robot
///    agents deliver each epoch untimed. Its ratio to BM_RobotFilterStep compares the same
///    likelihood terms; counters terms, in_view and floor_us as above.
///  - BM_RobotScaling/<robots>: as BM_RobotFilterStep for 20, 100 and 1000 robots at CONSTANT
///    density, one robot and one target per 100 m² (side = round(sqrt(100 n)) m: 45, 100, 316;
///    tracking task, 1 m grid, i.e. 2k / 10k / 100k particles), comm_range 35 m (see
///    kSwarmCommRange), a fixed number of timed epochs (few for 1000 robots). Time is the whole
///    team's; cpu_per_robot_us is the thread CPU of DeliverInLockstep minus world_ms, divided by
///    the robots (the benchmark's CPU column / robots, up to the timer-pause overhead).
///  - BM_ClosedLoopStep<task>/<robots>: a whole sim::RunTrial of 100 steps (world, robots,
///    metrics, every epoch incl. 0) divided by its steps; items/s is steps per second; msgs and
///    bytes per robot per step from the trial's metrics.

#include <ctime>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#include "core/geometry/diagram.h"
#include "core/geometry/environment.h"
#include "core/oracle/phd_plans.h"
#include "core/robot/robot_agent.h"
#include "core/robot/tick.h"
#include "harness/network/scheduler.h"
#include "harness/network/strict_json.h"
#include "harness/network/world.h"
#include "harness/sim/closed_loop.h"
#include "harness/sim/trial.h"
#include "harness/sim/world_models.h"

namespace {

namespace sim = cuvtrack::sim;
namespace geometry = cuvtrack::geometry;
namespace network = cuvtrack::network;
namespace robot = cuvtrack::robot;

// r_comm of the scaling runs and scenarios/swarm_1000.json. Knowledge is certified when the
// radio reached every robot that can shape the cells (2R, the local discovery radius) or whose
// field of view can meet the cell, plus ρ_i + ρ̄ (RobotAgent's file comment). At one robot per
// 100 m² (spacing ~10 m, sensor range 6 m) 2R + ρ_i + ρ̄ is ~20 m at the median and ~31 m at
// the 99th percentile once the robots have spread out (1000 robots, seed 7): 30 m leaves ~1 %
// of the robot-epochs uncertified for good, 35 m none after the first epochs of the random
// start (3 % at epoch 0, 0.4 % at epochs 1–2), 40 m none from epoch 2 at ~8 % more traffic.
// A robot then hears ~38 others (π 35² / 100), independent of the team size.
constexpr double kSwarmCommRange = 35.0;

// The arithmetic floor's unit costs (the file comment): a kernel tap (phd_bench's BM_Predict),
// and a likelihood term or p_d with the transcendentals vectorised.
constexpr double kTapNs = 0.64;
constexpr double kTermNs = 1.3;

// Epochs BM_RobotFilterStep and BM_CentralizedFilterOnRobotScans time: the same epochs
// 2 … 301 of the same loop in every repetition, so that their ratio compares the same work.
constexpr int kLoopEpochs = 300;

double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// The closed loop, stepped one epoch at a time: OnQuiet runs the world with the benchmark's
// timer paused and holds its ticks back, so the network falls quiet at the end of each epoch
// and DeliverInLockstep returns. Also tallies the robots' traffic and certification.
class SteppedLoop final : public network::Driver {
 public:
  explicit SteppedLoop(std::unique_ptr<sim::ClosedLoop> loop) : loop_(std::move(loop)) {}
  SteppedLoop(const SteppedLoop& other) : network::Driver(other), loop_(static_cast<sim::ClosedLoop*>(other.loop_->Clone().release())) {}
  SteppedLoop& operator=(const SteppedLoop&) = delete;

  [[nodiscard]] std::unique_ptr<network::Driver> Clone() const override { return std::make_unique<SteppedLoop>(*this); }
  [[nodiscard]] std::vector<int> Reach(int sender) const override {
    const auto start = std::chrono::steady_clock::now();
    std::vector<int> r = loop_->Reach(sender);
    reach_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
  }
  [[nodiscard]] std::vector<cuvtrack::messages::Message> OnQuiet(const network::World& world) override {
    if (state_ != nullptr) state_->PauseTiming();
    const double start = ThreadCpuSeconds();
    Tally(world);
    held_ = loop_->OnQuiet(world);
    world_seconds_ += ThreadCpuSeconds() - start;
    if (state_ != nullptr) state_->ResumeTiming();
    return {};
  }
  void AppendState(std::string* out) const override { loop_->AppendState(out); }

  void set_state(benchmark::State* state) { state_ = state; }
  [[nodiscard]] std::vector<cuvtrack::messages::Message> TakeTicks() { return std::move(held_); }
  [[nodiscard]] const sim::ClosedLoop& loop() const { return *loop_; }

  // Totals since construction, as of the last quiet network.
  std::int64_t messages = 0, bytes = 0, robot_epochs = 0, uncertified = 0;
  // Over the robot-epochs: robots heard, overlap neighbours, and the four exchange lists'
  // entries (suppliers, customers, scan holders, scans applied).
  std::int64_t heard = 0, overlaps = 0, exchanges = 0;
  mutable double reach_seconds_ = 0.0;
  double world_seconds_ = 0.0;

 private:
  void Tally(const network::World& world) {
    messages = bytes = 0;
    for (const auto& a : world.agents()) {
      const auto& r = static_cast<const robot::RobotAgent&>(*a);
      messages += r.traffic().messages;
      bytes += r.traffic().bytes;
      if (r.epoch() < 0 || !r.epoch_done()) continue;
      ++robot_epochs;
      const robot::EpochOutput& o = r.last_output();
      if (!o.certified) ++uncertified;
      heard += static_cast<std::int64_t>(o.heard.size());
      overlaps += static_cast<std::int64_t>(o.overlap_neighbors.size());
      exchanges += static_cast<std::int64_t>(o.suppliers.size() + o.customers.size() + o.scan_holders.size() + o.holder_scans.size());
    }
  }

  std::unique_ptr<sim::ClosedLoop> loop_;
  benchmark::State* state_ = nullptr;
  std::vector<cuvtrack::messages::Message> held_;
};

// A closed loop as a World driven by a SteppedLoop (kept as a raw pointer: the World owns it).
struct Stepped {
  std::unique_ptr<network::World> world;
  SteppedLoop* driver = nullptr;
  int robots = 0;
};

Stepped MakeStepped(const sim::SimScenario& scenario) {
  auto loop = std::make_unique<sim::ClosedLoop>(std::make_shared<const sim::SimScenario>(scenario),
                                                sim::LoopOptions{.record_frames = false, .on_frame = {}, .checks = {}, .steps = std::nullopt, .progress = {}, .faults = {}});
  std::vector<std::unique_ptr<cuvtrack::agent::Agent>> agents = loop->MakeAgents();
  auto driver = std::make_unique<SteppedLoop>(std::move(loop));
  Stepped s;
  s.driver = driver.get();
  s.robots = scenario.robots.count;
  s.world = std::make_unique<network::World>(std::move(agents), std::move(driver));  // calls OnQuiet: epoch 0's ticks
  return s;
}

// Delivers one epoch (its ticks were held back by the last OnQuiet); returns the deliveries.
std::int64_t StepEpoch(Stepped& s) {
  for (cuvtrack::messages::Message& tick : s.driver->TakeTicks()) s.world->Tick(std::move(tick));
  return network::DeliverInLockstep(*s.world, std::int64_t{1} << 40);
}

// Times one epoch per iteration, after `warmup` untimed epochs (0 has no filter step, 1 the
// first); rebuilds the loop (untimed) if the scenario's duration runs out.
void TimeEpochs(benchmark::State& state, const sim::SimScenario& scenario, int warmup) {
  Stepped s = MakeStepped(scenario);
  for (int k = 0; k < warmup; ++k) static_cast<void>(StepEpoch(s));
  if (!s.driver->loop().findings().empty()) {
    state.SkipWithError(s.driver->loop().findings().front().detail.c_str());
    return;
  }
  s.driver->set_state(&state);
  std::int64_t messages = 0, bytes = 0, deliveries = 0, robot_epochs = 0, uncertified = 0, heard = 0, overlaps = 0, exchanges = 0;
  double reach = 0.0, world = 0.0, cpu = 0.0;  // cpu: around DeliverInLockstep, world incl.
  // Adds (sign 1) or takes away (sign −1) the driver's totals since its construction.
  const auto tally = [&](std::int64_t sign) {
    messages += sign * s.driver->messages;
    bytes += sign * s.driver->bytes;
    robot_epochs += sign * s.driver->robot_epochs;
    uncertified += sign * s.driver->uncertified;
    heard += sign * s.driver->heard;
    overlaps += sign * s.driver->overlaps;
    exchanges += sign * s.driver->exchanges;
    reach += static_cast<double>(sign) * s.driver->reach_seconds_;
    world += static_cast<double>(sign) * s.driver->world_seconds_;
  };
  tally(-1);
  for (auto _ : state) {
    if (s.driver->loop().done()) {
      state.PauseTiming();
      tally(1);
      s = MakeStepped(scenario);
      for (int k = 0; k < warmup; ++k) static_cast<void>(StepEpoch(s));
      s.driver->set_state(&state);
      tally(-1);
      state.ResumeTiming();
    }
    state.PauseTiming();
    for (cuvtrack::messages::Message& tick : s.driver->TakeTicks()) s.world->Tick(std::move(tick));
    state.ResumeTiming();
    const double start = ThreadCpuSeconds();
    deliveries += network::DeliverInLockstep(*s.world, std::int64_t{1} << 40);
    cpu += ThreadCpuSeconds() - start;
  }
  tally(1);
  const double robot_steps = static_cast<double>(s.robots) * static_cast<double>(state.iterations());
  const double steps = static_cast<double>(state.iterations());
  state.counters["robots"] = s.robots;
  state.counters["msgs"] = static_cast<double>(messages) / robot_steps;
  state.counters["bytes"] = static_cast<double>(bytes) / robot_steps;
  state.counters["deliveries"] = static_cast<double>(deliveries) / robot_steps;
  state.counters["uncertified_pct"] = robot_epochs > 0 ? 100.0 * static_cast<double>(uncertified) / static_cast<double>(robot_epochs) : 0.0;
  const double epochs = robot_epochs > 0 ? static_cast<double>(robot_epochs) : 1.0;
  state.counters["heard"] = static_cast<double>(heard) / epochs;
  state.counters["overlaps"] = static_cast<double>(overlaps) / epochs;
  state.counters["exchanges"] = static_cast<double>(exchanges) / epochs;
  state.counters["reach_us"] = 1e6 * reach / steps;
  state.counters["world_ms"] = 1e3 * world / steps;
  // CPU per robot per step, world excluded: the same as the benchmark's CPU column / robots.
  state.counters["cpu_per_robot_us"] = 1e6 * (cpu - world) / robot_steps;
  state.SetItemsProcessed(state.iterations());
}

// The paper's field: 60 m × 60 m, 1 m grid, 20 robots placed at random, 20 dynamic targets,
// σ 0.1–0.2 m (ρ 0.3–0.6 m), every robot in radio range.
sim::SimScenario PaperField(int steps) {
  nlohmann::json d = {{"name", "bench_paper_field"},
                      {"environment", {{"width", 60}, {"height", 60}}},
                      {"duration", steps},
                      {"time_step", 1},
                      {"seed", 12u},
                      {"method", "cuv"},
                      {"task", "tracking"},
                      {"robots", {{"count", 20}, {"placement", "random"}, {"sigma", {0.1, 0.2}}, {"max_speed", 2}}},
                      {"targets", {{"count", 20}, {"motion", "random_walk"}, {"max_speed", 1}, {"birth_rate", 0.02}}},
                      {"metrics", {{"from", 0}}}};
  return sim::ParseSimScenarioJson(d);
}

// One robot and one target per 100 m², side round(sqrt(100 n)) m, r_comm kSwarmCommRange.
sim::SimScenario Swarm(int robots, int steps) {
  const double side = std::round(std::sqrt(100.0 * robots));
  nlohmann::json d = {{"name", "bench_swarm"},
                      {"environment", {{"width", side}, {"height", side}}},
                      {"duration", steps},
                      {"time_step", 1},
                      {"seed", 7u},
                      {"method", "cuv"},
                      {"task", "tracking"},
                      {"comm_range", kSwarmCommRange},
                      {"robots", {{"count", robots}, {"placement", "random"}, {"sigma", {0.1, 0.2}}, {"max_speed", 2}}},
                      {"targets", {{"count", robots}, {"motion", "random_walk"}, {"max_speed", 1}, {"birth_rate", 0.02}}},
                      {"metrics", {{"from", 0}}}};
  return sim::ParseSimScenarioJson(d);
}

void BM_RobotFilterStep(benchmark::State& state) { TimeEpochs(state, PaperField(400), 2); }
BENCHMARK(BM_RobotFilterStep)->Iterations(kLoopEpochs)->Unit(benchmark::kMillisecond);

void BM_RobotScaling(benchmark::State& state) {
  const int robots = static_cast<int>(state.range(0));
  TimeEpochs(state, Swarm(robots, static_cast<int>(state.max_iterations) + 3), 2);
}
BENCHMARK(BM_RobotScaling)->Arg(20)->Iterations(30)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RobotScaling)->Arg(100)->Iterations(10)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RobotScaling)->Arg(1000)->Iterations(4)->Unit(benchmark::kMillisecond);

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
    const double dx = step(rng);
    const double dy = step(rng);
    const geometry::Vec2 next = sim::ClampToEnvironment(f->scenario, r.position + geometry::Vec2(dx, dy));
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
  double in_view = 0.0, terms = 0.0;  // particles in a field of view, likelihood terms
  for (auto _ : state) {
    state.PauseTiming();
    Move(&f, rng);
    std::vector<cuvtrack::phd::SensorScan> scans;
    for (const auto& s : Scans(f, sensor, rng)) scans.push_back({s.estimate.id, s.estimate.position, s.measurements});
    for (const cuvtrack::phd::SensorScan& scan : scans) {
      const auto ids = cuvtrack::phd::FieldOfViewIds(filter.grid(), sensor, scan);
      in_view += static_cast<double>(ids.size());
      terms += static_cast<double>(ids.size() * scan.measurements.size());
    }
    state.ResumeTiming();
    filter.Step(scans);
    benchmark::DoNotOptimize(filter.weights().data());
  }
  const double steps = static_cast<double>(state.iterations());
  const double taps = static_cast<double>(filter.grid().size()) * static_cast<double>(filter.target_model().kernel().size());
  state.counters["terms"] = terms / steps;
  state.counters["in_view"] = in_view / steps;
  state.counters["floor_us"] = 1e-3 * (taps * kTapNs + (terms + in_view) / steps * kTermNs);
}
BENCHMARK(BM_CentralizedFilterStep)->Unit(benchmark::kMillisecond);

// The scans of one epoch's ticks (robot id, q̂, Z), as the centralized filter takes them; the
// epoch's other kStart messages (timers) carry none.
std::vector<cuvtrack::phd::SensorScan> ScansOfTicks(const std::vector<cuvtrack::messages::Message>& ticks) {
  std::vector<cuvtrack::phd::SensorScan> scans;
  for (const cuvtrack::messages::Message& tick : ticks) {
    if (robot::StartKindOf(tick) != robot::StartKind::kTick) continue;  // a timer or deadline
    std::string error;
    std::optional<robot::TickInput> in = robot::DecodeTick(tick, &error);
    if (!in) throw std::runtime_error("trial_bench: a tick does not decode: " + error);
    scans.push_back({tick.to, in->estimate, std::move(in->scan)});
  }
  return scans;  // phd::PhdFilter::Step orders the scans by robot id itself
}

// The centralized filter on the very epochs BM_RobotFilterStep times (the same scenario, the
// same ticks), so that the ratio of the two compares the same likelihood terms: the epochs
// are delivered to the robot agents untimed, and only phd::PhdFilter::Step on each epoch's
// scans is timed. From the same prior and the same scans it is the team's filter bit for bit
// (the closed loop's phd_matches_centralized check).
void BM_CentralizedFilterOnRobotScans(benchmark::State& state) {
  const sim::SimScenario scenario = PaperField(400);
  constexpr int kWarmup = 2;  // as BM_RobotFilterStep: epoch 0 has no filter step
  Stepped s = MakeStepped(scenario);
  cuvtrack::phd::PhdFilter filter(scenario.filter);
  for (int k = 0; k < kWarmup; ++k) {
    std::vector<cuvtrack::messages::Message> ticks = s.driver->TakeTicks();
    if (k >= 1) filter.Step(ScansOfTicks(ticks));
    for (cuvtrack::messages::Message& tick : ticks) s.world->Tick(std::move(tick));
    static_cast<void>(network::DeliverInLockstep(*s.world, std::int64_t{1} << 40));
  }
  double terms = 0.0, in_view = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    std::vector<cuvtrack::messages::Message> ticks = s.driver->TakeTicks();
    const std::vector<cuvtrack::phd::SensorScan> scans = ScansOfTicks(ticks);
    for (const cuvtrack::phd::SensorScan& scan : scans) {
      const auto ids = cuvtrack::phd::FieldOfViewIds(filter.grid(), filter.sensor_model(), scan);
      in_view += static_cast<double>(ids.size());
      terms += static_cast<double>(ids.size() * scan.measurements.size());
    }
    state.ResumeTiming();
    filter.Step(scans);
    benchmark::DoNotOptimize(filter.weights().data());
    state.PauseTiming();
    for (cuvtrack::messages::Message& tick : ticks) s.world->Tick(std::move(tick));
    static_cast<void>(network::DeliverInLockstep(*s.world, std::int64_t{1} << 40));
    state.ResumeTiming();
  }
  const double steps = static_cast<double>(state.iterations());
  const double taps = static_cast<double>(filter.grid().size()) * static_cast<double>(filter.target_model().kernel().size());
  state.counters["terms"] = terms / steps;
  state.counters["in_view"] = in_view / steps;
  state.counters["floor_us"] = 1e-3 * (taps * kTapNs + (terms + in_view) / steps * kTermNs);
}
BENCHMARK(BM_CentralizedFilterOnRobotScans)->Iterations(kLoopEpochs)->Unit(benchmark::kMillisecond);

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
  sim::TrialMetrics metrics;
  for (auto _ : state) {
    metrics = sim::RunTrial(s, options).metrics;
    benchmark::DoNotOptimize(metrics.steps);
  }
  state.SetItemsProcessed(state.iterations() * steps);
  if (metrics.messages_per_robot_step) state.counters["msgs"] = *metrics.messages_per_robot_step;
  if (metrics.bytes_per_robot_step) state.counters["bytes"] = *metrics.bytes_per_robot_step;
}
void BM_ClosedLoopStepTracking(benchmark::State& state) { ClosedLoop(state, "fig11_ospa_dynamic.json"); }
void BM_ClosedLoopStepDensity(benchmark::State& state) { ClosedLoop(state, "fig9_coverage.json"); }
BENCHMARK(BM_ClosedLoopStepTracking)->Arg(10)->Arg(20)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ClosedLoopStepDensity)->Arg(20)->Arg(50)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
