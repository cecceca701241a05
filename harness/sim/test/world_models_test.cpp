#include "harness/sim/world_models.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/geometry/convex_polygon.h"
#include "core/phd/random.h"

namespace cuvtrack::sim {
namespace {

SimScenario Square(double side) {
  SimScenario s;
  s.width = side;
  s.height = side;
  s.time_step = 1.0;
  return s;
}

TEST(LocalizationError, StaysInsideTheBallAndMovesAtMostDeltaPerStep) {
  std::mt19937_64 rng(7);
  const double sigma = 0.2;
  const double rho = 0.6;
  LocalizationError e(sigma, rho, LocalizationConfig{}, rng);
  const double delta = 3.0 * std::sqrt(2.0 * (1.0 - 0.9)) * sigma;
  EXPECT_NEAR(e.max_step(), delta, 1e-15);
  double second_moment = 0.0;
  const int steps = 20000;
  for (int k = 0; k < steps; ++k) {
    const Vec2 before = e.error();
    e.Step(rng);
    ASSERT_LE(e.error().norm(), rho * (1 + 1e-12));
    ASSERT_LE((e.error() - before).norm(), delta * (1 + 1e-12));
    second_moment += e.error().squaredNorm();
  }
  // Stationary std close to σ per axis (truncation at 3σ and clipping shave a little).
  EXPECT_NEAR(std::sqrt(second_moment / steps / 2.0), sigma, 0.03);
}

TEST(LocalizationError, ZeroSigmaMeansPerfectLocalization) {
  std::mt19937_64 rng(1);
  LocalizationError e(0.0, 0.0, LocalizationConfig{}, rng);
  e.Step(rng);
  EXPECT_EQ(e.error(), Vec2::Zero());
  EXPECT_EQ(e.max_step(), 0.0);
}

TEST(InitialPositions, BoundaryPlacementIsEvenAndInside) {
  SimScenario s = Square(60.0);
  s.robots.count = 8;
  s.robots.placement = Placement::kBoundary;
  std::mt19937_64 rng(1);
  const std::vector<double> clearance(8, 0.3);
  const std::vector<Vec2> p = InitialPositions(s, clearance, rng);
  ASSERT_EQ(p.size(), 8u);
  for (std::size_t k = 0; k < p.size(); ++k) {
    EXPECT_NEAR(std::min({p[k].x() - 1.0, 59.0 - p[k].x(), p[k].y() - 1.0, 59.0 - p[k].y()}), 0.0, 1e-12);
    // 232 m of boundary shared by 8 robots: neighbours 29 m apart along it.
    EXPECT_GT((p[k] - p[(k + 1) % p.size()]).norm(), 20.0);
  }
}

TEST(InitialPositions, CrowdedBoundaryFillsInnerRingsWithoutContact) {
  SimScenario s = Square(60.0);
  s.robots.count = 100;
  s.robots.placement = Placement::kBoundary;
  std::mt19937_64 rng(1);
  const std::vector<double> clearance(100, 1.7);  // ρ = 1.2 (σ = 0.4) plus a 0.5 m buffer
  const std::vector<Vec2> p = InitialPositions(s, clearance, rng);
  ASSERT_EQ(p.size(), 100u);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_GE(std::min({p[i].x(), p[i].y(), 60 - p[i].x(), 60 - p[i].y()}), 1.95);
    for (std::size_t j = i + 1; j < p.size(); ++j) ASSERT_GE((p[i] - p[j]).norm(), 2 * 1.7 + 0.2 + 0.5 - 1e-9);
  }
}

TEST(InitialPositions, RandomPlacementKeepsBallsApart) {
  SimScenario s = Square(10.0);
  s.robots.count = 20;
  s.robots.placement = Placement::kRandom;
  std::mt19937_64 rng(3);
  const std::vector<double> clearance(20, 0.4);
  const std::vector<Vec2> p = InitialPositions(s, clearance, rng);
  ASSERT_EQ(p.size(), 20u);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_GE(std::min({p[i].x(), p[i].y(), 10 - p[i].x(), 10 - p[i].y()}), 0.65);
    for (std::size_t j = i + 1; j < p.size(); ++j) EXPECT_GT((p[i] - p[j]).norm(), 0.8 + 0.2 + 0.5);
  }
}

// The first robot is the first draw of the stream, x before y, inside the margin c + 0.25 m.
TEST(InitialPositions, RandomPlacementDrawsInADefinedOrder) {
  SimScenario s = Square(10.0);
  s.robots.count = 3;
  s.robots.placement = Placement::kRandom;
  std::mt19937_64 rng(9);
  std::mt19937_64 copy = rng;
  const std::vector<double> clearance(3, 0.5);
  const std::vector<Vec2> p = InitialPositions(s, clearance, rng);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0], phd::UniformInBox(copy, Vec2(0.75, 0.75), Vec2(9.25, 9.25)));
}

TEST(TargetTruth, DynamicTargetsStayInsideAndMoveAtMostVmaxDt) {
  SimScenario s = Square(20.0);
  s.targets.count = 50;
  s.targets.dynamic = true;
  s.targets.birth_rate = 0.0;
  std::mt19937_64 rng(5);
  TargetTruth truth(s, rng);
  for (int step = 0; step < 50; ++step) {
    const std::vector<Vec2> before = truth.positions();
    truth.Step(rng);
    ASSERT_LE(truth.positions().size(), before.size());
    for (const Vec2& p : truth.positions()) {
      ASSERT_TRUE(p.x() >= 0 && p.x() <= 20 && p.y() >= 0 && p.y() <= 20);
      // Some target of the previous step lies within v_max Δt (order kept, departures dropped).
      bool near = false;
      for (const Vec2& q : before) near = near || (p - q).norm() <= 1.0 + 1e-12;
      ASSERT_TRUE(near);
    }
  }
}

TEST(InformationDensity, CentroidMatchesAFineMidpointRule) {
  SimScenario s = Square(40.0);
  s.density.components = 6;
  s.density.sigma = 3.0;
  std::mt19937_64 rng(11);
  const InformationDensity phi(s, rng);
  const Polygon cell = {Vec2(5, 5), Vec2(25, 8), Vec2(22, 30), Vec2(4, 20)};
  const std::optional<Vec2> c = phi.Centroid(cell);
  double mass = 0.0;
  Vec2 moment = Vec2::Zero();
  const double h = 0.05;
  for (double x = h / 2; x < 40; x += h) {
    for (double y = h / 2; y < 40; y += h) {
      if (!geometry::Contains(cell, Vec2(x, y))) continue;
      const double w = phi(Vec2(x, y));
      mass += w;
      moment += w * Vec2(x, y);
    }
  }
  ASSERT_GT(mass, 0.0);
  ASSERT_TRUE(c.has_value());
  EXPECT_LT((*c - moment / mass).norm(), 0.05);
}

TEST(InformationDensity, FarCellHasNoWeight) {
  SimScenario s = Square(200.0);
  s.density.components = 1;
  std::mt19937_64 rng(2);
  const InformationDensity phi(s, rng);
  const Vec2 m = phi.means()[0];
  const Vec2 far = m.x() < 100 ? Vec2(m.x() + 50, m.y()) : Vec2(m.x() - 50, m.y());
  const Polygon cell = {far, far + Vec2(5, 0), far + Vec2(5, 5), far + Vec2(0, 5)};
  EXPECT_FALSE(phi.Centroid(cell).has_value());
}

}  // namespace
}  // namespace cuvtrack::sim
