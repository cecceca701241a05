/// @file
/// cuvtrack_ros_check: checks a ROS run from the nodes' logs (epoch_log.h) against the
/// harness. Per epoch t = 1 … T: the team's PHD (the union of the robots' particles) equals,
/// bit for bit, phd::PhdFilter stepped on the scans and estimates the robots actually used;
/// every robot used the pose and scan of its own epoch; no two robots' balls overlap and no
/// bodies touch (metrics::CollisionCounter on the estimates, ρ and true positions); and the
/// mean OSPA over t = 1 … T lies within ±tolerance of the virtual-network run of the same
/// scenario for T steps (sim::RunTrial); every robot used fresh inputs and certified its cell.
///
/// What must equal the virtual network, and is checked bit for bit: the world at epoch 0 (the
/// true starts) and every robot's epoch-0 inputs (q̂ and ρ: the simulator publishes the
/// closed loop's step-0 estimates, and ρ = c √(σ²) = c σ exactly), hence its epoch-0 cell and
/// command. What may differ after that, and is held to the OSPA tolerance only: the scans (a
/// rendered 360-beam lidar and marker detection instead of the sensor model's draws) and the
/// motion (a unicycle arc within the Burger's limits instead of the holonomic step).
///
/// Usage: cuvtrack_ros_check [--lossy] <scenario.json> <steps> <ospa tolerance> <world log> <robot log>…
/// Prints one line of numbers; exit status 0 when every check holds. --lossy (a run over a relay
/// that loses messages, with degraded epochs) keeps the logs', the collision and the OSPA checks
/// and drops those that only a lossless lockstep run meets: the bitwise filter, fresh inputs,
/// certified cells and the epoch-0 equality.

#include <bit>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "core/metrics/collisions.h"
#include "core/metrics/ospa.h"
#include "core/phd/extraction.h"
#include "core/phd/phd_filter.h"
#include "harness/sim/sim_scenario.h"
#include "harness/sim/trial.h"
#include "turtlebot3/epoch_log.h"

