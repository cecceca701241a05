#include "core/phd/particle_grid.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace cuvtrack::phd {
namespace {

__extension__ typedef __int128 Int128;

// Exact sign of (b − a) × (c − a) for integer coordinates below 2⁶⁰.
int IntegerOrientation(std::int64_t ax, std::int64_t ay, std::int64_t bx, std::int64_t by, std::int64_t cx,
                       std::int64_t cy) {
  const Int128 det = Int128(bx - ax) * Int128(cy - ay) - Int128(by - ay) * Int128(cx - ax);
  return det > 0 ? 1 : (det < 0 ? -1 : 0);
}

TEST(ParticleGrid, PaperDefaults) {
  const ParticleGrid grid(GridParams{});
  EXPECT_EQ(grid.columns(), 60);
  EXPECT_EQ(grid.rows(), 60);
  EXPECT_EQ(grid.size(), 3600);
  EXPECT_EQ(grid.Position(0), Vec2(0.5, 0.5));
  EXPECT_EQ(grid.Position(61), Vec2(1.5, 1.5));
  EXPECT_EQ(grid.Position(3599), Vec2(59.5, 59.5));
  EXPECT_EQ(grid.Id(3, 2), 123);
  EXPECT_EQ(grid.Column(123), 3);
  EXPECT_EQ(grid.Row(123), 2);
}

TEST(ParticleGrid, LocateIsHalfOpenAndClosedAtTheFarEdges) {
  const ParticleGrid grid(GridParams{});
  EXPECT_EQ(grid.Locate(Vec2(0.0, 0.0)), 0);
  EXPECT_EQ(grid.Locate(Vec2(1.0, 0.0)), 1);
  EXPECT_EQ(grid.Locate(Vec2(60.0, 60.0)), 3599);
  EXPECT_EQ(grid.Locate(Vec2(60.0001, 3.0)), std::nullopt);
  EXPECT_EQ(grid.Locate(Vec2(-1e-12, 3.0)), std::nullopt);
}

TEST(ParticleGrid, RejectsBadParameters) {
  GridParams p;
  p.resolution = 0.0;
  EXPECT_THROW(ParticleGrid{p}, std::invalid_argument);
  p = GridParams{};
  p.width = 60.5;
  EXPECT_THROW(ParticleGrid{p}, std::invalid_argument);
  p = GridParams{};
  p.height = -1.0;
  EXPECT_THROW(ParticleGrid{p}, std::invalid_argument);
  p = GridParams{};
  p.origin = Vec2(std::nan(""), 0.0);
  EXPECT_THROW(ParticleGrid{p}, std::invalid_argument);
}

TEST(ParticleGrid, ConfigurableResolutionAndExtent) {
  GridParams p;
  p.origin = Vec2(-2.0, 1.0);
  p.width = 3.0;
  p.height = 1.0;
  p.resolution = 0.25;
  const ParticleGrid grid(p);
  EXPECT_EQ(grid.columns(), 12);
  EXPECT_EQ(grid.rows(), 4);
  EXPECT_EQ(grid.Position(grid.Id(11, 3)), Vec2(0.875, 1.875));
}

TEST(Orientation, MatchesExactIntegerArithmeticOnNearDegenerateInputs) {
  std::mt19937_64 rng(3);
  const std::int64_t big = std::int64_t{1} << 40;
  for (int trial = 0; trial < 20000; ++trial) {
    // Nearly collinear: c on the line through a and b, nudged by a unit or not at all.
    const std::int64_t ax = static_cast<std::int64_t>(rng() % big);
    const std::int64_t ay = static_cast<std::int64_t>(rng() % big);
    const std::int64_t dx = static_cast<std::int64_t>(rng() % 4096) - 2048;
    const std::int64_t dy = static_cast<std::int64_t>(rng() % 4096) - 2048;
    const std::int64_t t = static_cast<std::int64_t>(rng() % (1 << 20));
    const std::int64_t bx = ax + dx;
    const std::int64_t by = ay + dy;
    const std::int64_t cx = ax + t * dx + static_cast<std::int64_t>(rng() % 3) - 1;
    const std::int64_t cy = ay + t * dy + static_cast<std::int64_t>(rng() % 3) - 1;
    const Vec2 a(static_cast<double>(ax), static_cast<double>(ay));
    const Vec2 b(static_cast<double>(bx), static_cast<double>(by));
    const Vec2 c(static_cast<double>(cx), static_cast<double>(cy));
    ASSERT_EQ(Orientation(a, b, c), IntegerOrientation(ax, ay, bx, by, cx, cy)) << trial;
    ASSERT_EQ(Orientation(b, c, a), Orientation(a, b, c));
    ASSERT_EQ(Orientation(b, a, c), -Orientation(a, b, c));
  }
}

TEST(ContainsClosed, BoundaryPointsBelongToThePolygon) {
  const Polygon square = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_TRUE(ContainsClosed(square, Vec2(0.5, 0.5)));
  EXPECT_TRUE(ContainsClosed(square, Vec2(0.0, 0.0)));
  EXPECT_TRUE(ContainsClosed(square, Vec2(1.0, 0.3)));
  EXPECT_FALSE(ContainsClosed(square, Vec2(std::nextafter(1.0, 2.0), 0.3)));
  EXPECT_FALSE(ContainsClosed({}, Vec2(0, 0)));
  EXPECT_TRUE(ContainsClosed({Vec2(1, 2)}, Vec2(1, 2)));
  EXPECT_TRUE(ContainsClosed({Vec2(0, 0), Vec2(2, 2)}, Vec2(1, 1)));
  EXPECT_FALSE(ContainsClosed({Vec2(0, 0), Vec2(2, 2)}, Vec2(3, 3)));
}

TEST(ParticleGrid, IdsInPolygonUseTheClosedRuleOnSharedEdges) {
  const ParticleGrid grid(GridParams{});
  // Two cells split along x = 10.5, a column of particle centres; a slanted edge through
  // centres (10.5, 5.5) and (12.5, 9.5).
  const Polygon left = {{0, 0}, {10.5, 0}, {10.5, 20}, {0, 20}};
  const Polygon right = {{10.5, 0}, {30, 0}, {30, 20}, {10.5, 20}};
  const std::vector<int> a = grid.IdsInPolygon(left);
  const std::vector<int> b = grid.IdsInPolygon(right);
  EXPECT_TRUE(std::is_sorted(a.begin(), a.end()));
  EXPECT_EQ(a.size(), 11u * 20u);
  EXPECT_EQ(b.size(), 20u * 20u);
  std::vector<int> shared;
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(shared));
  EXPECT_EQ(shared.size(), 20u);  // the x = 10.5 column, in both closed cells
  const Polygon wedge = {{10.5, 5.5}, {12.5, 9.5}, {10.5, 9.5}};
  const std::vector<int> w = grid.IdsInPolygon(wedge);
  EXPECT_NE(std::find(w.begin(), w.end(), grid.Id(11, 7)), w.end());  // (11.5, 7.5) on the slanted edge
  EXPECT_NE(std::find(w.begin(), w.end(), grid.Id(10, 5)), w.end());  // vertex (10.5, 5.5)
  EXPECT_EQ(std::find(w.begin(), w.end(), grid.Id(12, 7)), w.end());
}

