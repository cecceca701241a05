#include "harness/sim/scenario_team.h"

#include <algorithm>

#include "harness/sim/world_models.h"

namespace cuvtrack::sim {

onboard::TeamFile TeamFileOf(const SimScenario& s, const InitialWorld& start) {
  onboard::TeamFile team;
  team.time_step = s.time_step;
  team.method = s.method == Method::kCuv ? control::CellMethod::kCuv : control::CellMethod::kBaseline;
  team.environment = EnvironmentPolygon(s);
  team.b_buffer = start.b_buffer;
  team.comm_range = s.comm_range.value_or(geometry::Environment(team.environment).diameter() * (1.0 + 1e-9));
  team.max_rho = start.rho.empty() ? 0.0 : *std::max_element(start.rho.begin(), start.rho.end());
  team.confidence_c = s.robots.confidence_c;
  team.gain = s.robots.gain.value_or(1.0 / s.time_step);
  team.max_speed = s.robots.max_speed;
  team.deadlock_step = s.deadlock_step.value_or(0.0);
  for (int k = 0; k < s.robots.count; ++k) {
    onboard::RobotEntry r;
    // "At q*" up to what localization moves the estimate in a step.
    r.arrival_tolerance = std::max(1e-6, start.errors[static_cast<std::size_t>(k)].max_step());
    if (s.task == Task::kGoals) r.goal = s.robots.goals[static_cast<std::size_t>(k)];
    team.robots.push_back(r);
  }
  if (s.task == Task::kTracking) team.tracking = s.filter;
  if (s.task == Task::kDensity) {
    team.density_sigma = s.density.sigma;
    team.density_cutoff_sigmas = s.density.cutoff_sigmas;
  }
  team.degrade_on_deadline = s.degrade_on_timeout;
  team.retransmit = s.retransmit_rounds > 0;
  return team;
}

onboard::TeamFile TeamFileOf(const SimScenario& scenario) { return TeamFileOf(scenario, MakeInitialWorld(scenario)); }

}  // namespace cuvtrack::sim
