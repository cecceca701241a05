#include "harness/network/protocol_model.h"

#include <algorithm>
#include <iterator>
#include <memory>
#include <span>

#include "core/agent/exchange_set_agent.h"
#include "core/agent/naive_blocking_agent.h"
#include "core/agent/sequential_exchange_agent.h"
#include "harness/network/phd_model.h"

namespace cuvtrack::network {
namespace {

std::string ListIds(const std::vector<std::int32_t>& ids) {
  std::string text = "[";
  for (std::size_t k = 0; k < ids.size(); ++k) {
    if (k > 0) text += ',';
    text += std::to_string(ids[k]);
  }
  return text + "]";
}

std::vector<std::int32_t> Minus(const std::vector<std::int32_t>& a, const std::vector<std::int32_t>& b) {
  std::vector<std::int32_t> out;
  std::set_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

std::string Mismatch(int id, const char* what, const std::vector<std::int32_t>& got, const std::vector<std::int32_t>& want) {
  return "robot " + std::to_string(id) + " " + what + " " + ListIds(got) + ", expected " + ListIds(want) + " (missing " +
         ListIds(Minus(want, got)) + ", extra " + ListIds(Minus(got, want)) + ")";
}

std::unique_ptr<agent::Agent> MakeAgent(const Scenario& scenario, const ProtocolSetup& setup, std::size_t k) {
  const int id = scenario.robots[k].id;
  const std::vector<std::int32_t>& exchange_set = setup.exchange_sets[k];
  switch (scenario.protocol) {
    case Protocol::kFindExchangeSet:
    case Protocol::kFindExchangeSetPaper:
    case Protocol::kFindExchangeSetPaperFixedRegion: {
      const bool exact = scenario.protocol == Protocol::kFindExchangeSet;
      agent::ExchangeSetConfig config{
          .id = id,
          .cell = setup.team.cuv[k],
          .neighbors = exact ? setup.team.overlap_neighbors[k] : setup.team.voronoi_neighbors[k],
          .region = setup.regions[k],
          .variant = exact ? agent::ExgVariant::kExact
                     : scenario.protocol == Protocol::kFindExchangeSetPaper ? agent::ExgVariant::kPaper
                                                                            : agent::ExgVariant::kPaperFixedRegion};
      return std::make_unique<agent::ExchangeSetAgent>(std::move(config));
    }
    case Protocol::kSequential:
    case Protocol::kSequentialPaper:
      return std::make_unique<agent::SequentialExchangeAgent>(agent::SequentialConfig{
          .id = id,
          .exchange_set = exchange_set,
          .variant = scenario.protocol == Protocol::kSequential ? agent::SequentialVariant::kFixed : agent::SequentialVariant::kPaper});
    case Protocol::kNaiveBlocking:
      return std::make_unique<agent::NaiveBlockingAgent>(agent::NaiveBlockingConfig{.id = id, .targets = exchange_set});
    case Protocol::kPhd:
    case Protocol::kPhdPaperNoBarrier:
    case Protocol::kPhdPaperShortcut:
      throw std::logic_error("the PHD protocols are built by BuildPhdModel");
  }
  throw std::logic_error("unknown protocol");
}

std::vector<Finding> CheckExchangeSets(const World& world, const std::vector<int>& ids,
                                       const std::vector<std::vector<std::int32_t>>& expected) {
  std::vector<Finding> findings;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const auto& a = dynamic_cast<const agent::ExchangeSetAgent&>(world.agent(ids[k]));
    const std::vector<std::int32_t> got = a.result().value_or(std::vector<std::int32_t>{});
    if (got != expected[k]) findings.push_back(Finding{"exchange_set_exact", Mismatch(ids[k], "found", got, expected[k])});
  }
  return findings;
}

// What a robot received, and what it should have, for the exchange protocols, as views of
// the agent's sets (checked at the end of every explored schedule, so without copies): the
// expected set is `want` without `self` (a sequential agent's exchange set holds itself).
struct Receipts {
  std::span<const std::int32_t> got;
  std::span<const std::int32_t> want;
  std::int32_t self = messages::kNoRobot;

