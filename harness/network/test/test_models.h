#pragma once
/// @file
/// Small scenarios for the network tests, built from explicit exchange sets.

#include <string>
#include <vector>

#include "harness/network/protocol_model.h"

namespace cuvtrack::network::testing {

/// A scenario of robots 0..n−1 on a horizontal line in a 10 m square, with the given
/// protocol name and explicit exchange sets (one list per robot).
inline Scenario LineScenario(const std::string& protocol, const std::vector<std::vector<int>>& sets) {
  nlohmann::json doc;
  doc["environment"] = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  doc["protocol"] = protocol;
  nlohmann::json robots = nlohmann::json::array();
  nlohmann::json exchange = nlohmann::json::array();
  for (std::size_t k = 0; k < sets.size(); ++k) {
    robots.push_back({{"id", k}, {"position", {1.0 + 1.5 * static_cast<double>(k), 5.0}}, {"rho", 0.1}});
    exchange.push_back({{"id", k}, {"set", sets[k]}});
  }
  doc["robots"] = robots;
  doc["exchange_sets"] = exchange;
  return ParseScenarioJson(doc);
}

}  // namespace cuvtrack::network::testing
