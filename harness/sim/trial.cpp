#include "harness/sim/trial.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "core/agent/exchange_set.h"
#include "core/agent/phd_agent.h"
#include "core/geometry/convex_polygon.h"
#include "core/geometry/diagram.h"
#include "core/geometry/environment.h"
#include "core/metrics/coverage.h"
#include "core/metrics/ospa.h"
#include "core/phd/extraction.h"
#include "harness/network/scheduler.h"
#include "harness/sim/distributed_tracker.h"
#include "harness/sim/world_models.h"

namespace cuvtrack::sim {
namespace {

// Independent random streams, so that e.g. a longer trial does not change the start.
enum Stream : std::uint64_t { kTeam = 1, kLocalization = 2, kTargets = 3, kMeasurements = 4, kDensity = 5 };

std::mt19937_64 StreamRng(std::uint64_t seed, Stream stream) { return std::mt19937_64(network::Mix64(seed * 8 + stream)); }

// The robots that the cells are built from: the estimates with their ρ, or ρ = 0 for the
// baseline (which ignores the uncertainty).
std::vector<geometry::RobotEstimate> CellRobots(const SimScenario& s, const std::vector<Vec2>& estimates,
                                                const std::vector<double>& rho) {
  std::vector<geometry::RobotEstimate> robots;
  for (std::size_t k = 0; k < estimates.size(); ++k) {
    robots.push_back({static_cast<int>(k), estimates[k], s.method == Method::kCuv ? rho[k] : 0.0});
  }
  return robots;
}

struct Cells {
  std::vector<geometry::RobotCells> robots;
  // The region each robot owns: C_i (cuv) or V_i (baseline, where they coincide anyway).
  std::vector<Polygon> owned;
};

Cells ComputeCells(const SimScenario& s, const geometry::Environment& environment, const std::vector<Vec2>& estimates,
                   const std::vector<double>& rho, double b_buffer) {
  Cells cells;
  const std::vector<geometry::RobotEstimate> robots = CellRobots(s, estimates, rho);
  cells.robots = geometry::ComputeDiagram(environment, robots, b_buffer);
  for (const geometry::RobotCells& c : cells.robots) cells.owned.push_back(s.method == Method::kCuv ? c.cuv : c.voronoi);
  return cells;
}

double DefaultBuffer(const std::vector<LocalizationError>& errors) {
  double b = 0.0;
  for (const LocalizationError& e : errors) b = std::max(b, e.max_step());
  return b;
}

}  // namespace

TrialResult RunTrial(const SimScenario& s, const TrialOptions& options) {
  const geometry::Environment environment(EnvironmentPolygon(s));
  const int n = s.robots.count;
  const int steps = StepCount(s);
  std::mt19937_64 team_rng = StreamRng(s.seed, kTeam);
  std::mt19937_64 localization_rng = StreamRng(s.seed, kLocalization);
  std::mt19937_64 target_rng = StreamRng(s.seed, kTargets);
  std::mt19937_64 measurement_rng = StreamRng(s.seed, kMeasurements);
  std::mt19937_64 density_rng = StreamRng(s.seed, kDensity);

  const std::vector<double> sigma = DrawSigmas(s, team_rng);
  std::vector<double> rho;
  for (const double x : sigma) rho.push_back(s.robots.confidence_c * x);
  std::vector<LocalizationError> errors;
  for (int k = 0; k < n; ++k) errors.emplace_back(sigma[k], rho[k], s.localization, localization_rng);
  const double b_buffer = s.b_buffer.value_or(DefaultBuffer(errors));
  std::vector<double> clearance;
  // The same start for both methods (common random numbers), safe for the CUV method.
  for (int k = 0; k < n; ++k) clearance.push_back(rho[k] + b_buffer);
  std::vector<Vec2> truth = InitialPositions(s, clearance, team_rng);
  const auto estimate_of = [&](int k) { return ClampToEnvironment(s, truth[k] + errors[k].error()); };
  std::vector<Vec2> estimates;
  for (int k = 0; k < n; ++k) estimates.push_back(estimate_of(k));

  TrialResult result;
  TrialMetrics& m = result.metrics;
  m.steps = steps;
  m.b_buffer = b_buffer;
  std::vector<control::MotionParams> motion(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    control::MotionParams& p = motion[k];
    p.gain = s.robots.gain.value_or(1.0 / s.time_step);
    p.max_speed = s.robots.max_speed;
    p.time_step = s.time_step;
    p.b_buffer = m.b_buffer;
    p.deadlock_step = s.deadlock_step.value_or(0.0);
    // "At q*" up to what localization moves the estimate in a step.
    p.arrival_tolerance = std::max(1e-6, errors[k].max_step());
  }

  std::optional<TargetTruth> targets;
  std::optional<InformationDensity> density;
  if (s.task == Task::kTracking) targets.emplace(s, target_rng);
  if (s.task == Task::kDensity) density.emplace(s, density_rng);
  const auto world_points = [&]() -> std::vector<Vec2> {
    if (targets) return targets->positions();
    if (density) return density->means();
    return {};
  };

  Cells cells = ComputeCells(s, environment, estimates, rho, m.b_buffer);
  std::optional<DistributedTracker> tracker;
  if (s.task == Task::kTracking) tracker.emplace(s.filter, TeamFromDiagram(cells.robots, s.method == Method::kBaseline, environment.diameter()), options.check_oracle);

  metrics::CollisionCounter collisions(s.robots.body_radius);
  const auto observe = [&]() {
    std::vector<metrics::RobotSample> team;
    for (int k = 0; k < n; ++k) team.push_back({k, estimates[k], rho[k], truth[k]});
    collisions.Observe(team);
  };
  std::vector<RobotFrame> frame_robots(static_cast<std::size_t>(n));
  const auto record = [&](double time) {
    for (int k = 0; k < n; ++k) {
      frame_robots[k].id = k;
      frame_robots[k].truth = truth[k];
      frame_robots[k].estimate = estimates[k];
      frame_robots[k].rho = rho[k];
    }
    if (options.record_frames) result.frames.push_back(Frame{time, frame_robots, world_points()});
  };
  for (int k = 0; k < n; ++k) frame_robots[k].goal = estimates[k];
  observe();
  record(0.0);

  std::vector<bool> reached(static_cast<std::size_t>(n), false);
  double ospa_sum = 0.0;
  int ospa_count = 0;
  double osp_sum = 0.0;
  double dip_sum = 0.0;
  int coverage_samples = 0;
  const int sample_every = std::max(1, static_cast<int>(std::llround(1.0 / s.time_step)));
  std::vector<Vec2> estimated_targets;
  for (int step = 1; step <= steps; ++step) {
    const double time = step * s.time_step;
    if (targets) targets->Step(target_rng);
    if (density) density->Step(density_rng);
    // 2. Plan from step − 1 and move.
    for (int k = 0; k < n; ++k) {
      const Polygon& cell = cells.owned[k];
      Vec2 target = geometry::Centroid(cell);
      if (s.task == Task::kGoals) {
        target = s.robots.goals[k];
      } else if (const std::optional<Vec2> c = tracker ? tracker->Centroid(k) : density->Centroid(cell)) {
        target = *c;
      }
      const control::MotionCommand command =
          s.method == Method::kBaseline ? control::PlanBaselineMotion(estimates[k], target, motion[k])
          : cells.robots[k].car         ? control::PlanCoverageMotion(estimates[k], cells.robots[k].car, target, motion[k])
                                        : control::PlanRecoveryMotion(estimates[k], cells.robots[k].voronoi, motion[k]);
      if (command.mode == control::MotionMode::kDeadlockAvoidance) ++m.deadlock_avoidance_steps;
      if (command.mode == control::MotionMode::kNoSafeRegion) ++m.no_safe_region_steps;
      frame_robots[k].goal = command.goal;
      frame_robots[k].mode = command.mode;
      truth[k] = ClampToEnvironment(s, truth[k] + command.velocity * s.time_step);
    }
    // 3. Localize.
    for (int k = 0; k < n; ++k) {
      errors[k].Step(localization_rng);
      estimates[k] = estimate_of(k);
    }
    // 4. Cells.
    cells = ComputeCells(s, environment, estimates, rho, m.b_buffer);
    // 5. Filter.
    if (tracker) {
      std::vector<agent::PhdRobotStep> scans;
      for (int k = 0; k < n; ++k) {
        scans.push_back({{k, estimates[k], rho[k]}, tracker->sensor().Simulate(truth[k], targets->positions(), measurement_rng)});
      }
      tracker->Step(step, TeamFromDiagram(cells.robots, s.method == Method::kBaseline, environment.diameter()), scans);
      estimated_targets = phd::ExtractTargetPositions(tracker->grid(), tracker->weights());
      const double ospa = metrics::Ospa(targets->positions(), estimated_targets, s.metrics.ospa_cutoff, s.metrics.ospa_order);
      result.ospa_series.push_back(ospa);
      if (time >= s.metrics.from - 1e-9 * s.time_step) {
        ospa_sum += ospa;
        ++ospa_count;
      }
    }
    // 6. Metrics.
    observe();
    if (density && step % sample_every == 0 && time >= s.metrics.from - 1e-9 * s.time_step) {
      const double radius = s.density.dense_sigmas * s.density.sigma;
      osp_sum += metrics::OptimizedRobotProportion(estimates, density->means(), radius);
      dip_sum += metrics::DenseInformationProportion(environment.polygon(), density->means(), radius);
      ++coverage_samples;
    }
    if (s.task == Task::kGoals) {
      for (int k = 0; k < n; ++k) {
        if (!reached[k] && (estimates[k] - s.robots.goals[k]).norm() <= s.robots.goal_tolerance) reached[k] = true;
      }
      if (!m.all_goals_time && std::all_of(reached.begin(), reached.end(), [](bool r) { return r; })) m.all_goals_time = time;
    }
    record(time);
    if (options.progress) options.progress(step, steps);
  }

  m.collisions = collisions.stats();
  if (tracker) {
    m.ospa_mean = ospa_count > 0 ? ospa_sum / ospa_count : 0.0;
    m.ospa_final = result.ospa_series.empty() ? 0.0 : result.ospa_series.back();
    const agent::PhdTraffic traffic = tracker->Traffic();
    m.messages_per_robot_step = static_cast<double>(traffic.messages) / (static_cast<double>(n) * steps);
    m.bytes_per_robot_step = static_cast<double>(traffic.bytes) / (static_cast<double>(n) * steps);
    m.oracle_mismatches = tracker->mismatches();
  }
  if (density && coverage_samples > 0) {
    m.osp = osp_sum / coverage_samples;
    m.dip = dip_sum / coverage_samples;
  }
  if (s.task == Task::kGoals) m.reached_goals = static_cast<int>(std::count(reached.begin(), reached.end(), true));

  Snapshot& snap = result.final_snapshot;
  snap.frame = Frame{steps * s.time_step, frame_robots, world_points()};
  snap.cells = cells.owned;
  for (const geometry::RobotCells& c : cells.robots) snap.cars.push_back(s.method == Method::kCuv ? c.car : std::nullopt);
  if (tracker) snap.phd = tracker->weights();
  snap.estimated_targets = estimated_targets;
  return result;
}

nlohmann::json MetricsJson(const SimScenario& s, const TrialMetrics& m) {
  nlohmann::json j;
  j["scenario"] = s.name;
  j["method"] = std::string(MethodName(s.method));
  j["task"] = std::string(TaskName(s.task));
  j["seed"] = s.seed;
  j["robots"] = s.robots.count;
  j["steps"] = m.steps;
  j["b_buffer"] = m.b_buffer;
  const metrics::CollisionStats& c = m.collisions;
  j["collisions"] = c.ball_overlap_events;
  j["collision_pair_steps"] = c.ball_overlap_pair_steps;
  j["contacts"] = c.contact_events;
  j["contact_pair_steps"] = c.contact_pair_steps;
  j["min_ball_gap"] = std::isfinite(c.min_ball_gap) ? nlohmann::json(c.min_ball_gap) : nlohmann::json(nullptr);
  j["min_true_distance"] = std::isfinite(c.min_true_distance) ? nlohmann::json(c.min_true_distance) : nlohmann::json(nullptr);
  j["deadlock_avoidance_steps"] = m.deadlock_avoidance_steps;
  j["no_safe_region_steps"] = m.no_safe_region_steps;
  const auto put = [&j](const char* key, const auto& value) {
    if (value) j[key] = *value;
  };
  put("ospa_mean", m.ospa_mean);
  put("ospa_final", m.ospa_final);
  put("osp", m.osp);
  put("dip", m.dip);
  put("reached_goals", m.reached_goals);
  if (s.task == Task::kGoals) {
    j["goals"] = s.robots.count;
    j["all_goals_reached"] = m.reached_goals && *m.reached_goals == s.robots.count;
    j["all_goals_time"] = m.all_goals_time ? nlohmann::json(*m.all_goals_time) : nlohmann::json(nullptr);
  }
  put("messages_per_robot_step", m.messages_per_robot_step);
  put("bytes_per_robot_step", m.bytes_per_robot_step);
  put("oracle_mismatches", m.oracle_mismatches);
  return j;
}

}  // namespace cuvtrack::sim
