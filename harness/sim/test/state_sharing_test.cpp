// Copies of the robots share parts of their state until one writes them, and keep each part's
// digest until then (agent::internal::SharedPart). Two things can go wrong, and each would
// make the exhaustive search merge states that differ or split states that are equal:
//  (a) a write reaches a part another copy still holds: every world the search keeps must
//      still encode as it did when it was made;
//  (b) a digest outlives a write: every world's encoding must equal that of a world built
//      anew and replayed to the same point, whose parts were never shared or digested before,
//      both for the copies the search makes and for a world stepped in place after each
//      digest (its parts are its own, so a write keeps the block and must drop the digest).
#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "harness/network/world.h"
#include "harness/sim/closed_loop.h"
#include "harness/sim/sim_scenario.h"
#include "harness/sim/test/exhaustive_loop.h"

namespace cuvtrack::sim {
namespace {

using network::ChannelKey;
using network::World;

using test::ExhaustiveLoop;

std::string Encoding(const World& world) {
  std::string bytes;
  world.AppendState(&bytes);
  return bytes;
}

// `steps` replayed on a world of a model built anew: nothing in it was shared or digested.
std::string ReplayedEncoding(const SimScenario& scenario, const std::vector<ChannelKey>& steps) {
  World world = BuildClosedLoopModel(scenario).initial;
  for (const ChannelKey& c : steps) world.Deliver(c);
  return Encoding(world);
}

TEST(StateSharing, KeptCopiesNeverChangeAndDigestsFollowEveryWrite) {
  std::mt19937_64 random(11);
  std::uint64_t compared = 0;
  for (const int robots : {2, 3}) {
    for (std::uint64_t seed = 1; seed <= 2; ++seed) {
      const SimScenario scenario = ExhaustiveLoop(robots, seed);
      const network::Model model = BuildClosedLoopModel(scenario);
      // As the search does: each step on a copy of the last world, every world kept and
      // digested, so that parts are shared between them and their digests cached.
      std::vector<std::pair<World, std::string>> kept;
      std::vector<ChannelKey> steps;
      World world = model.initial;
      World in_place = BuildClosedLoopModel(scenario).initial;
      while (!world.Quiescent()) {
        (void)world.StateDigest();
        kept.emplace_back(world, Encoding(world));
        const std::size_t k = std::uniform_int_distribution<std::size_t>(0, world.EnabledCount() - 1)(random);
        const ChannelKey c = world.NthEnabled(k);
        World next = world;
        next.Deliver(c);
        steps.push_back(c);
        world = std::move(next);
        (void)Encoding(in_place);
        in_place.Deliver(c);
        const std::string replayed = ReplayedEncoding(scenario, steps);
        ASSERT_EQ(Encoding(world), replayed) << robots << " robots, placement " << seed << ", step " << steps.size();
        ASSERT_EQ(Encoding(in_place), replayed) << "in place: " << robots << " robots, placement " << seed << ", step " << steps.size();
        ++compared;
      }
      for (std::size_t i = 0; i < kept.size(); ++i) {
        ASSERT_EQ(Encoding(kept[i].first), kept[i].second) << "a kept world changed: " << robots << " robots, step " << i;
      }
    }
  }
  EXPECT_GT(compared, 100u) << "the runs were too short to share anything";
}

}  // namespace
}  // namespace cuvtrack::sim
