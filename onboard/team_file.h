#pragma once
/// @file
/// A robot's configuration file: what every robot of a team is set up with before its first
/// tick (robot::RobotConfig), as one JSON document the whole team shares. The robot node
/// (turtlebot3/) reads it from its `~team` parameter; the harness writes it from a simulation
/// scenario (`cuv team`) and builds its own robots from the same values, through the same
/// MakeRobotConfig, so a robot on ROS and one in the virtual network are configured alike.
///
///   {"cuv_team": 1, "team_size": 4, "time_step": 1.0, "method": "cuv",
///    "environment": [[0,0],[4,0],[4,4],[0,4]], "b_buffer": 0.05, "comm_range": 6.0,
///    "max_rho": 0.1, "confidence_c": 2.0, "motion": {"gain": 1.0, "max_speed": 0.2,
///    "deadlock_step": 0.0}, "robots": [{"arrival_tolerance": 0.01, "goal": null}, …],
///    "tracking": {…phd_params_json.h…} | null, "density": {"sigma": 1, "cutoff_sigmas": 5} | null,
///    "silence": {"stale_beacon_epochs": 2, "degrade_on_deadline": true, "retransmit": true}}
///
/// Every key is required and no other is allowed; numbers are finite.

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/agent/phd_agent.h"
#include "core/control/robot_decision.h"
#include "core/geometry/environment.h"
#include "core/phd/phd_filter.h"
#include "core/robot/robot_agent.h"
#include "core/robot/robot_config.h"

namespace cuvtrack::onboard {

/// Version of the "cuv_team" field.
inline constexpr int kTeamFileVersion = 1;

/// For how many epochs a silent robot still shapes its neighbours' cells by default
/// (robot::RobotConfig::stale_beacon_epochs), on robots and in the harness alike.
inline constexpr int kDefaultStaleBeaconEpochs = 2;

/// A malformed team file: "<field>: <problem>".
class TeamFileError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// What one robot is given that the others are not.
struct RobotEntry {
  double arrival_tolerance = 1e-6;       ///< control::MotionParams::arrival_tolerance, m.
  std::optional<geometry::Vec2> goal;    ///< The fixed goal of the antipodal experiment.
};

/// The whole team's configuration.
struct TeamFile {
  double time_step = 1.0;                               ///< Δt, s.
  control::CellMethod method = control::CellMethod::kCuv;
  std::vector<geometry::Vec2> environment;              ///< E, counter-clockwise.
  double b_buffer = 0.0;                                ///< b of Def. 4, m.
  double comm_range = 1e300;                            ///< r_comm, m.
  double max_rho = 0.0;                                 ///< ρ̄ ≥ every robot's ρ, m.
  double confidence_c = 1.0;                            ///< ρ = c √λ_max(Σ) of a pose's covariance.
  double gain = 1.0;                                    ///< k of u = −k(q̂ − q*), 1/s.
  double max_speed = 0.0;                               ///< v_max, m/s.
  double deadlock_step = 0.0;                           ///< Alg. 8's step (0: the default rule).
  std::vector<RobotEntry> robots;                       ///< One per robot, by id.
  std::optional<phd::PhdParams> tracking;               ///< The PHD models when the team tracks.
  double density_sigma = 0.0;                           ///< > 0 when it covers a density.
  double density_cutoff_sigmas = 5.0;
  int stale_beacon_epochs = kDefaultStaleBeaconEpochs;  ///< robot::RobotConfig::stale_beacon_epochs.
  bool degrade_on_deadline = true;                      ///< robot::RobotConfig::degrade_on_deadline.
  bool retransmit = true;                               ///< robot::RobotConfig::retransmit.
  [[nodiscard]] int team_size() const { return static_cast<int>(robots.size()); }
};

/// What the robots of one process share, built once: E and the PHD models.
struct TeamModels {
  std::shared_ptr<const geometry::Environment> environment;
  std::shared_ptr<const agent::PhdContext> phd;  ///< Null unless the team tracks.
};

/// Builds E and the PHD models. Throws TeamFileError naming what the models refuse.
[[nodiscard]] TeamModels MakeTeamModels(const TeamFile& team);

/// Robot `id`'s configuration. Throws std::invalid_argument for an id outside the team.
[[nodiscard]] robot::RobotConfig MakeRobotConfig(const TeamFile& team, const TeamModels& models, int id);

/// Every robot of the team, sharing one TeamModels.
[[nodiscard]] std::vector<robot::RobotAgent> MakeTeamRobots(const TeamFile& team);

/// Parses a team file's text. Throws TeamFileError "<field>: <problem>" on malformed JSON, a
/// repeated, missing, unknown or mistyped key, a number that is not finite or out of range,
/// an environment that is not a simple polygon, or PHD models the filter refuses.
[[nodiscard]] TeamFile ParseTeamFile(std::string_view text);

/// Largest team file read (bytes).
inline constexpr std::int64_t kMaxTeamFileBytes = 64 << 20;

/// Reads and parses the team file at `path`: a regular file of at most kMaxTeamFileBytes
/// (a FIFO, device or directory is refused before it is opened). Throws TeamFileError
/// "<path>: <field>: <problem>".
[[nodiscard]] TeamFile ReadTeamFile(const std::string& path);

/// The team file's text (one line, keys sorted, numbers exact: they parse back to the same bits).
[[nodiscard]] std::string FormatTeamFile(const TeamFile& team);

/// The team file as the JSON value that FormatTeamFile prints (a recording's header embeds it).
[[nodiscard]] nlohmann::json TeamFileJson(const TeamFile& team);

}  // namespace cuvtrack::onboard
