#pragma once
/// @file
/// Scenario files for `cuv explore`: a team (explicit or generated), a protocol, the regions
/// S, and the properties to check. Parsing is strict: an unknown, missing or mistyped field is
/// a ScenarioError naming it.
///
/// @code{.json}
/// {"environment": [[0,0],[10,0],[10,10],[0,10]],
///  "robots": [{"id": 0, "position": [2,3], "rho": 0.3, "sensor_range": 2.5}, ...],
///  "protocol": "sequential",
///  "region": "sensor",
///  "properties": ["exchange_complete"]}
/// @endcode
/// Instead of "robots": "generator": {"count": 10, "seed": 7, "rho": [0.1, 0.4],
/// "sensor_range": [1, 3]} (positions uniform in E, balls disjoint). Optional keys:
/// "region" ("cuv" default, "expanded" with "expansion" ≥ 0, "sensor" needing every robot's
/// sensor_range), "exchange_sets" ([{"id": 0, "set": [0, 1]}, ...], sequential protocols and
/// naive_blocking only: replaces the geometric E_r), "properties", "phd" (PHD protocols only,
/// see PhdOptions; their properties are phd_matches_centralized, no_double_counting and
/// particles_conserved).

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/geometry/environment.h"
#include "core/geometry/types.h"
#include "harness/network/strict_json.h"

namespace cuvtrack::network {

/// Which agents run.
enum class Protocol : std::uint8_t {
  kFindExchangeSet,                 ///< "find_exchange_set": exact FindExgSet (ships).
  kFindExchangeSetPaper,            ///< "find_exchange_set_paper": Alg. 3 as printed.
  kFindExchangeSetPaperFixedRegion, ///< "find_exchange_set_paper_fixed_region": S kept, Voronoi walk.
  kSequential,                      ///< "sequential": fixed Alg. 7 (ships).
  kSequentialPaper,                 ///< "sequential_paper": Alg. 7 as printed.
  kNaiveBlocking,                   ///< "naive_blocking": blocking service calls (Sec. 6.1).
  kPhd,                             ///< "phd": the fixed distributed PHD filter (ships).
  kPhdPaperNoBarrier,               ///< "phd_paper_no_barrier": Alg. 4/5 without a barrier.
  kPhdPaperShortcut,                ///< "phd_paper_shortcut": Alg. 6 with its local shortcut.
};

/// True for the PHD filter protocols.
[[nodiscard]] bool IsPhdProtocol(Protocol protocol);

/// The scenario name of a protocol.
[[nodiscard]] std::string_view ProtocolName(Protocol protocol);

/// What S is for robot r.
enum class RegionKind : std::uint8_t {
  kCuv,       ///< S = C_r (exchange sets symmetric).
  kExpanded,  ///< S = C_r grown by `expansion` (Alg. 5's C̃_r).
  kSensor,    ///< S = a polygon around the sensor disc B(q̂_r, sensor_range_r) (asymmetric).
};

/// The "phd" object of a PHD scenario: the grid is the environment's bounding rectangle (which
/// must be axis-aligned, its sides multiples of `resolution`); robots start where "robots" or
/// "generator" put them and move by at most `robot_step` per epoch (portable draws from
/// `seed`); `targets` targets start uniform and random-walk or stay. Defaults in brackets.
/// Limits: at most 250000 particles, clutter_rate ≤ 1000.
struct PhdOptions {
  double resolution = 1.0;     ///< "resolution" [1 m, paper].
  int epochs = 2;              ///< "epochs" [2], 1 … 100.
  int targets = 3;             ///< "targets" [3].
  std::uint64_t seed = 1;      ///< "seed" [1]: robot moves, targets and measurements.
  double robot_step = 1.0;     ///< "robot_step" [1 m].
  double sensor_range = 3.0;   ///< "sensor_range" [3 m; the paper's 6 m suits its 60 m field].
  bool dynamic_targets = true; ///< "target_motion": "random_walk" [default] or "static".
  double clutter_rate = 0.04;  ///< "clutter_rate" [0.04 per scan, ours].
};

/// One robot of a scenario.
struct ScenarioRobot {
  int id = 0;
  geometry::Vec2 position = geometry::Vec2::Zero();
  double rho = 0.0;
  std::optional<double> sensor_range;
};

/// A validated scenario.
struct Scenario {
  geometry::Environment environment;
  std::vector<ScenarioRobot> robots;  ///< In file order (generated ones: ids 0..n−1).
  Protocol protocol = Protocol::kFindExchangeSet;
  RegionKind region = RegionKind::kCuv;
  double expansion = 0.0;
  /// Explicit exchange sets, parallel to `robots`, when the file gives them.
  std::optional<std::vector<std::vector<std::int32_t>>> exchange_sets;
  std::vector<std::string> properties;  ///< Always includes "deadlock_free".
  nlohmann::json source;                ///< The document as read (embedded in traces).
  std::optional<PhdOptions> phd;        ///< Set for the PHD protocols.
};

/// Parses JSON text (duplicate keys are an error). Throws ScenarioError.
[[nodiscard]] Scenario ParseScenario(std::string_view json_text);

/// Validates an already parsed document. Throws ScenarioError.
[[nodiscard]] Scenario ParseScenarioJson(const nlohmann::json& document);

/// Reads and parses a file. Throws ScenarioError (also when the file cannot be read).
[[nodiscard]] Scenario ReadScenario(const std::string& path);

}  // namespace cuvtrack::network
