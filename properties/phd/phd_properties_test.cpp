/// @file
/// The distributed PHD filter equals the centralized one bitwise (phd_matches_centralized),
/// counts every particle once (no_double_counting) and loses none (particles_conserved) under
/// lockstep, random, PCT and (tiny teams) exhaustive schedules, on random and adversarial
/// teams.

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <map>

#include "harness/network/explorer.h"
#include "properties/explore_assertions.h"
#include "properties/phd/phd_generators.h"

namespace cuvtrack::properties {
namespace {

using network::Strategy;

network::ExploreResult ExploreCase(const network::PhdScenario& scenario, Strategy strategy, std::uint64_t schedules,
                            std::uint64_t seed) {
  return ExploreModel(network::BuildPhdModel(scenario), strategy, schedules, seed);
}

// Detections actually reach the filter (otherwise the update would be vacuous).
bool HasDetections(const network::PhdScenario& scenario) {
  const network::PhdSetup setup = network::ComputePhdSetup(scenario);
  for (const agent::PhdAgentConfig& c : setup.configs) {
    for (const agent::PhdStepPlan& p : *c.steps) {
      if (!p.scan.measurements.empty()) return true;
    }
  }
  return false;
}

// Largest number of robots holding one particle after the last epoch of a lockstep run.
int MaxCopies(const network::Model& model) {
  network::World world = model.initial;
  network::LockstepPolicy lockstep;
  std::vector<network::ChannelKey> enabled;
  while (!world.Quiescent()) {
    world.Enabled(&enabled);
    (void)world.Apply(network::Step{lockstep.Choose(world, enabled), network::Action::kDeliver});
  }
  std::map<std::int32_t, int> copies;
  int most = 0;
  for (const auto& a : world.agents()) {
    for (const std::int32_t id : dynamic_cast<const agent::PhdAgent&>(*a).particle_ids()) most = std::max(most, ++copies[id]);
  }
  return most;
}

RC_GTEST_PROP(PhdProperties, MatchesCentralizedUnderLockstep, ()) {
  const PhdCase c = *GenPhdCase(2, 12, 4);
  RC_TAG(PhdCaseKindName(c.kind));
  RC_CLASSIFY(HasDetections(c.scenario), "with detections");
  const network::Model model = network::BuildPhdModel(c.scenario);
  RC_CLASSIFY(MaxCopies(model) >= 3, "a particle in three or more cells");
  AssertClean(ExploreCase(c.scenario, Strategy::kLockstep, 1, 1));
}

RC_GTEST_PROP(PhdProperties, MatchesCentralizedUnderRandomAndPct, ()) {
  const PhdCase c = *GenPhdCase(2, 8, 3);
  const std::uint64_t seed = *rc::gen::arbitrary<std::uint64_t>();
  RC_TAG(PhdCaseKindName(c.kind));
  AssertClean(ExploreCase(c.scenario, Strategy::kRandom, 10, seed));
  AssertClean(ExploreCase(c.scenario, Strategy::kPct, 10, seed));
}

// Every interleaving (up to commuting deliveries) of teams of two robots over one or two
// epochs and of three robots over one epoch.
TEST(PhdProperties, MatchesCentralizedUnderExhaustiveSearchForTinyTeams) {
  int complete = 0;
  for (std::uint64_t seed = 1; seed <= 9; ++seed) {
    network::PhdGeneratorOptions o;
    o.robots = seed <= 6 ? 2 : 3;
    o.epochs = seed <= 3 || seed > 6 ? 1 : 2;
    o.targets = 2;
    o.seed = seed;
    o.width = 8.0;
    o.height = 8.0;
    o.sensor_range = 2.5;
    o.grid_aligned = seed % 2 == 0;
    if (o.grid_aligned) o.rho_min = o.rho_max = 0.0;
    const network::ExploreResult result = ExploreCase(network::GeneratePhdScenario(o), Strategy::kExhaustive, 200000, 1);
    EXPECT_TRUE(result.deadlocks.empty()) << seed;
    EXPECT_TRUE(result.violations.empty()) << seed << ": " << (result.violations.empty() ? "" : result.violations.front().detail);
    complete += result.complete ? 1 : 0;
    if (o.robots == 2) {
      EXPECT_TRUE(result.complete) << seed;
    }
  }
  EXPECT_GE(complete, 7);
}

}  // namespace
}  // namespace cuvtrack::properties