  [[nodiscard]] std::size_t WantSize() const {
    return want.size() - static_cast<std::size_t>(std::binary_search(want.begin(), want.end(), self));
  }
  [[nodiscard]] bool Complete() const {
    std::size_t k = 0;
    for (const std::int32_t id : want) {
      if (id == self) continue;
      if (k == got.size() || got[k] != id) return false;
      ++k;
    }
    return k == got.size();
  }
  [[nodiscard]] std::vector<std::int32_t> Wanted() const {
    std::vector<std::int32_t> out;
    std::remove_copy(want.begin(), want.end(), std::back_inserter(out), self);
    return out;
  }
};

Receipts Received(const agent::Agent& a) {
  if (const auto* s = dynamic_cast<const agent::SequentialExchangeAgent*>(&a)) {
    return Receipts{.got = s->received(), .want = s->exchange_set(), .self = a.id()};
  }
  const auto& n = dynamic_cast<const agent::NaiveBlockingAgent&>(a);
  return Receipts{.got = n.received(), .want = n.targets(), .self = messages::kNoRobot};
}

std::vector<Finding> CheckExchangeComplete(const World& world) {
  std::vector<Finding> findings;
  for (const auto& a : world.agents()) {
    const Receipts receipts = Received(*a);
    if (receipts.Complete()) continue;
    const std::vector<std::int32_t> got(receipts.got.begin(), receipts.got.end());
    findings.push_back(Finding{"exchange_complete", Mismatch(a->id(), "received data from", got, receipts.Wanted())});
  }
  return findings;
}

// What the exchange checks examined: the members of the true exchange sets compared, and the
// data each robot should have received.
ExaminedCounts ExaminedExchange(const World& world, const std::vector<std::vector<std::int32_t>>& expected, bool exact, bool complete) {
  ExaminedCounts counts;
  if (exact) {
    std::int64_t members = 0;
    for (const auto& set : expected) members += static_cast<std::int64_t>(set.size());
    counts["exchange_set_exact"] = Examined{"set_members", members};
  }
  if (complete) {
    std::int64_t entries = 0;
    for (const auto& a : world.agents()) entries += static_cast<std::int64_t>(Received(*a).WantSize());
    counts["exchange_complete"] = Examined{"expected_receipts", entries};
  }
  return counts;
}

}  // namespace

ProtocolSetup ComputeSetup(const Scenario& scenario) {
  std::vector<geometry::RobotEstimate> estimates;
  for (const ScenarioRobot& r : scenario.robots) estimates.push_back(geometry::RobotEstimate{r.id, r.position, r.rho});
  ProtocolSetup setup;
  setup.team = oracle::ComputeTeamGeometry(scenario.environment, estimates);
  for (std::size_t k = 0; k < scenario.robots.size(); ++k) {
    switch (scenario.region) {
      case RegionKind::kCuv:
        setup.regions.push_back(setup.team.cuv[k]);
        break;
      case RegionKind::kExpanded:
        setup.regions.push_back(agent::ExpandPolygon(setup.team.cuv[k], scenario.expansion));
        break;
      case RegionKind::kSensor:
        setup.regions.push_back(agent::DiscPolygon(scenario.robots[k].position, scenario.robots[k].sensor_range.value_or(0.0)));
        break;
    }
    setup.exchange_sets.push_back(scenario.exchange_sets ? (*scenario.exchange_sets)[k]
                                                         : oracle::BruteForceExchangeSet(setup.team.ids, setup.team.cuv, setup.regions[k]));
  }
  return setup;
}

PhdScenario ToPhdScenario(const Scenario& scenario) {
  if (!IsPhdProtocol(scenario.protocol) || !scenario.phd) throw std::invalid_argument("ToPhdScenario: not a PHD scenario");
  const PhdOptions& p = *scenario.phd;
  geometry::Vec2 lo = scenario.environment.polygon().front();
  geometry::Vec2 hi = lo;
  for (const geometry::Vec2& v : scenario.environment.polygon()) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  PhdGeneratorOptions o;
  o.epochs = p.epochs;
  o.targets = p.targets;
  o.seed = p.seed;
  o.origin = lo;
  o.width = hi.x() - lo.x();
  o.height = hi.y() - lo.y();
  o.resolution = p.resolution;
  o.sensor_range = p.sensor_range;
  o.robot_step = p.robot_step;
  o.dynamic_targets = p.dynamic_targets;
  o.clutter_rate = p.clutter_rate;
  o.variant = scenario.protocol == Protocol::kPhd                  ? agent::PhdVariant::kFixed
              : scenario.protocol == Protocol::kPhdPaperNoBarrier ? agent::PhdVariant::kPaperNoBarrier
                                                                   : agent::PhdVariant::kPaperLocalShortcut;
  for (const ScenarioRobot& r : scenario.robots) o.initial.push_back(geometry::RobotEstimate{r.id, r.position, r.rho});
  return GeneratePhdScenario(o);
}

Model BuildModel(const Scenario& scenario, const ProtocolSetup& setup) {
  if (IsPhdProtocol(scenario.protocol)) return BuildModel(scenario);
  std::vector<std::unique_ptr<agent::Agent>> agents;
  for (std::size_t k = 0; k < scenario.robots.size(); ++k) agents.push_back(MakeAgent(scenario, setup, k));
  const bool exact = std::find(scenario.properties.begin(), scenario.properties.end(), "exchange_set_exact") != scenario.properties.end();
  const bool complete = std::find(scenario.properties.begin(), scenario.properties.end(), "exchange_complete") != scenario.properties.end();
  Model model{.initial = World(std::move(agents)), .properties = scenario.properties, .check = {}};
  model.check = [exact, complete, ids = setup.team.ids, expected = setup.exchange_sets](const World& world) {
    std::vector<Finding> findings;
    if (exact) findings = CheckExchangeSets(world, ids, expected);
    if (complete) {
      std::vector<Finding> more = CheckExchangeComplete(world);
      findings.insert(findings.end(), more.begin(), more.end());
    }
    return findings;
  };
  model.examined = [exact, complete, expected = setup.exchange_sets](const World& world) {
    return ExaminedExchange(world, expected, exact, complete);
  };
  return model;
}

Model BuildModel(const Scenario& scenario) {
  if (IsPhdProtocol(scenario.protocol)) {
    std::vector<std::string> properties;
    for (const std::string& p : scenario.properties) {
      if (p != kDeadlockFree) properties.push_back(p);
    }
    // Only deadlock_free named: check deadlocks only (an empty list would mean all three).
    if (properties.empty()) properties.push_back(kDeadlockFree);
    return BuildPhdModel(ToPhdScenario(scenario), properties);
  }
  return BuildModel(scenario, ComputeSetup(scenario));
}

}  // namespace cuvtrack::network
