#include "core/metrics/coverage.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "core/geometry/convex_polygon.h"

namespace cuvtrack::metrics {
namespace {

using geometry::Polygon;
using geometry::Vec2;
using Points = std::vector<Vec2>;

constexpr double kPi = std::numbers::pi;

Polygon Square(double side, Vec2 corner = Vec2::Zero()) {
  return {corner, corner + Vec2(side, 0), corner + Vec2(side, side), corner + Vec2(0, side)};
}

// Area of the part of a disc of radius r beyond a chord at distance h from its centre.
double Segment(double r, double h) { return r * r * std::acos(h / r) - h * std::sqrt(r * r - h * h); }

// Area of the intersection of two discs of radius r whose centres are d apart (d ≤ 2r).
double Lens(double r, double d) { return 2.0 * Segment(r, d / 2.0); }

// An independent oracle: the midpoint rule in x over columns of width h, each column's covered
// length computed exactly (E's chord on the vertical line intersected with the union of the
// discs' chords). The length function L(x) is smooth except near the ≤ S = 2K + 2K² + 2K|E|
// abscissae where a circle turns or two boundary curves cross, where L may change by up to
// 2√(2rh) within one column; elsewhere the midpoint error is O(h²). So
// |oracle − area| ≤ S h 2√(2rh) + O(h²) (the bound below takes the O(h²) term as h² area(E)).
struct ColumnOracle {
  double area = 0.0;
  double bound = 0.0;
};

ColumnOracle ColumnArea(const Polygon& environment, const Points& means, double r, double h) {
  double x_lo = environment.front().x();
  double x_hi = x_lo;
  for (const Vec2& v : environment) {
    x_lo = std::min(x_lo, v.x());
    x_hi = std::max(x_hi, v.x());
  }
  const int columns = static_cast<int>(std::ceil((x_hi - x_lo) / h));
  const double width = (x_hi - x_lo) / columns;
  ColumnOracle result;
  for (int c = 0; c < columns; ++c) {
    const double x = x_lo + (c + 0.5) * width;
    // E's chord: y-range of the convex polygon on the line at x.
    double y_lo = std::numeric_limits<double>::infinity();
    double y_hi = -y_lo;
    for (std::size_t k = 0; k < environment.size(); ++k) {
      const Vec2& a = environment[k];
      const Vec2& b = environment[(k + 1) % environment.size()];
      if ((a.x() - x) * (b.x() - x) > 0.0 || a.x() == b.x()) continue;
      const double y = a.y() + (b.y() - a.y()) * (x - a.x()) / (b.x() - a.x());
      y_lo = std::min(y_lo, y);
      y_hi = std::max(y_hi, y);
    }
    std::vector<std::pair<double, double>> chords;
    for (const Vec2& mu : means) {
      const double half2 = r * r - (x - mu.x()) * (x - mu.x());
      if (half2 <= 0.0) continue;
      const double lo = std::max(y_lo, mu.y() - std::sqrt(half2));
      const double hi = std::min(y_hi, mu.y() + std::sqrt(half2));
      if (lo < hi) chords.emplace_back(lo, hi);
    }
    std::sort(chords.begin(), chords.end());
    double covered = 0.0;
    double reach = -std::numeric_limits<double>::infinity();
    for (const auto& [lo, hi] : chords) {
      if (hi <= reach) continue;
      covered += hi - std::max(lo, reach);
      reach = hi;
    }
    result.area += covered * width;
  }
  const double k = static_cast<double>(means.size());
  const double singular = 2 * k + 2 * k * k + 2 * k * static_cast<double>(environment.size());
  result.bound = singular * width * 2.0 * std::sqrt(2.0 * r * width) + width * width * geometry::Area(environment);
  return result;
}

void ExpectMatchesOracle(const Polygon& environment, const Points& means, double r) {
  const ColumnOracle oracle = ColumnArea(environment, means, r, 1e-3);
  EXPECT_NEAR(DenseInformationArea(environment, means, r), oracle.area, oracle.bound);
}

TEST(DenseInformationProportion, DiscInsideTheSquare) {
  const Polygon e = Square(20.0);
  const Points means = {{7, 11}};
  EXPECT_NEAR(DenseInformationArea(e, means, 3.0), 9.0 * kPi, 1e-12);
  EXPECT_NEAR(DenseInformationProportion(e, means, 3.0), 9.0 * kPi / 400.0, 1e-15);
  ExpectMatchesOracle(e, means, 3.0);
}

TEST(DenseInformationProportion, DiscsStraddlingWallsAndCorners) {
  const Polygon e = Square(20.0);
  const double r = 3.0;
  EXPECT_NEAR(DenseInformationArea(e, Points{{10, 0}}, r), kPi * r * r / 2, 1e-12);    // On a wall.
  EXPECT_NEAR(DenseInformationArea(e, Points{{20, 20}}, r), kPi * r * r / 4, 1e-12);   // On a corner.
  EXPECT_NEAR(DenseInformationArea(e, Points{{10, 1}}, r), kPi * r * r - Segment(r, 1.0), 1e-12);
  EXPECT_NEAR(DenseInformationArea(e, Points{{10, -1}}, r), Segment(r, 1.0), 1e-12);  // Centre outside E.
  EXPECT_EQ(DenseInformationArea(e, Points{{10, -5}}, r), 0.0);
  // Cut by two walls, with E's corner inside the disc.
  ExpectMatchesOracle(e, Points{{1, 2}}, r);
}

TEST(DenseInformationProportion, OverlappingDiscsCountOnce) {
  const Polygon e = Square(20.0);
  const double r = 3.0;
  EXPECT_NEAR(DenseInformationArea(e, Points{{8, 10}, {12, 10}}, r), 2 * kPi * r * r - Lens(r, 4.0), 1e-12);
  EXPECT_NEAR(DenseInformationArea(e, Points{{8, 10}, {8, 10}}, r), kPi * r * r, 1e-12);    // Repeated.
  EXPECT_NEAR(DenseInformationArea(e, Points{{8, 10}, {14, 10}}, r), 2 * kPi * r * r, 1e-12);  // Tangent.
  // Covering the whole environment.
  EXPECT_NEAR(DenseInformationProportion(Square(2.0), Points{{1, 1}}, 5.0), 1.0, 1e-15);
  EXPECT_EQ(DenseInformationProportion(e, Points{}, r), 0.0);
  EXPECT_EQ(DenseInformationProportion(e, Points{{1, 1}}, 0.0), 0.0);
}

// Many overlapping discs, some straddling the walls of a triangle far from the origin: the
// exact area agrees with the column oracle within its error bound.
TEST(DenseInformationProportion, MatchesTheColumnOracle) {
  const Vec2 far(1e4, -3e4);
  const Polygon e = {far + Vec2(0, 0), far + Vec2(30, 2), far + Vec2(12, 25)};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coordinate(-3.0, 32.0);
  for (int trial = 0; trial < 5; ++trial) {
    Points means;
    for (int k = 0; k < 12; ++k) {
      const double x = coordinate(rng);
      const double y = coordinate(rng);
      means.push_back(far + Vec2(x, y));
    }
    const double exact = DenseInformationArea(e, means, 4.5);
    EXPECT_GT(exact, 0.0);
    EXPECT_LE(exact, geometry::Area(e) * (1 + 1e-12));
    SCOPED_TRACE(trial);
    ExpectMatchesOracle(e, means, 4.5);
  }
}

TEST(DenseInformationProportion, RejectsBadArguments) {
  const Polygon e = Square(10.0);
  const Points means = {{1, 1}};
  const Polygon clockwise = {{0, 0}, {0, 10}, {10, 10}, {10, 0}};
  EXPECT_THROW((void)DenseInformationProportion(clockwise, means, 1.0), std::invalid_argument);
  EXPECT_THROW((void)DenseInformationProportion(Polygon{{0, 0}, {1, 0}}, means, 1.0), std::invalid_argument);
  EXPECT_THROW((void)DenseInformationProportion(e, Points{{std::nan(""), 0}}, 1.0), std::invalid_argument);
  EXPECT_THROW((void)DenseInformationProportion(e, means, -1.0), std::invalid_argument);
  EXPECT_THROW((void)DenseInformationProportion(e, means, std::numeric_limits<double>::infinity()),
               std::invalid_argument);
}

TEST(OptimizedRobotProportion, CountsEstimatesWithinTheRadiusOfAMean) {
  const Points means = {{0, 0}, {10, 0}};
  const Points estimates = {{0, 3}, {13, 0}, {5, 0}, {10.5, 0.5}, {0, 3.0000001}};
  // (0, 3) and (13, 0) are on the boundary (closed discs), (10.5, 0.5) inside; two outside.
  EXPECT_DOUBLE_EQ(OptimizedRobotProportion(estimates, means, 3.0), 3.0 / 5.0);
  EXPECT_EQ(OptimizedRobotProportion(Points{}, means, 3.0), 0.0);
  EXPECT_EQ(OptimizedRobotProportion(estimates, Points{}, 3.0), 0.0);
  EXPECT_EQ(OptimizedRobotProportion(estimates, means, 100.0), 1.0);
  EXPECT_THROW((void)OptimizedRobotProportion(Points{{std::nan(""), 0}}, means, 3.0), std::invalid_argument);
  EXPECT_THROW((void)OptimizedRobotProportion(estimates, Points{{0, std::nan("")}}, 3.0), std::invalid_argument);
  EXPECT_THROW((void)OptimizedRobotProportion(estimates, means, -3.0), std::invalid_argument);
}

}  // namespace
}  // namespace cuvtrack::metrics
