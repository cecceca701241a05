#pragma once
/// @file
/// From a scenario to a Model: the team geometry, each robot's region S and exchange set, the
/// agents of the chosen protocol, and the checks of the scenario's properties against
/// centralized oracles.

#include <cstdint>
#include <vector>

#include "core/agent/exchange_set.h"
#include "core/oracle/team_geometry.h"
#include "harness/network/phd_model.h"
#include "harness/network/run.h"
#include "harness/network/scenario.h"

namespace cuvtrack::network {

/// The centralized view of a scenario (the oracle side).
struct ProtocolSetup {
  oracle::TeamGeometry team;
  std::vector<geometry::Polygon> regions;                  ///< S_r, parallel to the robots.
  std::vector<std::vector<std::int32_t>> exchange_sets;    ///< E_r(S_r) by brute force, or as given.
};

/// Computes the team geometry, the regions and the exchange sets.
[[nodiscard]] ProtocolSetup ComputeSetup(const Scenario& scenario);

/// The model the harness explores. Properties: "exchange_set_exact" (every robot's FindExgSet
/// result equals the brute-force E_r(S_r)) and "exchange_complete" (every robot received the
/// data of every other member of its E_r).
[[nodiscard]] Model BuildModel(const Scenario& scenario, const ProtocolSetup& setup);

/// The PHD run a scenario of a PHD protocol describes (its "phd" options, the robots as the
/// team at epoch 0). @throws std::invalid_argument for other protocols.
[[nodiscard]] PhdScenario ToPhdScenario(const Scenario& scenario);

/// BuildModel(scenario, ComputeSetup(scenario)); for the PHD protocols BuildPhdModel of
/// ToPhdScenario with the scenario's properties.
[[nodiscard]] Model BuildModel(const Scenario& scenario);

}  // namespace cuvtrack::network
