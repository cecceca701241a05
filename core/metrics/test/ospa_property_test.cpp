// OSPA and the assignment solver against brute force, and the metric axioms.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include "core/metrics/assignment.h"
#include "core/metrics/ospa.h"

namespace cuvtrack::metrics {
namespace {

using Set = std::vector<Vec2>;

// Points on a coarse lattice (duplicates and ties likely) or anywhere in a 30 m box.
rc::Gen<Vec2> Point() {
  return rc::gen::oneOf(
      rc::gen::map(rc::gen::pair(rc::gen::inRange(0, 6), rc::gen::inRange(0, 6)),
                   [](const std::pair<int, int>& p) { return Vec2(3.0 * p.first, 3.0 * p.second); }),
      rc::gen::map(rc::gen::pair(rc::gen::inRange(-15000, 15000), rc::gen::inRange(-15000, 15000)),
                   [](const std::pair<int, int>& p) { return Vec2(p.first * 1e-3, p.second * 1e-3); }));
}

// An integer uniform in [0, max] whatever the generation size (RapidCheck scales inRange by
// size, which would make large sets rare).
rc::Gen<int> UpTo(int max) {
  std::vector<int> values(static_cast<std::size_t>(max) + 1);
  std::iota(values.begin(), values.end(), 0);
  return rc::gen::elementOf(values);
}

// A set of 0 … max_size points, sizes uniform.
rc::Gen<Set> PointSet(int max_size) {
  return rc::gen::mapcat(UpTo(max_size),
                         [](int size) { return rc::gen::container<Set>(static_cast<std::size_t>(size), Point()); });
}

// min over injective maps rows → columns by enumerating the permutations of the columns.
double BruteForceAssignment(const CostMatrix& cost) {
  std::vector<int> columns(static_cast<std::size_t>(cost.columns));
  std::iota(columns.begin(), columns.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    double total = 0.0;
    for (int i = 0; i < cost.rows; ++i) total += cost(i, columns[static_cast<std::size_t>(i)]);
    best = std::min(best, total);
  } while (std::next_permutation(columns.begin(), columns.end()));
  return cost.rows == 0 ? 0.0 : best;
}

// Eq. (11) literally: the minimum over all permutations of {1…n}.
double BruteForceOspa(Set x, Set y, double c, double p) {
  if (x.size() > y.size()) std::swap(x, y);
  const std::size_t m = x.size();
  const std::size_t n = y.size();
  if (n == 0) return 0.0;
  std::vector<std::size_t> pi(n);
  std::iota(pi.begin(), pi.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    double total = std::pow(c, p) * static_cast<double>(n - m);
    for (std::size_t i = 0; i < m; ++i) total += std::pow(std::min(c, (x[i] - y[pi[i]]).norm()), p);
    best = std::min(best, total);
  } while (std::next_permutation(pi.begin(), pi.end()));
  return std::pow(best / static_cast<double>(n), 1.0 / p);
}

bool Close(double a, double b) { return std::abs(a - b) <= 1e-9 * (1.0 + std::abs(b)); }

rc::Gen<double> Order() { return rc::gen::element(1.0, 1.5, 2.0, 3.0); }

RC_GTEST_PROP(AssignmentProperty, MatchesBruteForceUpToSeven, ()) {
  const int columns = *UpTo(7);
  const int rows = *UpTo(columns);
  const auto values = *rc::gen::container<std::vector<int>>(static_cast<std::size_t>(rows * columns),
                                                           rc::gen::inRange(-50, 100));
  CostMatrix cost{rows, columns, {}};
  for (const int v : values) cost.values.push_back(v * 0.37);
  const Assignment a = SolveAssignment(cost);
  RC_ASSERT(a.column_of_row.size() == static_cast<std::size_t>(rows));
  std::vector<int> used = a.column_of_row;
  std::sort(used.begin(), used.end());
  RC_ASSERT(std::adjacent_find(used.begin(), used.end()) == used.end());
  double total = 0.0;
  for (int i = 0; i < rows; ++i) {
    const int j = a.column_of_row[static_cast<std::size_t>(i)];
    RC_ASSERT(j >= 0 && j < columns);
    total += cost(i, j);
  }
  RC_ASSERT(total == a.cost);
  RC_ASSERT(Close(a.cost, BruteForceAssignment(cost)));
}

RC_GTEST_PROP(OspaProperty, MatchesBruteForceUpToSeven, ()) {
  const Set x = *PointSet(7);
  const Set y = *PointSet(7);
  const double c = *rc::gen::element(0.5, 4.0, 10.0);
  const double p = *Order();
  RC_ASSERT(Close(Ospa(x, y, c, p), BruteForceOspa(x, y, c, p)));
}

RC_GTEST_PROP(OspaProperty, IdentityAndSymmetry, ()) {
  const Set x = *PointSet(7);
  const Set y = *PointSet(7);
  const double p = *Order();
  RC_ASSERT(Ospa(x, x, 10.0, p) == 0.0);
  const Set shuffled = [&] {
    Set s = x;
    std::reverse(s.begin(), s.end());
    return s;
  }();
  RC_ASSERT(Ospa(x, shuffled, 10.0, p) == 0.0);
  RC_ASSERT(Close(Ospa(x, y, 10.0, p), Ospa(y, x, 10.0, p)));
}

RC_GTEST_PROP(OspaProperty, BoundedByTheCutoff, ()) {
  const Set x = *PointSet(7);
  const Set y = *PointSet(7);
  const double c = *rc::gen::element(0.5, 4.0, 10.0);
  const double d = Ospa(x, y, c, *Order());
  RC_ASSERT(d >= 0.0);
  RC_ASSERT(d <= c);
  if (x.size() != y.size()) RC_ASSERT(d > 0.0);
}

RC_GTEST_PROP(OspaProperty, TriangleInequality, ()) {
  const Set x = *PointSet(6);
  const Set y = *PointSet(6);
  const Set z = *PointSet(6);
  const double c = *rc::gen::element(0.5, 4.0, 10.0);
  const double p = *Order();
  RC_ASSERT(Ospa(x, z, c, p) <= Ospa(x, y, c, p) + Ospa(y, z, c, p) + 1e-9);
}

}  // namespace
}  // namespace cuvtrack::metrics
