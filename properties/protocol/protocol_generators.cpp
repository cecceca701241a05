#include "properties/protocol/protocol_generators.h"

#include <iomanip>

namespace cuvtrack::properties {
namespace {

nlohmann::json CaseJson(const ExchangeCase& value) {
  nlohmann::json doc;
  nlohmann::json environment = nlohmann::json::array();
  for (const Vec2& p : value.team.environment) environment.push_back({p.x(), p.y()});
  doc["environment"] = environment;
  nlohmann::json robots = nlohmann::json::array();
  for (std::size_t k = 0; k < value.team.robots.size(); ++k) {
    const RobotEstimate& r = value.team.robots[k];
    nlohmann::json robot = {{"id", r.id}, {"position", {r.position.x(), r.position.y()}}, {"rho", r.rho}};
    if (value.region == network::RegionKind::kSensor) robot["sensor_range"] = value.sensor_ranges[k];
    robots.push_back(robot);
  }
  doc["robots"] = robots;
  doc["protocol"] = "find_exchange_set";
  constexpr const char* kRegions[] = {"cuv", "expanded", "sensor"};
  doc["region"] = kRegions[static_cast<int>(value.region)];
  if (value.region == network::RegionKind::kExpanded) doc["expansion"] = value.expansion;
  return doc;
}

nlohmann::json SetsJson(const ExchangeSets& value) {
  nlohmann::json sets = nlohmann::json::array();
  for (std::size_t k = 0; k < value.sets.size(); ++k) {
    std::vector<int> members;
    for (const int j : value.sets[k]) members.push_back(value.ids[static_cast<std::size_t>(j)]);
    sets.push_back({{"id", value.ids[k]}, {"set", members}});
  }
  return sets;
}

}  // namespace

void showValue(const ExchangeCase& value, std::ostream& os) {
  os << "family " << value.team.family << ": " << CaseJson(value).dump();
}

rc::Gen<ExchangeCase> GenExchangeCase(int max_robots) {
  return rc::gen::exec([max_robots] {
    ExchangeCase c;
    c.team = *GenScenario(Placement::kAny, RhoMode::kAny, max_robots, 2);
    const double diameter = PolygonDiameter(c.team.environment);
    c.region = *rc::gen::element(network::RegionKind::kCuv, network::RegionKind::kExpanded, network::RegionKind::kSensor);
    c.expansion = *GenUniform(0.0, 0.3 * diameter);
    const double typical = *GenUniform(0.02 * diameter, 0.6 * diameter);
    for (std::size_t k = 0; k < c.team.robots.size(); ++k) c.sensor_ranges.push_back(typical * *GenUniform(0.2, 1.0));
    return c;
  });
}

network::Scenario ToNetworkScenario(const ExchangeCase& value, network::Protocol protocol) {
  nlohmann::json doc = CaseJson(value);
  doc["protocol"] = std::string(network::ProtocolName(protocol));
  return network::ParseScenarioJson(doc);
}

void showValue(const ExchangeSets& value, std::ostream& os) { os << "exchange_sets " << SetsJson(value).dump(); }

rc::Gen<ExchangeSets> GenExchangeSets(int min_robots, int max_robots) {
  return rc::gen::exec([min_robots, max_robots] {
    // Uniform team size, except that the largest (and costliest to explore) is half as likely.
    int n = min_robots + static_cast<int>(*GenIndex(static_cast<std::size_t>(max_robots - min_robots + 1)));
    if (n == max_robots && n > min_robots && *GenIndex(2) == 0) n = max_robots - 1;
    const double density = *rc::gen::element(0.2, 0.5, 0.8, 1.0);
    ExchangeSets value;
    for (int r = 0; r < n; ++r) {
      std::vector<int> set;
      for (int j = 0; j < n; ++j) {
        if (j == r || *GenUniform(0.0, 1.0) < density) set.push_back(j);
      }
      for (std::size_t k = set.size(); k > 1; --k) std::swap(set[k - 1], set[*GenIndex(k)]);
      value.sets.push_back(std::move(set));
    }
    value.ids = *GenSparseIds(static_cast<std::size_t>(n));
    return value;
  });
}

network::Scenario SetsScenario(const ExchangeSets& value, network::Protocol protocol) {
  nlohmann::json doc;
  doc["environment"] = {{0, 0}, {100, 0}, {100, 10}, {0, 10}};
  doc["protocol"] = std::string(network::ProtocolName(protocol));
  nlohmann::json robots = nlohmann::json::array();
  for (std::size_t k = 0; k < value.sets.size(); ++k) {
    robots.push_back({{"id", value.ids[k]}, {"position", {1.0 + 4.0 * static_cast<double>(k), 5.0}}, {"rho", 0.1}});
  }
  doc["robots"] = robots;
  doc["exchange_sets"] = SetsJson(value);
  return network::ParseScenarioJson(doc);
}

}  // namespace cuvtrack::properties
