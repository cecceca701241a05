#include "harness/network/phd_model.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

#include "core/oracle/phd_plans.h"
#include "core/phd/random.h"
#include "harness/network/draws.h"

namespace cuvtrack::network {
namespace {

constexpr std::size_t kMaxFindingsPerProperty = 3;

bool Wants(const std::vector<std::string>& properties, const char* name) {
  return std::find(properties.begin(), properties.end(), name) != properties.end();
}

std::string Bits(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x << " (0x" << std::hex << std::bit_cast<std::uint64_t>(x) << ")";
  return s.str();
}

// Collects findings, at most a few per property.
class Findings {
 public:
  explicit Findings(const std::vector<std::string>& properties) : properties_(properties) {}
  void Add(const char* property, const std::string& detail) {
    if (!Wants(properties_, property)) return;
    std::size_t& count = counts_[property];
    if (count++ < kMaxFindingsPerProperty) findings_.push_back(Finding{property, detail});
  }
  [[nodiscard]] std::vector<Finding> Take() { return std::move(findings_); }

 private:
  const std::vector<std::string>& properties_;
  std::map<std::string, std::size_t> counts_;
  std::vector<Finding> findings_;
};

std::string At(int epoch, int robot) { return "epoch " + std::to_string(epoch) + ", robot " + std::to_string(robot); }

// Checks one robot's record of one epoch against its cell; returns false if it cannot be used.
void CheckRecord(const agent::PhdStepRecord& r, const agent::PhdContext& context, const geometry::Polygon& cell, int epoch,
                 int robot, Findings& findings) {
  const std::vector<int> expected = context.grid.IdsInPolygon(cell);
  if (!std::equal(r.ids.begin(), r.ids.end(), expected.begin(), expected.end())) {
    findings.Add(kParticlesConserved, At(epoch, robot) + ": holds " + std::to_string(r.ids.size()) +
                                          " particles, its cell has " + std::to_string(expected.size()));
  }
  if (r.missing != 0 || r.unexpected != 0) {
    findings.Add(kParticlesConserved, At(epoch, robot) + ": gather lost " + std::to_string(r.missing) + " of " +
                                          std::to_string(r.requested) + " requested particles, " +
                                          std::to_string(r.unexpected) + " unrequested arrived");
  }
  if (r.duplicates != 0) {
    findings.Add(kNoDoubleCounting, At(epoch, robot) + ": " + std::to_string(r.duplicates) + " gathered particles arrived twice");
  }
}

}  // namespace

geometry::Environment PhdEnvironment(const phd::PhdParams& params) {
  return geometry::Environment(phd::ParticleGrid(params.grid).Boundary());
}

PhdSetup ComputePhdSetup(const PhdScenario& scenario) {
  if (scenario.team.size() < 2 || scenario.targets.size() + 1 != scenario.team.size()) {
    throw std::invalid_argument("PhdScenario: need the team at epochs 0 … T (T ≥ 1) and targets at epochs 1 … T");
  }
  PhdSetup setup;
  setup.context = std::make_shared<const agent::PhdContext>(scenario.params);
  const geometry::Environment environment = PhdEnvironment(scenario.params);
  std::mt19937_64 rng(scenario.seed);
  std::vector<std::vector<oracle::PhdRobotStep>> team;
  phd::PhdFilter centralized(scenario.params);
  for (std::size_t e = 0; e < scenario.team.size(); ++e) {
    std::vector<oracle::PhdRobotStep> robots;
    std::vector<phd::SensorScan> scans;
    for (const geometry::RobotEstimate& estimate : scenario.team[e]) {
      oracle::PhdRobotStep step{estimate, {}};
      if (e > 0) {
        step.measurements = setup.context->sensor.Simulate(estimate.position, scenario.targets[e - 1], rng);
        scans.push_back(phd::SensorScan{estimate.id, estimate.position, step.measurements});
      }
      robots.push_back(std::move(step));
    }
    team.push_back(std::move(robots));
    if (e > 0) {
      centralized.Step(scans);
      setup.oracle.emplace_back(centralized.weights().begin(), centralized.weights().end());
    }
  }
  setup.configs = oracle::ComputePhdPlans(setup.context, environment, team, scenario.variant);
  return setup;
}

std::vector<Finding> CheckPhd(const World& world, const PhdSetup& setup, const std::vector<std::string>& properties) {
  Findings findings(properties);
  const agent::PhdContext& context = *setup.context;
  const auto n = static_cast<std::size_t>(context.grid.size());
  std::vector<const agent::PhdAgent*> agents;
  for (const agent::PhdAgentConfig& config : setup.configs) {
    const auto* a = dynamic_cast<const agent::PhdAgent*>(&world.agent(config.id));
    if (a == nullptr) throw std::invalid_argument("CheckPhd: robot " + std::to_string(config.id) + " is not a PhdAgent");
    agents.push_back(a);
  }
  for (std::size_t e = 1; e <= setup.oracle.size(); ++e) {
    const int epoch = static_cast<int>(e);
    std::vector<double> merged(n, 0.0);
    std::vector<int> holders(n, 0);
    std::vector<int> designations(n, 0);
    for (std::size_t k = 0; k < agents.size(); ++k) {
      const int robot = setup.configs[k].id;
      if (agents[k]->history().size() < e) {
        findings.Add(kParticlesConserved, At(epoch, robot) + ": epoch not completed");
        continue;
      }
      const agent::PhdStepRecord& r = agents[k]->history()[e - 1];
      CheckRecord(r, context, (*setup.configs[k].steps)[e - 1].cell, epoch, robot, findings);
      for (const std::int32_t id : r.designated) ++designations[static_cast<std::size_t>(id)];
      for (std::size_t j = 0; j < r.ids.size(); ++j) {
        const auto id = static_cast<std::size_t>(r.ids[j]);
        if (holders[id]++ == 0) {
          merged[id] = r.weights[j];
        } else if (std::bit_cast<std::uint64_t>(merged[id]) != std::bit_cast<std::uint64_t>(r.weights[j])) {
          findings.Add(kNoDoubleCounting, At(epoch, robot) + ": copy of particle " + std::to_string(id) + " is " +
                                              Bits(r.weights[j]) + ", another holder has " + Bits(merged[id]));
        }
      }
    }
    const std::vector<double>& oracle = setup.oracle[e - 1];
    for (std::size_t id = 0; id < n; ++id) {
      if (holders[id] == 0) {
        findings.Add(kParticlesConserved, "epoch " + std::to_string(epoch) + ": particle " + std::to_string(id) + " is held by nobody");
      }
      if (designations[id] != 1) {
        findings.Add(kNoDoubleCounting, "epoch " + std::to_string(epoch) + ": particle " + std::to_string(id) + " has " +
                                            std::to_string(designations[id]) + " designated holders");
      }
      if (holders[id] != 0 && std::bit_cast<std::uint64_t>(merged[id]) != std::bit_cast<std::uint64_t>(oracle[id])) {
        const double relative = std::abs(merged[id] - oracle[id]) / std::max(std::abs(oracle[id]), 1e-300);
        findings.Add(kPhdMatchesCentralized, "epoch " + std::to_string(epoch) + ": particle " + std::to_string(id) + " is " +
                                                 Bits(merged[id]) + ", oracle " + Bits(oracle[id]) + " (relative error " +
                                                 std::to_string(relative) + ")");
      }
    }
    const double count = phd::ExpectedCount(merged);
    const double oracle_count = phd::ExpectedCount(oracle);
    if (std::bit_cast<std::uint64_t>(count) != std::bit_cast<std::uint64_t>(oracle_count)) {
      findings.Add(kNoDoubleCounting, "epoch " + std::to_string(epoch) + ": expected target count " + Bits(count) +
                                          ", oracle " + Bits(oracle_count));
    }
  }
  return findings.Take();
}

ExaminedCounts ExaminedPhd(const World& world, const PhdSetup& setup, const std::vector<std::string>& properties) {
  std::int64_t copies = 0;  // particle copies held at the end of each epoch, over every robot
  for (const agent::PhdAgentConfig& config : setup.configs) {
    const auto& history = dynamic_cast<const agent::PhdAgent&>(world.agent(config.id)).history();
    for (std::size_t e = 0; e < std::min(history.size(), setup.oracle.size()); ++e) copies += static_cast<std::int64_t>(history[e].ids.size());
  }
  const auto particle_epochs = static_cast<std::int64_t>(setup.oracle.size()) * setup.context->grid.size();
  ExaminedCounts counts;
  if (Wants(properties, kParticlesConserved)) counts[kParticlesConserved] = Examined{"particle_copies", copies};
  if (Wants(properties, kNoDoubleCounting)) counts[kNoDoubleCounting] = Examined{"particle_copies", copies};
  if (Wants(properties, kPhdMatchesCentralized)) counts[kPhdMatchesCentralized] = Examined{"particle_epochs", particle_epochs};
  return counts;
}

Model BuildPhdModel(const PhdScenario& scenario, std::vector<std::string> properties) {
  if (properties.empty()) properties = {kNoDoubleCounting, kParticlesConserved, kPhdMatchesCentralized};
  auto setup = std::make_shared<const PhdSetup>(ComputePhdSetup(scenario));
  std::vector<std::unique_ptr<agent::Agent>> agents;
  for (const agent::PhdAgentConfig& config : setup->configs) agents.push_back(std::make_unique<agent::PhdAgent>(config));
  std::vector<std::string> names = properties;
  if (!Wants(names, kDeadlockFree)) names.push_back(kDeadlockFree);
  std::sort(names.begin(), names.end());
  Model model{.initial = World(std::move(agents)), .properties = names, .check = {}};
  model.check = [setup, properties](const World& world) { return CheckPhd(world, *setup, properties); };
  model.examined = [setup, properties](const World& world) { return ExaminedPhd(world, *setup, properties); };
  return model;
}

PhdScenario GeneratePhdScenario(const PhdGeneratorOptions& o) {
  if ((o.robots < 1 && o.initial.empty()) || o.epochs < 1 || o.targets < 0) {
    throw std::invalid_argument("PhdGeneratorOptions: need robots >= 1, epochs >= 1, targets >= 0");
  }
  PhdScenario s;
  s.params.grid = phd::GridParams{.origin = o.origin, .width = o.width, .height = o.height, .resolution = o.resolution};
  s.params.sensor.range = o.sensor_range;
  s.params.sensor.clutter_rate = o.clutter_rate;
  s.params.target = o.dynamic_targets ? phd::DynamicTargetParams() : phd::StaticTargetParams();
  s.seed = o.seed;
  s.variant = o.variant;
  std::mt19937_64 rng(Mix64(o.seed));
  const auto draw = [&rng](double a, double b) { return phd::UniformReal(rng, a, b); };
  const double half = o.resolution / 2.0;
  const geometry::Vec2 lo = o.origin;
  const geometry::Vec2 hi = o.origin + geometry::Vec2(o.width, o.height);
  const auto snap = [&](geometry::Vec2 p) {
    if (!o.grid_aligned) return p;
    return geometry::Vec2(std::round(p.x() / half) * half, std::round(p.y() / half) * half);
  };
  const auto inside = [&](const geometry::Vec2& p) { return p.x() > lo.x() && p.x() < hi.x() && p.y() > lo.y() && p.y() < hi.y(); };
  std::vector<geometry::RobotEstimate> robots;
  for (int k = 0; k < o.robots; ++k) robots.push_back(geometry::RobotEstimate{k, geometry::Vec2::Zero(), draw(o.rho_min, o.rho_max)});
  // Places robot k near `centre` (within `reach`), its ball clear of the robots placed so far.
  const auto place = [&](std::vector<geometry::RobotEstimate>& team, std::size_t k, const geometry::Vec2& centre, double reach,
                         bool anywhere) {
    for (int attempt = 0; attempt < 10000; ++attempt) {
      const geometry::Vec2 p = anywhere ? snap(phd::UniformInBox(rng, lo, hi))
                                        : snap(centre + phd::UniformInBox(rng, geometry::Vec2(-reach, -reach),
                                                                          geometry::Vec2(reach, reach)));
      if (!inside(p) || (!anywhere && (p - centre).norm() > reach)) continue;
      const bool clear = std::all_of(team.begin(), team.begin() + static_cast<std::ptrdiff_t>(k), [&](const geometry::RobotEstimate& r) {
        return (r.position - p).norm() > r.rho + team[k].rho + 1e-6;
      });
      if (clear) {
        team[k].position = p;
        return;
      }
    }
    team[k].position = centre;  // stays put (always clear: it was clear before)
    if (anywhere) throw std::invalid_argument("GeneratePhdScenario: cannot place the robots with disjoint balls");
  };
  if (o.initial.empty()) {
    for (std::size_t k = 0; k < robots.size(); ++k) place(robots, k, geometry::Vec2::Zero(), 0.0, true);
  } else {
    robots = o.initial;
  }
  s.team.push_back(robots);
  std::vector<geometry::Vec2> targets;
  for (int k = 0; k < o.targets; ++k) targets.push_back(phd::UniformInBox(rng, lo, hi));
  for (int e = 1; e <= o.epochs; ++e) {
    std::vector<geometry::RobotEstimate> next = s.team.back();
    for (std::size_t k = 0; k < next.size(); ++k) {
      const geometry::Vec2 from = next[k].position;
      next[k].position = geometry::Vec2(-1e9, -1e9);  // not an obstacle while it moves
      place(next, k, from, o.robot_step, false);
    }
    // `place` checks only lower indices; verify the whole team and keep the old one if not clear.
    bool clear = true;
    for (std::size_t a = 0; a < next.size(); ++a) {
      for (std::size_t b = a + 1; b < next.size(); ++b) {
        if ((next[a].position - next[b].position).norm() <= next[a].rho + next[b].rho + 1e-6) clear = false;
      }
    }
    s.team.push_back(clear ? next : s.team.back());
    if (o.dynamic_targets) {
      for (geometry::Vec2& t : targets) {
        const double angle = draw(-3.141592653589793, 3.141592653589793);
        const double step = draw(0.0, s.params.target.max_speed * s.params.target.time_step);
        t = (t + step * geometry::Vec2(std::cos(angle), std::sin(angle))).cwiseMax(lo).cwiseMin(hi);
      }
    }
    s.targets.push_back(targets);
  }
  return s;
}

agent::PhdTraffic TotalTraffic(const World& world) {
  agent::PhdTraffic total;
  for (const auto& a : world.agents()) {
    if (const auto* p = dynamic_cast<const agent::PhdAgent*>(a.get())) {
      total.messages += p->traffic().messages;
      total.bytes += p->traffic().bytes;
    }
  }
  return total;
}

}  // namespace cuvtrack::network
