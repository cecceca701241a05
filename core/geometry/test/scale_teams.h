#pragma once
/// @file
/// Teams for the scale benchmark and the indexed-vs-scan tests: one robot per 100 m², each in
/// its own 10 m lattice square (uniform in its inner 8 m, so robots are at least 2 m apart),
/// ρ ∈ [0.1, 0.9] m; either over a whole square or over its lower half only (the upper half an
/// empty region, whose neighbours' CUV cells reach across it). Fixed seeds.

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "core/geometry/environment.h"
#include "core/geometry/types.h"

namespace cuvtrack::geometry::test {

/// A team and its square environment.
struct ScaleTeam {
  Environment environment;
  std::vector<RobotEstimate> robots;
};

/// Uniform in [0, 1) from 53 random bits (the same on every standard library).
inline double Unit(std::mt19937_64& engine) { return static_cast<double>(engine() >> 11) * 0x1.0p-53; }

/// n robots (n rounded down to a multiple of the lattice width) on a square of 100 n m², or on
/// the lower half of a square of 200 n m² when `half_empty`. Ids descend, so input order and id
/// order differ.
inline ScaleTeam LatticeTeam(int n, bool half_empty, std::uint64_t seed = 20261215) {
  const int columns = static_cast<int>(std::lround(std::sqrt(half_empty ? 2.0 * n : n)));
  const int rows = n / columns;
  const double side = 10.0 * columns;
  std::mt19937_64 engine(seed);
  std::vector<RobotEstimate> robots;
  for (int row = 0; row < rows; ++row) {
    for (int column = 0; column < columns; ++column) {
      const double x = 10.0 * column + 1.0 + 8.0 * Unit(engine);
      const double y = 10.0 * row + 1.0 + 8.0 * Unit(engine);
      const double rho = 0.1 + 0.8 * Unit(engine);
      robots.push_back({rows * columns - static_cast<int>(robots.size()), {x, y}, rho});
    }
  }
  return {Environment({{0, 0}, {side, 0}, {side, side}, {0, side}}), std::move(robots)};
}

}  // namespace cuvtrack::geometry::test
