#include "core/geometry/point_index.h"

#include <algorithm>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "core/geometry/test/scale_teams.h"

namespace cuvtrack::geometry {
namespace {

TEST(PointIndex, FindsExactlyThePointsInTheDiscs) {
  std::mt19937_64 engine(7);
  std::vector<Vec2> points;
  // A dense cluster, a sparse field and exact repeats of coordinates (median ties).
  for (int k = 0; k < 300; ++k) points.emplace_back(test::Unit(engine), test::Unit(engine));
  for (int k = 0; k < 300; ++k) points.emplace_back(100.0 * test::Unit(engine), 100.0 * test::Unit(engine));
  for (int k = 0; k < 40; ++k) points.emplace_back(50.0, static_cast<double>(k));
  const PointIndex index(points);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Disc> discs;
    for (int d = 0; d <= trial % 4; ++d)
      discs.push_back({{100.0 * test::Unit(engine), 100.0 * test::Unit(engine)}, 30.0 * test::Unit(engine)});
    std::vector<std::size_t> want;
    for (std::size_t k = 0; k < points.size(); ++k)
      if (std::any_of(discs.begin(), discs.end(), [&](const Disc& d) { return (points[k] - d.centre).norm() <= d.radius; }))
        want.push_back(k);
    EXPECT_EQ(index.InDiscs(discs), want) << "trial " << trial;
    const Disc within{{100.0 * test::Unit(engine), 100.0 * test::Unit(engine)}, 40.0 * test::Unit(engine)};
    std::vector<std::size_t> inside;
    for (const std::size_t k : want)
      if ((points[k] - within.centre).norm() <= within.radius) inside.push_back(k);
    EXPECT_EQ(index.InDiscs(discs, within), inside) << "trial " << trial;
  }
  EXPECT_GT(index.LeafReach(0), 0.0);
  EXPECT_LT(index.LeafReach(0), 1.5);  // its leaf is in the unit cluster
}

TEST(PointIndex, ReportsAPointOnTheCircle) {
  const std::vector<Vec2> points = {{3, 4}, {0, 0}, {-3, -4}, {5, 0.0001}};
  const PointIndex index(points);
  const Disc disc{{0, 0}, 5.0};
  EXPECT_EQ(index.InDiscs({&disc, 1}), (std::vector<std::size_t>{0, 1, 2}));
}

}  // namespace
}  // namespace cuvtrack::geometry
