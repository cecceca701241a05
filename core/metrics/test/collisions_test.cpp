#include "core/metrics/collisions.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace cuvtrack::metrics {
namespace {

using geometry::Vec2;
using Team = std::vector<RobotSample>;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Robot `id` believed at (x, 0) with radius rho and truly at `truth`.
RobotSample At(int id, double x, double rho, Vec2 truth) {
  return RobotSample{.id = id, .estimate = Vec2(x, 0.0), .rho = rho, .truth = truth};
}

// Two robots on the x-axis, estimates `gap_x` apart, balls of radius 1; bodies far apart.
Team TwoAt(double gap_x) { return {At(0, 0.0, 1.0, Vec2(0, 0)), At(1, gap_x, 1.0, Vec2(0, 100))}; }

TEST(CollisionCounter, EnterStayLeaveReenterIsTwoEvents) {
  CollisionCounter counter(0.1);
  for (const double x : {3.0, 1.5, 1.0, 1.9, 2.5, 2.0, 1.0, 5.0}) counter.Observe(TwoAt(x));
  // Overlap (x < 2) at steps 2, 3, 4 and 7: entered at 2 and at 7; x = 2 touches, no overlap.
  const CollisionStats& s = counter.stats();
  EXPECT_EQ(s.steps, 8);
  EXPECT_EQ(s.ball_overlap_events, 2);
  EXPECT_EQ(s.ball_overlap_pair_steps, 4);
  EXPECT_EQ(s.min_ball_gap, -1.0);
  EXPECT_EQ(s.contact_events, 0);
  EXPECT_EQ(s.contact_pair_steps, 0);
  EXPECT_EQ(s.min_true_distance, 100.0);
  EXPECT_TRUE(counter.overlapping_pairs().empty());
}

TEST(CollisionCounter, DistinctPairsCountAFlickeringPairOnce) {
  CollisionCounter counter(0.1);
  // Robot 1 flickers in and out of robot 0's ball (3 events); robot 2 enters robot 0's once.
  const auto team = [](double x1, double x2) {
    return Team{At(0, 0.0, 1.0, Vec2(0, 0)), At(1, x1, 1.0, Vec2(0, 100)), At(2, -x2, 1.0, Vec2(0, 200))};
  };
  for (const auto& [x1, x2] : std::vector<std::pair<double, double>>{{1.0, 5.0}, {3.0, 5.0}, {1.0, 1.5}, {3.0, 1.5}, {1.5, 5.0}}) {
    counter.Observe(team(x1, x2));
  }
  EXPECT_EQ(counter.stats().ball_overlap_events, 4);
  EXPECT_EQ(counter.stats().ball_overlap_pair_steps, 5);
  EXPECT_EQ(counter.stats().ball_overlap_pairs, 2);
}

TEST(CollisionCounter, TouchingBallsDoNotOverlapAndGiveGapZero) {
  CollisionCounter counter(0.1);
  counter.Observe(TwoAt(2.0));
  EXPECT_EQ(counter.stats().ball_overlap_events, 0);
  EXPECT_EQ(counter.stats().min_ball_gap, 0.0);
}

TEST(CollisionCounter, MinGapIsNegativeOnOverlapAndNamesThePair) {
  CollisionCounter counter(0.1);
  counter.Observe(Team{At(7, 0.0, 0.5, Vec2(0, 0)), At(3, 0.8, 0.4, Vec2(10, 0)), At(5, 20.0, 0.4, Vec2(20, 0))});
  EXPECT_NEAR(counter.stats().min_ball_gap, 0.8 - 0.9, 1e-15);
  EXPECT_LT(counter.stats().min_ball_gap, 0.0);
  EXPECT_EQ(counter.overlapping_pairs(), (std::vector<IdPair>{{3, 7}}));
  EXPECT_EQ(counter.stats().min_true_distance, 10.0);
}

TEST(CollisionCounter, ContactUsesTruePositionsOnly) {
  CollisionCounter counter(0.1);
  // Balls far apart, bodies 0.15 apart (< 0.2): contact without ball overlap.
  counter.Observe(Team{At(0, 0.0, 0.3, Vec2(5, 5)), At(1, 10.0, 0.3, Vec2(5.15, 5))});
  // Balls overlapping, bodies exactly 0.2 apart: touching bodies are not in contact.
  counter.Observe(Team{At(0, 0.0, 0.3, Vec2(0, 0)), At(1, 0.5, 0.3, Vec2(0.2, 0))});
  counter.Observe(Team{At(0, 0.0, 0.3, Vec2(5, 5)), At(1, 10.0, 0.3, Vec2(5.15, 5))});
  const CollisionStats& s = counter.stats();
  EXPECT_EQ(s.contact_events, 2);
  EXPECT_EQ(s.contact_pair_steps, 2);
  EXPECT_EQ(s.ball_overlap_events, 1);
  EXPECT_NEAR(s.min_true_distance, 0.15, 1e-12);
  EXPECT_EQ(counter.contact_pairs(), (std::vector<IdPair>{{0, 1}}));
}

TEST(CollisionCounter, FewerThanTwoRobotsLeaveTheMinimaInfinite) {
  CollisionCounter counter(0.1);
  counter.Observe(Team{});
  counter.Observe(Team{At(0, 0.0, 1.0, Vec2(0, 0))});
  EXPECT_EQ(counter.stats().steps, 2);
  EXPECT_EQ(counter.stats().min_ball_gap, kInf);
  EXPECT_EQ(counter.stats().min_true_distance, kInf);
}

TEST(CollisionCounter, PairsAreKeyedByIdsNotPositions) {
  CollisionCounter counter(0.0);
  // Robots 1 and 2 overlap; next step the pair (1, 2) is gone but (2, 3) overlaps: a new event.
  counter.Observe(Team{At(1, 0.0, 1.0, Vec2(0, 0)), At(2, 1.0, 1.0, Vec2(1, 0)), At(3, 9.0, 1.0, Vec2(9, 0))});
  counter.Observe(Team{At(3, 0.0, 1.0, Vec2(0, 0)), At(2, 1.0, 1.0, Vec2(1, 0)), At(1, 9.0, 1.0, Vec2(9, 0))});
  // A robot missing from a step ends its pairs: (2, 3) re-enters.
  counter.Observe(Team{At(3, 0.0, 1.0, Vec2(0, 0)), At(1, 9.0, 1.0, Vec2(9, 0))});
  counter.Observe(Team{At(3, 0.0, 1.0, Vec2(0, 0)), At(2, 1.0, 1.0, Vec2(1, 0)), At(1, 9.0, 1.0, Vec2(9, 0))});
  EXPECT_EQ(counter.stats().ball_overlap_events, 3);
  EXPECT_EQ(counter.stats().ball_overlap_pair_steps, 3);
  EXPECT_EQ(counter.overlapping_pairs(), (std::vector<IdPair>{{2, 3}}));
}

TEST(CollisionCounter, RejectsBadInputAndStaysUnchanged) {
  EXPECT_THROW(CollisionCounter{-0.1}, std::invalid_argument);
  EXPECT_THROW(CollisionCounter{std::nan("")}, std::invalid_argument);
  EXPECT_THROW(CollisionCounter{kInf}, std::invalid_argument);
  CollisionCounter counter(0.1);
  counter.Observe(TwoAt(1.0));
  const CollisionStats before = counter.stats();
  EXPECT_THROW(counter.Observe(Team{At(4, 0.0, 1.0, Vec2(0, 0)), At(4, 5.0, 1.0, Vec2(5, 0))}), std::invalid_argument);
  EXPECT_THROW(counter.Observe(Team{At(0, 0.0, -1.0, Vec2(0, 0))}), std::invalid_argument);
  EXPECT_THROW(counter.Observe(Team{At(0, 0.0, kInf, Vec2(0, 0))}), std::invalid_argument);
  EXPECT_THROW(counter.Observe(Team{At(0, std::nan(""), 1.0, Vec2(0, 0))}), std::invalid_argument);
  EXPECT_THROW(counter.Observe(Team{At(0, 0.0, 1.0, Vec2(kInf, 0))}), std::invalid_argument);
  EXPECT_EQ(counter.stats().steps, before.steps);
  EXPECT_EQ(counter.stats().ball_overlap_events, before.ball_overlap_events);
  EXPECT_EQ(counter.overlapping_pairs(), (std::vector<IdPair>{{0, 1}}));
}

// All pairs, the definition written out.
struct Oracle {
  explicit Oracle(double body_radius) : body_radius(body_radius) {}
  void Observe(const Team& team) {
    std::vector<IdPair> overlapping;
    std::vector<IdPair> contact;
    for (std::size_t i = 0; i < team.size(); ++i) {
      for (std::size_t j = i + 1; j < team.size(); ++j) {
        const IdPair pair = std::minmax(team[i].id, team[j].id);
        const double d = (team[i].estimate - team[j].estimate).norm();
        const double gap = d - (team[i].rho + team[j].rho);
        stats.min_ball_gap = std::min(stats.min_ball_gap, gap);
        if (d < team[i].rho + team[j].rho) overlapping.push_back(pair);
        const double t = (team[i].truth - team[j].truth).norm();
        stats.min_true_distance = std::min(stats.min_true_distance, t);
        if (t < 2.0 * body_radius) contact.push_back(pair);
      }
    }
    for (const IdPair& p : overlapping) stats.ball_overlap_events += std::count(last_overlapping.begin(), last_overlapping.end(), p) == 0;
    for (const IdPair& p : contact) stats.contact_events += std::count(last_contact.begin(), last_contact.end(), p) == 0;
    stats.ball_overlap_pair_steps += static_cast<std::int64_t>(overlapping.size());
    stats.contact_pair_steps += static_cast<std::int64_t>(contact.size());
    ++stats.steps;
    last_overlapping = overlapping;
    last_contact = contact;
  }
  double body_radius;
  CollisionStats stats;
  std::vector<IdPair> last_overlapping;
  std::vector<IdPair> last_contact;
};

void ExpectSameStats(const CollisionStats& a, const CollisionStats& b) {
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.ball_overlap_events, b.ball_overlap_events);
  EXPECT_EQ(a.ball_overlap_pair_steps, b.ball_overlap_pair_steps);
  EXPECT_EQ(a.contact_events, b.contact_events);
  EXPECT_EQ(a.contact_pair_steps, b.contact_pair_steps);
  EXPECT_EQ(a.min_ball_gap, b.min_ball_gap);
  EXPECT_EQ(a.min_true_distance, b.min_true_distance);
}

