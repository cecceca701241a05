#pragma once
/// @file
/// The distributed PHD filter as a harness Model: a team moving over a few epochs, simulated
/// scans, the agents (agent::PhdAgent), and the checks of their particles against the
/// centralized oracle (phd::PhdFilter) after every epoch.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/agent/phd_agent.h"
#include "core/geometry/environment.h"
#include "harness/network/run.h"

namespace cuvtrack::network {

/// Property names of the PHD model.
inline constexpr const char* kPhdMatchesCentralized = "phd_matches_centralized";
inline constexpr const char* kNoDoubleCounting = "no_double_counting";
inline constexpr const char* kParticlesConserved = "particles_conserved";

/// A PHD run: models, environment (the grid rectangle), the team at epochs 0 … T and the true
/// targets at epochs 1 … T.
struct PhdScenario {
  phd::PhdParams params;
  /// team[e]: the robots' estimates at epoch e (same ids, same order every epoch); the filter
  /// uses q̂ as the sensor position and the scans are simulated from q̂ too.
  std::vector<std::vector<geometry::RobotEstimate>> team;
  /// targets[e − 1]: true target positions at epoch e.
  std::vector<std::vector<geometry::Vec2>> targets;
  /// Seed of the measurement simulation (one std::mt19937_64, robots in order per epoch).
  std::uint64_t seed = 1;
  agent::PhdVariant variant = agent::PhdVariant::kFixed;
};

/// The environment of a scenario: its grid rectangle.
[[nodiscard]] geometry::Environment PhdEnvironment(const phd::PhdParams& params);

/// Agents' configurations and the oracle's posterior after every epoch.
struct PhdSetup {
  std::shared_ptr<const agent::PhdContext> context;
  std::vector<agent::PhdAgentConfig> configs;
  /// oracle[e − 1]: phd::PhdFilter weights after epoch e.
  std::vector<std::vector<double>> oracle;
};

/// Simulates the scans, runs the oracle and plans every agent (oracle::ComputePhdPlans).
/// @throws std::invalid_argument for an invalid team or parameters.
[[nodiscard]] PhdSetup ComputePhdSetup(const PhdScenario& scenario);

/// The findings of `properties` (names above) on a world of PhdAgents that all finished:
///  - phd_matches_centralized: after every epoch the union of the particles (one copy per id)
///    equals the oracle bitwise;
///  - no_double_counting: all copies of a particle agree bitwise, each particle has exactly one
///    designated holder, every gathered particle arrived exactly once, and the expected target
///    count fl(Σ w) equals the oracle's bitwise;
///  - particles_conserved: each robot holds exactly the particles of its cell, nothing
///    requested went missing, nothing unrequested arrived, and the cells cover the grid.
[[nodiscard]] std::vector<Finding> CheckPhd(const World& world, const PhdSetup& setup,
                                            const std::vector<std::string>& properties);

/// What CheckPhd examined in `world`: for no_double_counting and particles_conserved the
/// particle copies held at the end of each epoch (Σ over epochs and robots), for
/// phd_matches_centralized the particle-epochs compared with the oracle (N·T).
[[nodiscard]] ExaminedCounts ExaminedPhd(const World& world, const PhdSetup& setup, const std::vector<std::string>& properties);

/// The model: agents from ComputePhdSetup, check = CheckPhd, examined = ExaminedPhd.
/// `properties` defaults to all three.
[[nodiscard]] Model BuildPhdModel(const PhdScenario& scenario, std::vector<std::string> properties = {});

/// Knobs of a generated PHD scenario (all lengths in metres).
struct PhdGeneratorOptions {
  int robots = 3;
  int epochs = 2;
  int targets = 2;
  std::uint64_t seed = 1;
  double width = 12.0;
  double height = 12.0;
  double resolution = 1.0;
  double sensor_range = 3.0;
  double rho_min = 0.1;
  double rho_max = 0.5;
  /// Largest robot move per epoch.
  double robot_step = 1.0;
  /// Robot positions snapped to multiples of resolution / 2, so that with equal ρ cell
  /// boundaries run through particle centres.
  bool grid_aligned = false;
  /// Random-walk targets (v_max = 1 m/s, Δt = 1 s, boundary births) or static ones.
  bool dynamic_targets = true;
  agent::PhdVariant variant = agent::PhdVariant::kFixed;
  /// Lower-left corner of the grid.
  geometry::Vec2 origin = geometry::Vec2::Zero();
  /// Expected clutter count per scan.
  double clutter_rate = 0.04;
  /// The team at epoch 0; drawn (`robots` of them, ids 0 … n−1) when empty.
  std::vector<geometry::RobotEstimate> initial;
};

/// A scenario drawn from the options with portable draws: robots uniform in the grid with
/// disjoint balls, moving by at most robot_step per epoch; targets uniform, moving by at most
/// v_max Δt (or starting from `initial`). @throws std::invalid_argument if the robots cannot
/// be placed.
[[nodiscard]] PhdScenario GeneratePhdScenario(const PhdGeneratorOptions& options);

/// Messages and wire bytes the team sent, summed over robots.
[[nodiscard]] agent::PhdTraffic TotalTraffic(const World& world);

}  // namespace cuvtrack::network