TEST(ParticleGrid, IdsInDisc) {
  const ParticleGrid grid(GridParams{});
  const std::vector<int> ids = grid.IdsInDisc(Vec2(30.5, 30.5), 1.0);
  EXPECT_EQ(ids, (std::vector<int>{grid.Id(30, 29), grid.Id(29, 30), grid.Id(30, 30), grid.Id(31, 30), grid.Id(30, 31)}));
  EXPECT_EQ(grid.IdsInDisc(Vec2(0.0, 0.0), 0.75).size(), 1u);
  EXPECT_EQ(grid.IdsInDisc(Vec2(30.0, 30.0), 6.0).size(), 112u);
  EXPECT_THROW((void)grid.IdsInDisc(Vec2(0, 0), std::nan("")), std::invalid_argument);
}

TEST(ParticleGrid, IdsInDiscWithinAWindowAreTheDiscsIdsTheWindowHolds) {
  const ParticleGrid grid(GridParams{});
  const Vec2 centre(30.2, 29.7);
  std::vector<Vec2> all_positions;
  const std::vector<int> all = grid.IdsInDisc(centre, 6.0, &all_positions);
  const GridWindow window{27, 33, 10, 8};  // columns 27 … 36, rows 33 … 40: the disc's top edge
  std::vector<int> ids;
  std::vector<Vec2> positions;
  grid.IdsInDisc(centre, 6.0, window, &ids, &positions);
  std::vector<int> expected;
  std::vector<Vec2> expected_positions;
  for (std::size_t k = 0; k < all.size(); ++k) {
    const int column = grid.Column(all[k]), row = grid.Row(all[k]);
    if (column < 27 || column > 36 || row < 33 || row > 40) continue;
    expected.push_back(all[k]);
    expected_positions.push_back(all_positions[k]);
  }
  ASSERT_FALSE(expected.empty());
  EXPECT_LT(expected.size(), all.size());
  EXPECT_EQ(ids, expected);
  EXPECT_EQ(positions, expected_positions);
  grid.IdsInDisc(centre, 6.0, GridWindow{50, 0, 5, 5}, &ids, &positions);  // apart from the disc
  EXPECT_TRUE(ids.empty());
  EXPECT_TRUE(positions.empty());
}


// IdsInDisc with squared distances against the disc test on every particle of the grid, for
// centres on, off and outside the grid and radii from below a cell to beyond the grid: the
// same ids and, bit for bit, the positions and (Position(id) − c).squaredNorm().
TEST(ParticleGrid, IdsInDiscWithSquaredDistancesIsTheDiscTestOnEveryParticle) {
  const ParticleGrid grid(GridParams{Vec2(-3.25, 1.5), 40.0, 30.0, 0.5});
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> coordinate(-10.0, 45.0);
  std::uniform_real_distribution<double> size(0.0, 12.0);
  std::vector<int> ids;
  std::vector<Vec2> positions;
  std::vector<double> squared;
  for (int trial = 0; trial < 300; ++trial) {
    const Vec2 centre = trial % 7 == 0 ? grid.Position(trial * 13 % grid.size()) : Vec2(coordinate(rng), coordinate(rng));
    const double radius = trial % 11 == 0 ? 0.5 * (trial % 5) : (trial % 13 == 0 ? 60.0 : size(rng));
    grid.IdsInDisc(centre, radius, grid.Window(), &ids, &positions, &squared);
    std::vector<int> expected;
    for (int id = 0; id < grid.size(); ++id) {
      const Vec2 d = grid.Position(id) - centre;
      if (d.x() * d.x() + d.y() * d.y() <= radius * radius) expected.push_back(id);
    }
    ASSERT_EQ(ids, expected) << trial;
    ASSERT_EQ(positions.size(), ids.size());
    ASSERT_EQ(squared.size(), ids.size());
    for (std::size_t k = 0; k < ids.size(); ++k) {
      ASSERT_EQ(positions[k], grid.Position(ids[k]));
      ASSERT_EQ(std::bit_cast<std::uint64_t>(squared[k]),
                std::bit_cast<std::uint64_t>((grid.Position(ids[k]) - centre).squaredNorm()));
    }
  }
}

}  // namespace
}  // namespace cuvtrack::phd
