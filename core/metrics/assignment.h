#pragma once
/// @file
/// Minimum-cost rectangular assignment (Hungarian method, Jonker–Volgenant shortest
/// augmenting paths with potentials).

#include <vector>

namespace cuvtrack::metrics {

/// A dense cost matrix C ∈ ℝ^{m×n}, row-major: C(i, j) = values[i n + j].
struct CostMatrix {
  /// m, the number of rows (to be assigned).
  int rows = 0;
  /// n ≥ m, the number of columns.
  int columns = 0;
  /// The m n costs, row-major.
  std::vector<double> values;
  /// C(i, j).
  [[nodiscard]] double operator()(int i, int j) const { return values[static_cast<std::size_t>(i * columns + j)]; }
};

/// An optimal assignment: row i goes to column column_of_row[i], all distinct, and
/// cost = Σ_i C(i, column_of_row[i]) (summed in row order).
struct Assignment {
  /// π(i) for each row i.
  std::vector<int> column_of_row;
  /// Σ_i C(i, π(i)).
  double cost = 0.0;
};

/// min over injective π: {0…m−1} → {0…n−1} of Σ_i C(i, π(i)), for m ≤ n, in O(m² n) by m
/// shortest augmenting paths (Dijkstra on reduced costs C(i, j) − u_i − v_j ≥ 0). Ties are
/// broken deterministically (lowest column index first). An empty matrix gives an empty
/// assignment of cost 0.
/// @throws std::invalid_argument ("cost") if m > n, the value count is not m n, a dimension is
/// negative, or a cost is not finite.
[[nodiscard]] Assignment SolveAssignment(const CostMatrix& cost);

}  // namespace cuvtrack::metrics
