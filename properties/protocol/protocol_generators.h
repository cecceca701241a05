#pragma once
/// @file
/// RapidCheck generators for the protocol properties: teams with regions S (CUV cells,
/// expanded cells, sensor discs) on top of the geometry generators, and asymmetric exchange
/// sets for Alg. 7.

#include <ostream>
#include <vector>

#include <rapidcheck.h>

#include "harness/network/scenario.h"
#include "properties/generators.h"

namespace cuvtrack::properties {

/// A team and the kind of region each robot looks for its exchange set with.
struct ExchangeCase {
  Scenario team;
  network::RegionKind region = network::RegionKind::kCuv;
  double expansion = 0.0;             ///< For kExpanded.
  std::vector<double> sensor_ranges;  ///< For kSensor, parallel to team.robots.
};

/// Prints the case as a `cuv explore` scenario (protocol find_exchange_set), 17 digits.
void showValue(const ExchangeCase& value, std::ostream& os);

/// Teams of 2 … max_robots robots from GenScenario (random and adversarial placements and
/// radii) with a random region kind: expansions up to 0.3 diam(E), sensor ranges up to
/// 0.6 diam(E), mixed per robot (so that exchange sets are asymmetric).
[[nodiscard]] rc::Gen<ExchangeCase> GenExchangeCase(int max_robots);

/// The case as a validated network::Scenario running `protocol`.
[[nodiscard]] network::Scenario ToNetworkScenario(const ExchangeCase& value, network::Protocol protocol);

/// Exchange sets for robots at indices 0 … n−1, n ∈ [min_robots, max_robots]: E_r contains r
/// and each other robot independently with a per-case density, so sets are usually
/// asymmetric. Sizes are uniform except that max_robots is half as likely (exhaustive search
/// cost). The robots carry sparse ids in random order (GenSparseIds), and each set is listed
/// in random order, so index order, listing order and id order all differ.
struct ExchangeSets {
  std::vector<std::vector<int>> sets;  ///< Robot indices, in listing order.
  std::vector<int> ids;                ///< ids[k] of the robot at index k.
};

/// Prints the sets as the "exchange_sets" array of a scenario.
void showValue(const ExchangeSets& value, std::ostream& os);

/// See ExchangeSets.
[[nodiscard]] rc::Gen<ExchangeSets> GenExchangeSets(int min_robots, int max_robots);

/// A scenario of the robots (listed by index, with their ids) on a line with the given explicit exchange sets.
[[nodiscard]] network::Scenario SetsScenario(const ExchangeSets& value, network::Protocol protocol);

}  // namespace cuvtrack::properties