namespace cuvtrack::tb3 {
namespace {

struct Logs {
  std::map<int, WorldRecord> world;                     // by epoch
  std::map<std::pair<int, int>, EpochRecord> robots;    // by (epoch, robot)
  int malformed = 0;
};

void ReadLog(const std::string& path, Logs* logs) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  for (std::string line; std::getline(in, line);) {
    // The node's shutdown lines (RobotBridge::WriteCounters) are for people and the test script.
    if (line.empty() || line.rfind("counters ", 0) == 0 || line.rfind("waits ", 0) == 0 || line.rfind("record ", 0) == 0) continue;
    if (const std::optional<WorldRecord> w = ParseWorldRecord(line)) {
      logs->world[w->epoch] = *w;
    } else if (const std::optional<EpochRecord> r = ParseEpochRecord(line)) {
      logs->robots[{r->epoch, r->robot}] = *r;
    } else {
      ++logs->malformed;
    }
  }
}

bool SameBits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

int Check(int argc, char** argv) {
  const bool lossy = argc > 1 && std::string(argv[1]) == "--lossy";
  if (lossy) {
    --argc;
    ++argv;
  }
  if (argc < 6) {
    std::cerr << "usage: cuvtrack_ros_check [--lossy] <scenario.json> <steps> <ospa tolerance> <world log> <robot log>...\n";
    return 2;
  }
  sim::SimScenario scenario = sim::ReadSimScenario(argv[1]);
  const int steps = std::stoi(argv[2]);
  const double tolerance = std::stod(argv[3]);
  Logs logs;
  for (int k = 4; k < argc; ++k) ReadLog(argv[k], &logs);
  const int n = scenario.robots.count;
  phd::PhdFilter central(scenario.filter);
  metrics::CollisionCounter collisions(scenario.robots.body_radius);
  int missing = 0, mismatched_epochs = 0, stale = 0, uncertified = 0;
  double ospa_sum = 0.0;
  int ospa_count = 0;
  for (int t = 0; t <= steps; ++t) {
    const auto w = logs.world.find(t);
    std::vector<phd::SensorScan> scans;
    std::vector<metrics::RobotSample> team;
    std::vector<double> weights(central.weights().size(), -1.0);
    bool complete = w != logs.world.end();
    for (int k = 0; k < n && complete; ++k) {
      const auto r = logs.robots.find({t, k});
      if (r == logs.robots.end()) {
        complete = false;
        break;
      }
      const EpochRecord& e = r->second;
      scans.push_back({k, e.estimate, e.scan});
      team.push_back({k, e.estimate, e.rho, w->second.robots[k]});
      stale += (e.pose_stamp != e.tick_time || (t >= 1 && e.scan_stamp != e.tick_time)) ? 1 : 0;
      uncertified += e.certified ? 0 : 1;
      for (std::size_t j = 0; j < e.ids.size(); ++j) {
        const auto id = static_cast<std::size_t>(e.ids[j]);
        if (id >= weights.size()) throw std::runtime_error("particle id out of range");
        weights[id] = e.weights[j];
      }
    }
    if (!complete) {
      ++missing;
      continue;
    }
    collisions.Observe(team);
    if (t == 0) continue;
    central.Step(scans);
    const std::span<const double> expected = central.weights();
    if (!std::equal(expected.begin(), expected.end(), weights.begin(), weights.end(), SameBits)) ++mismatched_epochs;
    const std::vector<geometry::Vec2> estimated = phd::ExtractTargetPositions(central.grid(), weights);
    ospa_sum += metrics::Ospa(w->second.targets, estimated, scenario.metrics.ospa_cutoff, scenario.metrics.ospa_order);
    ++ospa_count;
  }
  scenario.duration = steps * scenario.time_step;
  sim::TrialOptions options;
  options.record_frames = true;
  const sim::TrialResult virtual_run = sim::RunTrial(scenario, options);
  int start_mismatches = 0;
  const auto w0 = logs.world.find(0);
  for (int k = 0; k < n; ++k) {
    const auto r = logs.robots.find({0, k});
    const sim::RobotFrame& v = virtual_run.frames.at(0).robots.at(static_cast<std::size_t>(k));
    const bool same = r != logs.robots.end() && w0 != logs.world.end() && SameBits(r->second.estimate.x(), v.estimate.x()) &&
                      SameBits(r->second.estimate.y(), v.estimate.y()) && SameBits(r->second.rho, v.rho) &&
                      SameBits(w0->second.robots[k].x(), v.truth.x()) && SameBits(w0->second.robots[k].y(), v.truth.y());
    start_mismatches += same ? 0 : 1;
  }
  double virtual_sum = 0.0;
  for (const double x : virtual_run.ospa_series) virtual_sum += x;
  const double ospa_virtual = virtual_run.ospa_series.empty() ? 0.0 : virtual_sum / static_cast<double>(virtual_run.ospa_series.size());
  const double ospa_ros = ospa_count > 0 ? ospa_sum / ospa_count : 0.0;
  const metrics::CollisionStats& c = collisions.stats();
  std::printf(
      "ros_check: epochs %d missing %d malformed %d filter_mismatch_epochs %d stale_inputs %d uncertified %d "
      "ball_overlap_pair_steps %lld contact_pair_steps %lld min_ball_gap %.4f start_mismatches %d ospa_ros %.4f ospa_virtual %.4f\n",
      ospa_count, missing, logs.malformed, mismatched_epochs, stale, uncertified, static_cast<long long>(c.ball_overlap_pair_steps),
      static_cast<long long>(c.contact_pair_steps), c.min_ball_gap, start_mismatches, ospa_ros, ospa_virtual);
  const bool exact = mismatched_epochs == 0 && stale == 0 && uncertified == 0 && start_mismatches == 0;
  const bool ok = missing == 0 && logs.malformed == 0 && (lossy || exact) && c.ball_overlap_pair_steps == 0 &&
                  c.contact_pair_steps == 0 && ospa_count == steps && std::abs(ospa_ros - ospa_virtual) <= tolerance;
  return ok ? 0 : 1;
}

}  // namespace
}  // namespace cuvtrack::tb3

int main(int argc, char** argv) {
  try {
    return cuvtrack::tb3::Check(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "cuvtrack_ros_check: " << e.what() << "\n";
    return 2;
  }
}
