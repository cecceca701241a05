#include "core/metrics/assignment.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace cuvtrack::metrics {
namespace {

void Validate(const CostMatrix& cost) {
  if (cost.rows < 0 || cost.columns < 0 || cost.rows > cost.columns) {
    throw std::invalid_argument("SolveAssignment: cost must have 0 <= rows <= columns");
  }
  if (cost.values.size() != static_cast<std::size_t>(cost.rows) * static_cast<std::size_t>(cost.columns)) {
    throw std::invalid_argument("SolveAssignment: cost must hold rows * columns values");
  }
  for (const double c : cost.values) {
    if (!std::isfinite(c)) throw std::invalid_argument("SolveAssignment: cost values must be finite");
  }
}

}  // namespace

Assignment SolveAssignment(const CostMatrix& cost) {
  Validate(cost);
  const int m = cost.rows;
  const int n = cost.columns;
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  // 1-based potentials u (rows), v (columns); row_of[j] is the row matched to column j, 0 if
  // none; column 0 is the virtual start of each augmenting path.
  std::vector<double> u(static_cast<std::size_t>(m) + 1, 0.0);
  std::vector<double> v(static_cast<std::size_t>(n) + 1, 0.0);
  std::vector<int> row_of(static_cast<std::size_t>(n) + 1, 0);
  std::vector<int> previous(static_cast<std::size_t>(n) + 1, 0);
  for (int i = 1; i <= m; ++i) {
    row_of[0] = i;
    int j0 = 0;
    std::vector<double> distance(static_cast<std::size_t>(n) + 1, kInfinity);
    std::vector<bool> done(static_cast<std::size_t>(n) + 1, false);
    do {
      done[static_cast<std::size_t>(j0)] = true;
      const int i0 = row_of[static_cast<std::size_t>(j0)];
      double delta = kInfinity;
      int j1 = 0;
      for (int j = 1; j <= n; ++j) {
        const auto js = static_cast<std::size_t>(j);
        if (done[js]) continue;
        const double reduced = cost(i0 - 1, j - 1) - u[static_cast<std::size_t>(i0)] - v[js];
        if (reduced < distance[js]) {
          distance[js] = reduced;
          previous[js] = j0;
        }
        if (distance[js] < delta) {
          delta = distance[js];
          j1 = j;
        }
      }
      for (int j = 0; j <= n; ++j) {
        const auto js = static_cast<std::size_t>(j);
        if (done[js]) {
          u[static_cast<std::size_t>(row_of[js])] += delta;
          v[js] -= delta;
        } else {
          distance[js] -= delta;
        }
      }
      j0 = j1;
    } while (row_of[static_cast<std::size_t>(j0)] != 0);
    do {
      const int j1 = previous[static_cast<std::size_t>(j0)];
      row_of[static_cast<std::size_t>(j0)] = row_of[static_cast<std::size_t>(j1)];
      j0 = j1;
    } while (j0 != 0);
  }
  Assignment result;
  result.column_of_row.assign(static_cast<std::size_t>(m), -1);
  for (int j = 1; j <= n; ++j) {
    const int i = row_of[static_cast<std::size_t>(j)];
    if (i != 0) result.column_of_row[static_cast<std::size_t>(i - 1)] = j - 1;
  }
  for (int i = 0; i < m; ++i) result.cost += cost(i, result.column_of_row[static_cast<std::size_t>(i)]);
  return result;
}

}  // namespace cuvtrack::metrics
