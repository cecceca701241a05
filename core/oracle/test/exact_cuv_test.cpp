#include "core/oracle/exact_cuv.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace cuvtrack::oracle {
namespace {

using geometry::Environment;
using geometry::Polygon;
using geometry::RobotEstimate;
using geometry::Vec2;

Environment Square(double x0, double y0, double side) {
  return Environment({Vec2(x0, y0), Vec2(x0 + side, y0), Vec2(x0 + side, y0 + side), Vec2(x0, y0 + side)});
}

bool HasVertex(const Polygon& polygon, const Vec2& v, double tolerance) {
  for (const Vec2& w : polygon)
    if ((w - v).norm() <= tolerance) return true;
  return false;
}

// ρ = 0: U_0 is the half of the square left of the bisector x = 1, a rectangle whose edge on the
// bisector (length 2) is robot 7's whole arc.
TEST(ExactCuvTest, BisectorSplitsTheSquare) {
  const Environment e = Square(0, 0, 2);
  const std::vector<RobotEstimate> robots = {{3, Vec2(0.5, 1), 0.0}, {7, Vec2(1.5, 1), 0.0}};
  const ExactCuvCell cell = ComputeExactCuvCell(e, robots, 0);
  ASSERT_EQ(cell.hull.size(), 4u);
  for (const Vec2& v : {Vec2(0, 0), Vec2(1, 0), Vec2(1, 2), Vec2(0, 2)}) EXPECT_TRUE(HasVertex(cell.hull, v, 0.0));
  ASSERT_EQ(cell.neighbors.size(), 1u);
  EXPECT_EQ(cell.neighbors[0].id, 7);
  EXPECT_LE(cell.neighbors[0].arc_lower_bound, 2.0);
  EXPECT_NEAR(cell.neighbors[0].arc_lower_bound, 2.0, 1e-15);
  EXPECT_TRUE(cell.ball_overlaps.empty());
}

// Foci (±1, 0), a = ρ_0 + ρ_1 = 1: the branch is x = ½ √(1 + y²/0.75), x > 0, meeting the walls
// y = ±2 at x = ½ √(19/3). conv(U_0) is the rectangle up to those two points; the only arc
// runs between them, so its chord is 4.
TEST(ExactCuvTest, HyperbolaBranchCornersInClosedForm) {
  const Environment e = Square(-2, -2, 4);
  const std::vector<RobotEstimate> robots = {{1, Vec2(-1, 0), 0.5}, {2, Vec2(1, 0), 0.5}};
  const ExactCuvCell cell = ComputeExactCuvCell(e, robots, 0);
  const double x = 0.5 * std::sqrt(19.0 / 3.0);
  ASSERT_EQ(cell.hull.size(), 4u);
  for (const Vec2& v : {Vec2(-2, -2), Vec2(x, -2), Vec2(x, 2), Vec2(-2, 2)})
    EXPECT_TRUE(HasVertex(cell.hull, v, 1e-15)) << v.transpose();
  ASSERT_EQ(cell.neighbors.size(), 1u);
  EXPECT_EQ(cell.neighbors[0].id, 2);
  EXPECT_LE(cell.neighbors[0].arc_lower_bound, 4.0);
  EXPECT_NEAR(cell.neighbors[0].arc_lower_bound, 4.0, 1e-14);
}

// Membership is decided exactly: the branch vertex (½, 0) is on ∂U_0 (in), the next double
// to its right is out, although the float residual of both rounds to zero or near it.
TEST(ExactCuvTest, MembershipIsExactAtTheBranch) {
  const Environment e = Square(-2, -2, 4);
  const std::vector<RobotEstimate> robots = {{1, Vec2(-1, 0), 0.5}, {2, Vec2(1, 0), 0.5}};
  EXPECT_TRUE(IsInExactUvCell(e, robots, 0, Vec2(0.5, 0)));
  EXPECT_FALSE(IsInExactUvCell(e, robots, 0, Vec2(std::nextafter(0.5, 1.0), 0)));
  EXPECT_TRUE(IsInExactUvCell(e, robots, 0, Vec2(std::nextafter(0.5, 0.0), 0)));
  EXPECT_FALSE(IsInExactUvCell(e, robots, 0, Vec2(-2.5, 0)));  // outside E
}

// Three robots on a line (collinear foci): the two branches of robot 0 are nested, only the
// nearer one bounds U_0.
TEST(ExactCuvTest, CollinearFociNestedBranches) {
  const Environment e = Square(-4, -4, 8);
  const std::vector<RobotEstimate> robots = {{1, Vec2(-2, 0), 0.25}, {2, Vec2(0, 0), 0.25}, {3, Vec2(2, 0), 0.25}};
  const ExactCuvCell cell = ComputeExactCuvCell(e, robots, 0);
  ASSERT_EQ(cell.neighbors.size(), 1u);
  EXPECT_EQ(cell.neighbors[0].id, 2);
  const ExactCuvCell middle = ComputeExactCuvCell(e, robots, 1);
  ASSERT_EQ(middle.neighbors.size(), 2u);
  EXPECT_EQ(middle.neighbors[0].id, 1);
  EXPECT_EQ(middle.neighbors[1].id, 3);
}

TEST(ExactCuvTest, OverlappingBallsAreVacuous) {
  const Environment e = Square(0, 0, 2);
  const std::vector<RobotEstimate> robots = {{3, Vec2(0.5, 1), 0.5}, {7, Vec2(1.5, 1), 0.5}};  // exactly touching
  const ExactCuvCell cell = ComputeExactCuvCell(e, robots, 0);
  EXPECT_EQ(cell.ball_overlaps, std::vector<int>{7});
  EXPECT_TRUE(cell.neighbors.empty());
  EXPECT_EQ(cell.hull.size(), 4u);  // all of E
}

TEST(ExactCuvTest, CertifiesTheFloatCellAndRejectsAShrunkOne) {
  const Environment e = Square(-2, -2, 4);
  const std::vector<RobotEstimate> robots = {{1, Vec2(-1, 0), 0.5}, {2, Vec2(1, 0), 0.5}, {5, Vec2(0.3, 1.4), 0.1}};
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const geometry::CuvCell cell = geometry::ComputeCuvCell(e, robots, i);
    const CellCertificate certificate = CertifyCuvCell(e, robots, i, cell);
    EXPECT_TRUE(certificate.certified()) << i << " gap " << certificate.hausdorff;
    EXPECT_TRUE(certificate.contains);
    EXPECT_LE(certificate.hausdorff, certificate.hausdorff_bound);

    geometry::CuvCell shrunk = cell;
    Vec2 centre = Vec2::Zero();
    for (const Vec2& v : shrunk.polygon) centre += v;
    centre /= static_cast<double>(shrunk.polygon.size());
    shrunk.polygon[0] += 1e-6 * (centre - shrunk.polygon[0]);
    const CellCertificate bad = CertifyCuvCell(e, robots, i, shrunk);
    EXPECT_FALSE(bad.contains);
    EXPECT_GT(bad.outside, 0.0);
    EXPECT_FALSE(bad.certified());

    geometry::CuvCell forgetful = cell;
    forgetful.cuv_neighbors.clear();
    EXPECT_EQ(CertifyCuvCell(e, robots, i, forgetful).missing, cell.cuv_neighbors);
  }
}

TEST(ExactCuvTest, IndexOutOfRangeThrows) {
  const std::vector<RobotEstimate> robots = {{1, Vec2(0.5, 0.5), 0.0}};
  EXPECT_THROW((void)ComputeExactCuvCell(Square(0, 0, 1), robots, 1), std::invalid_argument);
}

}  // namespace
}  // namespace cuvtrack::oracle
