/// @file
/// The paper's slips, run as printed, fail the properties; the fixed protocol passes the same
/// cases under every interleaving. Each counterexample is kept with explicit numbers (found by
/// exhaustive search and lockstep on generated teams, then shrunk).

#include <gtest/gtest.h>

#include "harness/network/explorer.h"
#include "core/geometry/voronoi.h"
#include "harness/network/phd_model.h"

namespace cuvtrack::properties {
namespace {

using geometry::RobotEstimate;
using geometry::Vec2;
using network::ChannelKey;
using network::Step;

bool Fails(const network::RunOutcome& outcome, const char* property) {
  return std::any_of(outcome.violations.begin(), outcome.violations.end(),
                     [property](const network::Finding& f) { return f.property == property; });
}

network::PhdScenario Base(double sensor_range, std::uint64_t seed, agent::PhdVariant variant) {
  network::PhdScenario s;
  s.params.grid = phd::GridParams{.origin = Vec2::Zero(), .width = 10.0, .height = 10.0, .resolution = 1.0};
  s.params.sensor.range = sensor_range;
  s.params.sensor.clutter_rate = 1.0;
  s.seed = seed;
  s.variant = variant;
  return s;
}

// Alg. 4/5 without a barrier. Three robots, one epoch, R = 2.5 m, random-walk targets.
network::PhdScenario NoBarrierCase(agent::PhdVariant variant) {
  network::PhdScenario s = Base(2.5, 3, variant);
  s.team = {{{0, Vec2(2.0943035717639691, 6.8186193742495194), 0.34310407395934256},
             {1, Vec2(4.4436514978050496, 5.8692484557146365), 0.76987909744301453},
             {2, Vec2(8.2327550180725488, 0.57633373154719059), 0.38210609696375952}},
            {{0, Vec2(2.7133902858719487, 6.5291956087981884), 0.34310407395934256},
             {1, Vec2(4.4919190494570262, 5.7191667299551181), 0.76987909744301453},
             {2, Vec2(9.1927570575983992, 0.33261819617545796), 0.38210609696375952}}};
  s.targets = {{Vec2(7.0130354258482983, 0.8904258965453562), Vec2(6.838907917725396, 7.269501330042397),
                Vec2(8.2585027657102366, 4.0685490182194171)}};
  return s;
}

// Alg. 6's local shortcut. Robots 1 and 2 have F_r ⊂ int(C_r) but F_2 meets C_0.
network::PhdScenario ShortcutCase(agent::PhdVariant variant) {
  network::PhdScenario s = Base(1.5, 1, variant);
  s.team = {{{0, Vec2(1.1091316000070828, 5.5531912817049376), 0.56623262169127586},
             {1, Vec2(4.0077269069321577, 2.3053390694567755), 0.74634928160288772},
             {2, Vec2(2.1464160979647207, 6.9143958133295786), 0.74524794370948122}},
            {{0, Vec2(0.97209218625277072, 6.3389054347600258), 0.56623262169127586},
             {1, Vec2(4.1629417523574439, 2.0651467451430263), 0.74634928160288772},
             {2, Vec2(2.0780991274854186, 7.5185101504865441), 0.74524794370948122}}};
  s.targets = {{Vec2(8.3275699214987569, 1.5616075312272923), Vec2(0.068602715614800969, 7.2028010607934023),
                Vec2(3.0027479988704426, 0.4748002282417027)}};
  return s;
}

network::ExploreResult Exhaustive(const network::Model& model) {
  network::ExploreOptions options;
  options.strategy = network::Strategy::kExhaustive;
  options.schedules = 200000;
  options.max_reports = 1;
  options.shrink = false;
  return network::Explore(model, options);
}

// Deliver robot 1's start, then its first message to robot 2, then lowest channel first:
// robot 2 finishes its own prediction before answering robot 0 and answers from the new
// store. Its copy of particle 47 is 0.0002667654 where the oracle (and robot 0) has 0.0002673.
TEST(PhdPaperSlips, Alg4WithoutBarrierDoubleCountsAndLosesParticles) {
  const std::vector<Step> schedule = {Step{ChannelKey{-1, 1}, network::Action::kDeliver},
                                      Step{ChannelKey{1, 2}, network::Action::kDeliver}};
  const network::Model paper = network::BuildPhdModel(NoBarrierCase(agent::PhdVariant::kPaperNoBarrier));
  const network::RunOutcome bad = network::Replay(paper, schedule, /*strict=*/false, 100000);
  // Robot 2's copy was predicted twice (the designated copies, robot 0's, happen to be right).
  EXPECT_TRUE(Fails(bad, network::kNoDoubleCounting)) << network::DescribeFailure(bad);
  // Lockstep hides the slip: every request is answered before anyone predicts.
  network::LockstepPolicy lockstep;
  EXPECT_FALSE(network::RunWithPolicy(paper, lockstep, nullptr, 100000).failed());
  // Another interleaving loses particles: robot 2 has dropped C_2^0 \ C_2^1 when asked.
  const std::vector<Step> lose = {Step{ChannelKey{-1, 2}, network::Action::kDeliver},
                                  Step{ChannelKey{2, 0}, network::Action::kDeliver},
                                  Step{ChannelKey{2, 1}, network::Action::kDeliver}};
  EXPECT_TRUE(Fails(network::Replay(paper, lose, false, 100000), network::kParticlesConserved));

  const network::Model fixed = network::BuildPhdModel(NoBarrierCase(agent::PhdVariant::kFixed));
  EXPECT_FALSE(network::Replay(fixed, schedule, false, 100000).failed());
  EXPECT_FALSE(network::Replay(fixed, lose, false, 100000).failed());
  const network::ExploreResult all = Exhaustive(fixed);
  EXPECT_TRUE(all.complete);
  EXPECT_TRUE(all.violations.empty());
  EXPECT_TRUE(all.deadlocks.empty());
}

// Robot 2 updates its copies alone (F_2 ⊂ int(C_2)); robot 0's copy of particle 61, in
// C_0 ∩ F_2, keeps 0.00086820502091754541 while robot 2's becomes 0.0046525499568761163.
TEST(PhdPaperSlips, Alg6LocalShortcutLeavesOverlappingCopiesStale) {
  const network::PhdScenario paper_case = ShortcutCase(agent::PhdVariant::kPaperLocalShortcut);
  const network::PhdSetup setup = network::ComputePhdSetup(paper_case);
  ASSERT_TRUE((*setup.configs[2].steps)[0].local_update);
  const network::Model paper = network::BuildPhdModel(paper_case);
  network::LockstepPolicy lockstep;
  const network::RunOutcome bad = network::RunWithPolicy(paper, lockstep, nullptr, 100000);
  EXPECT_TRUE(Fails(bad, network::kNoDoubleCounting)) << network::DescribeFailure(bad);
  EXPECT_TRUE(Fails(bad, network::kPhdMatchesCentralized)) << network::DescribeFailure(bad);

  const network::Model fixed = network::BuildPhdModel(ShortcutCase(agent::PhdVariant::kFixed));
  network::LockstepPolicy again;
  EXPECT_FALSE(network::RunWithPolicy(fixed, again, nullptr, 100000).failed());
  const network::ExploreResult all = Exhaustive(fixed);
  EXPECT_TRUE(all.complete);
  EXPECT_TRUE(all.violations.empty());
}

// Sec. 4.4: "each robot pauses until it becomes the active agent in its neighbor set" orders
// only Voronoi neighbours. Robots 0 and 2 below are not neighbours (robot 1 sits between them)
// but their fields of view overlap, so robot 2 may update before robot 0; the multi-sensor
// update does not commute, and the result differs from the centralized order (0, 1, 2). The
// shipped protocol orders every scan whose disc meets a holder's cell.
TEST(PhdPaperSlips, Sec44NeighbourOnlyOrderDiverges) {
  phd::PhdParams params = Base(4.0, 1, agent::PhdVariant::kFixed).params;
  const geometry::Environment environment(phd::ParticleGrid(params.grid).Boundary());
  const std::vector<RobotEstimate> robots = {{0, Vec2(2.0, 5.0), 0.0}, {1, Vec2(5.0, 5.0), 0.0}, {2, Vec2(8.0, 5.0), 0.0}};
  const std::vector<int> neighbours = geometry::ComputeVoronoiCell(environment, robots, 2).neighbors;
  EXPECT_EQ(neighbours, std::vector<int>{1});
  const phd::SensorScan scan0{0, robots[0].position, {{2.9, 0.05}}};  // a detection near (4.9, 5.1)
  const phd::SensorScan scan2{2, robots[2].position, {{3.1, 3.10}}};  // one near (4.9, 5.1) too
  ASSERT_TRUE(geometry::ComputeVoronoiCell(environment, robots, 0).neighbors == std::vector<int>{1});
  phd::PhdFilter centralized(params);
  centralized.Update(std::vector<phd::SensorScan>{scan0, scan2});
  phd::PhdFilter neighbour_order(params);  // robot 2 first: allowed, 0 is not its neighbour
  neighbour_order.Update(std::vector<phd::SensorScan>{scan2});
  neighbour_order.Update(std::vector<phd::SensorScan>{scan0});
  // The orders disagree on particles both robots see (particle 54 at (4.5, 5.5) among them),
  // and only inside the fields of view: a particle neither robot sees keeps its weight.
  const double range = params.sensor.range;
  int differ = 0;
  for (std::size_t id = 0; id < centralized.weights().size(); ++id) {
    const Vec2 p = centralized.grid().Position(static_cast<int>(id));
    const bool seen = (p - robots[0].position).norm() <= range + 1e-9 || (p - robots[2].position).norm() <= range + 1e-9;
    const bool same = centralized.weights()[id] == neighbour_order.weights()[id];
    if (!seen) EXPECT_TRUE(same) << "particle " << id << " outside both fields of view";
    differ += same ? 0 : 1;
  }
  EXPECT_GT(differ, 0);
  EXPECT_LE((centralized.grid().Position(54) - Vec2(4.5, 5.5)).norm(), 1e-12);
  EXPECT_NE(centralized.weights()[54], neighbour_order.weights()[54]);
}

// The harness finds the barrier slip on generated teams too (random schedules).
TEST(PhdPaperSlips, RandomSchedulesFindTheMissingBarrier) {
  int found = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    network::PhdGeneratorOptions o;
    o.robots = 3;
    o.epochs = 1;
    o.targets = 3;
    o.seed = seed;
    o.width = 10.0;
    o.height = 10.0;
    o.sensor_range = 2.5;
    o.rho_min = 0.3;
    o.rho_max = 0.8;
    o.variant = agent::PhdVariant::kPaperNoBarrier;
    network::ExploreOptions options;
    options.strategy = network::Strategy::kRandom;
    options.schedules = 50;
    options.max_reports = 1;
    options.shrink = false;
    found += network::Explore(network::BuildPhdModel(network::GeneratePhdScenario(o)), options).violations.empty() ? 0 : 1;
  }
  EXPECT_GE(found, 4);
}

}  // namespace
}  // namespace cuvtrack::properties
