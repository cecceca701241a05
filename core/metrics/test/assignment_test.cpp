#include "core/metrics/assignment.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace cuvtrack::metrics {
namespace {

TEST(Assignment, SquareExample) {
  const CostMatrix cost{3, 3, {4, 1, 3, 2, 0, 5, 3, 2, 2}};
  const Assignment a = SolveAssignment(cost);
  EXPECT_EQ(a.column_of_row, (std::vector<int>{1, 0, 2}));
  EXPECT_DOUBLE_EQ(a.cost, 5.0);
}

TEST(Assignment, RectangularPicksTheCheapestColumns) {
  const CostMatrix cost{2, 4, {9, 9, 1, 9, 9, 9, 2, 0.5}};
  const Assignment a = SolveAssignment(cost);
  EXPECT_EQ(a.column_of_row, (std::vector<int>{2, 3}));
  EXPECT_DOUBLE_EQ(a.cost, 1.5);
}

TEST(Assignment, NegativeCostsAndEmpty) {
  const CostMatrix cost{2, 2, {-1, -5, -3, -2}};
  EXPECT_DOUBLE_EQ(SolveAssignment(cost).cost, -8.0);
  const Assignment empty = SolveAssignment(CostMatrix{0, 3, {}});
  EXPECT_TRUE(empty.column_of_row.empty());
  EXPECT_EQ(empty.cost, 0.0);
  EXPECT_EQ(SolveAssignment(CostMatrix{}).cost, 0.0);
}

TEST(Assignment, RejectsBadInput) {
  EXPECT_THROW((void)SolveAssignment(CostMatrix{2, 1, {1, 2}}), std::invalid_argument);
  EXPECT_THROW((void)SolveAssignment(CostMatrix{1, 2, {1}}), std::invalid_argument);
  EXPECT_THROW((void)SolveAssignment(CostMatrix{1, 2, {1, std::nan("")}}), std::invalid_argument);
}

}  // namespace
}  // namespace cuvtrack::metrics
