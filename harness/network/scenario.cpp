#include "harness/network/scenario.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include "core/geometry/voronoi.h"
#include "core/phd/random.h"
#include "harness/network/draws.h"
#include "harness/network/strict_json.h"

namespace cuvtrack::network {
namespace {

using nlohmann::json;
using namespace json_fields;  // NOLINT: the field readers are this file's vocabulary

constexpr std::array<std::string_view, 9> kProtocolNames = {
    "find_exchange_set", "find_exchange_set_paper", "find_exchange_set_paper_fixed_region",
    "sequential",        "sequential_paper",        "naive_blocking",
    "phd",               "phd_paper_no_barrier",    "phd_paper_shortcut"};
constexpr std::array<std::string_view, 3> kRegionNames = {"cuv", "expanded", "sensor"};
constexpr std::array<std::string_view, 9> kTopKeys = {"environment", "robots",        "generator",  "protocol", "region",
                                                      "expansion",   "exchange_sets", "properties", "phd"};
constexpr std::array<std::string_view, 8> kPhdKeys = {"resolution", "epochs",       "targets",       "seed",
                                                      "robot_step", "sensor_range", "target_motion", "clutter_rate"};
constexpr int kMaxPhdParticles = 250000;
constexpr double kMaxClutterRate = 1000.0;
constexpr std::array<std::string_view, 2> kTargetMotions = {"random_walk", "static"};
constexpr std::array<std::string_view, 3> kPhdProperties = {"no_double_counting", "particles_conserved",
                                                            "phd_matches_centralized"};
constexpr std::array<std::string_view, 4> kRobotKeys = {"id", "position", "rho", "sensor_range"};
constexpr std::array<std::string_view, 4> kGeneratorKeys = {"count", "seed", "rho", "sensor_range"};

geometry::Environment ParseEnvironment(const json& value) {
  if (!value.is_array()) throw ScenarioError("environment", "not an array of [x, y] points");
  std::vector<geometry::Vec2> vertices;
  for (std::size_t k = 0; k < value.size(); ++k) vertices.push_back(Point(value[k], "environment[" + std::to_string(k) + "]"));
  try {
    return geometry::Environment(std::move(vertices));
  } catch (const std::invalid_argument& e) {
    throw ScenarioError("environment", e.what());
  }
}

std::vector<ScenarioRobot> ParseRobots(const json& value) {
  if (!value.is_array() || value.empty()) throw ScenarioError("robots", "not a non-empty array");
  std::vector<ScenarioRobot> robots;
  for (std::size_t k = 0; k < value.size(); ++k) {
    const std::string where = "robots[" + std::to_string(k) + "]";
    const json& r = value[k];
    if (!r.is_object()) throw ScenarioError(where, "not an object");
    CheckKeys(r, kRobotKeys, where);
    ScenarioRobot robot;
    robot.id = Integer(Require(r, "id", where), where + ".id");
    robot.position = Point(Require(r, "position", where), where + ".position");
    robot.rho = NonNegative(Require(r, "rho", where), where + ".rho");
    if (r.contains("sensor_range")) robot.sensor_range = NonNegative(r["sensor_range"], where + ".sensor_range");
    robots.push_back(robot);
  }
  return robots;
}

// Uniform positions in E with disjoint balls; portable draws only.
std::vector<ScenarioRobot> Generate(const json& value, const geometry::Environment& environment) {
  if (!value.is_object()) throw ScenarioError("generator", "not an object");
  CheckKeys(value, kGeneratorKeys, "generator");
  const int count = Integer(Require(value, "count", "generator"), "generator.count", 1, 1000);
  const int seed = Integer(Require(value, "seed", "generator"), "generator.seed");
  const auto [rho_lo, rho_hi] = Range(Require(value, "rho", "generator"), "generator.rho");
  std::optional<std::pair<double, double>> sensor;
  if (value.contains("sensor_range")) sensor = Range(value["sensor_range"], "generator.sensor_range");
  geometry::Vec2 lo = environment.polygon().front();
  geometry::Vec2 hi = lo;
  for (const geometry::Vec2& p : environment.polygon()) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  std::mt19937_64 rng(Mix64(static_cast<std::uint64_t>(seed)));
  std::vector<ScenarioRobot> robots;
  for (int attempt = 0; static_cast<int>(robots.size()) < count; ++attempt) {
    if (attempt > 100000) throw ScenarioError("generator", "cannot place " + std::to_string(count) + " robots with disjoint balls");
    ScenarioRobot r;
    r.id = static_cast<int>(robots.size());
    r.position = phd::UniformInBox(rng, lo, hi);
    r.rho = phd::UniformReal(rng, rho_lo, rho_hi);
    if (sensor) r.sensor_range = phd::UniformReal(rng, sensor->first, sensor->second);
    if (!environment.Contains(r.position)) continue;
    const bool clear = std::all_of(robots.begin(), robots.end(), [&r](const ScenarioRobot& o) {
      return (o.position - r.position).norm() > o.rho + r.rho + 1e-6;
    });
    if (clear) robots.push_back(r);
  }
  return robots;
}

std::vector<std::vector<std::int32_t>> ParseExchangeSets(const json& value, const std::vector<ScenarioRobot>& robots) {
  if (!value.is_array()) throw ScenarioError("exchange_sets", "not an array");
  std::vector<std::optional<std::vector<std::int32_t>>> sets(robots.size());
  auto index_of = [&robots](int id) -> std::optional<std::size_t> {
    for (std::size_t k = 0; k < robots.size(); ++k) {
      if (robots[k].id == id) return k;
    }
    return std::nullopt;
  };
  for (std::size_t k = 0; k < value.size(); ++k) {
    const std::string where = "exchange_sets[" + std::to_string(k) + "]";
    const json& entry = value[k];
    if (!entry.is_object()) throw ScenarioError(where, "not an object");
    for (const auto& [key, v] : entry.items()) {
      if (key != "id" && key != "set") throw ScenarioError(where + "." + key, "unknown key");
    }
    const int id = Integer(Require(entry, "id", where), where + ".id");
    const std::optional<std::size_t> index = index_of(id);
    if (!index) throw ScenarioError(where + ".id", "no robot " + std::to_string(id));
    if (sets[*index]) throw ScenarioError(where + ".id", "robot " + std::to_string(id) + " listed twice");
    const json& list = Require(entry, "set", where);
    if (!list.is_array()) throw ScenarioError(where + ".set", "not an array of ids");
    std::vector<std::int32_t> ids;
    for (std::size_t j = 0; j < list.size(); ++j) {
      const int member = Integer(list[j], where + ".set[" + std::to_string(j) + "]");
      if (!index_of(member)) throw ScenarioError(where + ".set[" + std::to_string(j) + "]", "no robot " + std::to_string(member));
      ids.push_back(member);
    }
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    sets[*index] = std::move(ids);
  }
  std::vector<std::vector<std::int32_t>> result;
  for (std::size_t k = 0; k < robots.size(); ++k) {
    if (!sets[k]) throw ScenarioError("exchange_sets", "robot " + std::to_string(robots[k].id) + " has no entry");
    result.push_back(std::move(*sets[k]));
  }
  return result;
}

// The PHD protocols' properties: all three unless the file names some.
std::vector<std::string> ParsePhdProperties(const json* value) {
  std::vector<std::string> properties(kPhdProperties.begin(), kPhdProperties.end());
  if (value != nullptr) {
    if (!value->is_array()) throw ScenarioError("properties", "not an array of names");
    properties.clear();
    for (std::size_t k = 0; k < value->size(); ++k) {
      const std::string field = "properties[" + std::to_string(k) + "]";
      if (!(*value)[k].is_string()) throw ScenarioError(field, "not a string");
      const std::string name = (*value)[k].get<std::string>();
      if (name != "deadlock_free" && std::find(kPhdProperties.begin(), kPhdProperties.end(), name) == kPhdProperties.end()) {
        throw ScenarioError(field, "\"" + name + "\" does not apply to the PHD protocols (expected phd_matches_centralized, "
                                   "no_double_counting, particles_conserved or deadlock_free)");
      }
      if (std::find(properties.begin(), properties.end(), name) == properties.end()) properties.push_back(name);
    }
  }
  if (std::find(properties.begin(), properties.end(), "deadlock_free") == properties.end()) properties.push_back("deadlock_free");
  std::sort(properties.begin(), properties.end());
  return properties;
}

PhdOptions ParsePhd(const json* value) {
  PhdOptions o;
  if (value == nullptr) return o;
  if (!value->is_object()) throw ScenarioError("phd", "not an object");
  CheckKeys(*value, kPhdKeys, "phd");
  const json& v = *value;
  if (v.contains("resolution")) o.resolution = Positive(v["resolution"], "phd.resolution");
  if (v.contains("epochs")) o.epochs = Integer(v["epochs"], "phd.epochs", 1, 100);
  if (v.contains("targets")) o.targets = Integer(v["targets"], "phd.targets", 0, 1000);
  if (v.contains("seed")) o.seed = static_cast<std::uint64_t>(Integer(v["seed"], "phd.seed"));
  if (v.contains("robot_step")) o.robot_step = NonNegative(v["robot_step"], "phd.robot_step");
  if (v.contains("sensor_range")) o.sensor_range = Positive(v["sensor_range"], "phd.sensor_range");
  if (v.contains("target_motion")) o.dynamic_targets = Choice(v["target_motion"], kTargetMotions, "phd.target_motion") == 0;
  if (v.contains("clutter_rate")) o.clutter_rate = NonNegative(v["clutter_rate"], "phd.clutter_rate");
  if (o.clutter_rate > kMaxClutterRate) throw ScenarioError("phd.clutter_rate", "must be in [0, 1000]");
  return o;
}

// The environment must be an axis-aligned rectangle whose sides are multiples of h.
void CheckPhdEnvironment(const geometry::Environment& environment, double resolution) {
  const geometry::Polygon& p = environment.polygon();
  geometry::Vec2 lo = p.front();
  geometry::Vec2 hi = lo;
  for (const geometry::Vec2& v : p) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const bool rectangle = p.size() == 4 && std::all_of(p.begin(), p.end(), [&](const geometry::Vec2& v) {
    return (v.x() == lo.x() || v.x() == hi.x()) && (v.y() == lo.y() || v.y() == hi.y());
  });
  if (!rectangle) throw ScenarioError("environment", "must be an axis-aligned rectangle for the PHD protocols");
  double particles = 1.0;
  for (const double side : {hi.x() - lo.x(), hi.y() - lo.y()}) {
    const double cells = side / resolution;
    if (std::abs(cells - std::round(cells)) > 1e-9 * std::max(1.0, cells) || std::round(cells) < 1.0) {
      throw ScenarioError("phd.resolution", "must divide the environment's sides");
    }
    particles *= std::round(cells);
  }
  if (particles > kMaxPhdParticles) {
    throw ScenarioError("phd.resolution", "the grid must have at most " + std::to_string(kMaxPhdParticles) + " particles");
  }
}

bool IsFindProtocol(Protocol p) {
  return p == Protocol::kFindExchangeSet || p == Protocol::kFindExchangeSetPaper || p == Protocol::kFindExchangeSetPaperFixedRegion;
}

std::vector<std::string> ParseProperties(const json* value, Protocol protocol) {
  if (IsPhdProtocol(protocol)) return ParsePhdProperties(value);
  const std::string native = IsFindProtocol(protocol) ? "exchange_set_exact" : "exchange_complete";
  std::vector<std::string> properties = {native};
  if (value != nullptr) {
    if (!value->is_array()) throw ScenarioError("properties", "not an array of names");
    properties.clear();
    for (std::size_t k = 0; k < value->size(); ++k) {
      const std::string field = "properties[" + std::to_string(k) + "]";
      if (!(*value)[k].is_string()) throw ScenarioError(field, "not a string");
      const std::string name = (*value)[k].get<std::string>();
      if (name != native && name != "deadlock_free") {
        throw ScenarioError(field, "\"" + name + "\" does not apply to protocol " + std::string(ProtocolName(protocol)) +
                                       " (expected " + native + " or deadlock_free)");
      }
      if (std::find(properties.begin(), properties.end(), name) == properties.end()) properties.push_back(name);
    }
  }
  if (std::find(properties.begin(), properties.end(), "deadlock_free") == properties.end()) properties.push_back("deadlock_free");
  std::sort(properties.begin(), properties.end());
  return properties;
}

}  // namespace

bool IsPhdProtocol(Protocol protocol) {
  return protocol == Protocol::kPhd || protocol == Protocol::kPhdPaperNoBarrier || protocol == Protocol::kPhdPaperShortcut;
}

std::string_view ProtocolName(Protocol protocol) { return kProtocolNames.at(static_cast<std::size_t>(protocol)); }

Scenario ParseScenarioJson(const json& document) {
  if (!document.is_object()) throw ScenarioError("", "the scenario is not a JSON object");
  CheckKeys(document, kTopKeys, "");
  Scenario s{.environment = ParseEnvironment(Require(document, "environment", "")),
             .robots = {},
             .protocol = {},
             .region = {},
             .expansion = 0.0,
             .exchange_sets = {},
             .properties = {},
             .source = document,
             .phd = {}};
  const bool listed = document.contains("robots");
  if (listed == document.contains("generator")) throw ScenarioError("robots", "give exactly one of robots and generator");
  s.robots = listed ? ParseRobots(document["robots"]) : Generate(document["generator"], s.environment);
  std::vector<geometry::RobotEstimate> estimates;
  for (const ScenarioRobot& r : s.robots) estimates.push_back(geometry::RobotEstimate{r.id, r.position, r.rho});
  try {
    geometry::ValidateRobots(s.environment, estimates);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError("robots", e.what());
  }
  s.protocol = static_cast<Protocol>(Choice(Require(document, "protocol", ""), kProtocolNames, "protocol"));
  if (document.contains("region")) s.region = static_cast<RegionKind>(Choice(document["region"], kRegionNames, "region"));
  if (document.contains("expansion")) {
    if (s.region != RegionKind::kExpanded) throw ScenarioError("expansion", "only allowed with region \"expanded\"");
    s.expansion = NonNegative(document["expansion"], "expansion");
  } else if (s.region == RegionKind::kExpanded) {
    throw ScenarioError("expansion", "missing (required with region \"expanded\")");
  }
  if (s.region == RegionKind::kSensor) {
    for (std::size_t k = 0; k < s.robots.size(); ++k) {
      if (!s.robots[k].sensor_range) {
        throw ScenarioError("robots[" + std::to_string(k) + "].sensor_range", "missing (required with region \"sensor\")");
      }
    }
  }
  if (document.contains("exchange_sets")) {
    if (IsFindProtocol(s.protocol)) throw ScenarioError("exchange_sets", "not allowed with a find_exchange_set protocol");
    s.exchange_sets = ParseExchangeSets(document["exchange_sets"], s.robots);
  }
  if (document.contains("phd") && !IsPhdProtocol(s.protocol)) throw ScenarioError("phd", "only allowed with a phd protocol");
  if (IsPhdProtocol(s.protocol)) {
    if (s.region != RegionKind::kCuv) throw ScenarioError("region", "not allowed with a phd protocol");
    if (s.exchange_sets) throw ScenarioError("exchange_sets", "not allowed with a phd protocol");
    s.phd = ParsePhd(document.contains("phd") ? &document["phd"] : nullptr);
    CheckPhdEnvironment(s.environment, s.phd->resolution);
  }
  s.properties = ParseProperties(document.contains("properties") ? &document["properties"] : nullptr, s.protocol);
  return s;
}

Scenario ParseScenario(std::string_view json_text) { return ParseScenarioJson(ParseStrictJson(json_text)); }

Scenario ReadScenario(const std::string& path) { return ParseScenario(ReadTextFile(path)); }

}  // namespace cuvtrack::network