// Random walks of a crowded team: the sweep equals all pairs, bit for bit, and shuffling the
// samples of every step changes nothing.
TEST(CollisionCounter, MatchesAllPairsAndIgnoresInputOrder) {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> position(0.0, 8.0);
  std::uniform_real_distribution<double> step(-0.3, 0.3);
  std::uniform_real_distribution<double> radius(0.0, 0.6);
  Team team;
  for (int id = 0; id < 40; ++id) {
    const double x = position(rng);
    const double y = position(rng);
    const Vec2 q(x, y);
    team.push_back(RobotSample{.id = 3 * id + 1, .estimate = q, .rho = radius(rng), .truth = q});
  }
  CollisionCounter counter(0.1);
  CollisionCounter shuffled_counter(0.1);
  Oracle oracle(0.1);
  for (int t = 0; t < 200; ++t) {
    for (RobotSample& robot : team) {
      const double dx = step(rng);
      const double dy = step(rng);
      const double ex = step(rng);
      const double ey = step(rng);
      robot.truth += Vec2(dx, dy);
      robot.estimate = robot.truth + 0.5 * Vec2(ex, ey);
    }
    counter.Observe(team);
    oracle.Observe(team);
    Team shuffled = team;
    std::shuffle(shuffled.begin(), shuffled.end(), rng);
    shuffled_counter.Observe(shuffled);
    ASSERT_EQ(counter.overlapping_pairs(), shuffled_counter.overlapping_pairs());
    ASSERT_EQ(counter.contact_pairs(), shuffled_counter.contact_pairs());
  }
  ExpectSameStats(counter.stats(), oracle.stats);
  ExpectSameStats(counter.stats(), shuffled_counter.stats());
  // The walk is crowded enough that every count is exercised.
  EXPECT_GT(counter.stats().ball_overlap_events, 10);
  EXPECT_GT(counter.stats().contact_events, 2);
  EXPECT_GT(counter.stats().ball_overlap_pair_steps, counter.stats().ball_overlap_events);
}

}  // namespace
}  // namespace cuvtrack::metrics
