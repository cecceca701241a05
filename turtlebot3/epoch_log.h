#pragma once
/// @file
/// The line formats the ROS nodes log for the checker: what a robot node fed its agent and what
/// the agent produced per epoch, and what the simulator's world was per epoch. Reals are
/// written as hexadecimal floating point (%a), so a record read back is bitwise the one written.
///
///   robot <i> epoch <t> tick <time> pose <stamp> scan <stamp> est <x> <y> rho <ρ> certified <0|1>
///         z <n> (<r> <b>)… p <m> (<id> <w>)…
///   world <t> time <time> robots <n> (<x> <y>)… targets <m> (<x> <y>)…

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/geometry/types.h"
#include "core/phd/sensor_model.h"

namespace cuvtrack::tb3 {

/// One robot's epoch.
struct EpochRecord {
  int robot = 0;
  int epoch = 0;
  double tick_time = 0.0;   ///< ROS time of the tick, s.
  double pose_stamp = 0.0;  ///< Stamp of the amcl_pose used.
  double scan_stamp = 0.0;  ///< Stamp of the scan used (−1: none).
  geometry::Vec2 estimate = geometry::Vec2::Zero();
  double rho = 0.0;
  bool certified = true;
  std::vector<phd::Measurement> scan = {};  ///< Z_i^t as the agent got it (world bearings).
  std::vector<std::int32_t> ids = {};  ///< Its particles after the epoch.
  std::vector<double> weights = {};    ///< Parallel to ids.
  [[nodiscard]] bool operator==(const EpochRecord&) const = default;
};

/// The simulated world at epoch t (the state the epoch's sensor messages came from).
struct WorldRecord {
  int epoch = 0;
  double time = 0.0;
  std::vector<geometry::Vec2> robots;   ///< True positions.
  std::vector<geometry::Vec2> targets;  ///< True targets.
  [[nodiscard]] bool operator==(const WorldRecord&) const = default;
};

[[nodiscard]] std::string FormatEpochRecord(const EpochRecord& record);
[[nodiscard]] std::string FormatWorldRecord(const WorldRecord& record);
/// nullopt for a line of another kind or a malformed one.
[[nodiscard]] std::optional<EpochRecord> ParseEpochRecord(std::string_view line);
[[nodiscard]] std::optional<WorldRecord> ParseWorldRecord(std::string_view line);

}  // namespace cuvtrack::tb3
