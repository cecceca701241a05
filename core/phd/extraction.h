#pragma once
/// @file
/// Target-state extraction from the particle PHD, for OSPA.

#include <span>
#include <vector>

#include "core/phd/particle_grid.h"

namespace cuvtrack::phd {

/// Parameters of the peak extraction.
struct ExtractionParams {
  /// Radius ρ_s in m of the neighbourhood a peak absorbs (non-maximum suppression) and over
  /// which its position is averaged. Default 2 m (ours: twice the grid resolution of Sec. 5.2,
  /// about the distance one target's mass spreads in a step on a 1 m grid).
  double suppression_radius = 2.0;
};

/// One extracted target: its position and the PHD mass of its neighbourhood.
struct TargetEstimate {
  /// Weighted mean of the absorbed neighbourhood.
  Vec2 position = Vec2::Zero();
  /// Σ w over the absorbed neighbourhood.
  double mass = 0.0;
};

/// Extracts N̂ = round(Σ_j w_j) target states (Σ exact, rounded half away from zero) by greedy
/// peak selection with non-maximum suppression:
///   1. visit particles by weight descending, ties by ascending id;
///   2. an unsuppressed particle p with w_p > 0 becomes a peak; its neighbourhood is the set
///      A of unsuppressed particles j with ‖x_j − x_p‖ ≤ ρ_s; the estimate is the weighted
///      mean Σ_{j∈A} w_j x_j / Σ_{j∈A} w_j (exact sums), its mass Σ_{j∈A} w_j;
///   3. mark A suppressed; stop after N̂ peaks or when no positive weight is left.
/// Estimates come out in the order found (heaviest peak particle first). Deterministic.
/// @throws std::invalid_argument ("weights") for a size other than the grid's, or
/// ("suppression_radius") for a negative or non-finite radius.
[[nodiscard]] std::vector<TargetEstimate> ExtractTargets(const ParticleGrid& grid, std::span<const double> weights,
                                                         const ExtractionParams& params = {});

/// The positions of ExtractTargets, for OSPA.
[[nodiscard]] std::vector<Vec2> ExtractTargetPositions(const ParticleGrid& grid, std::span<const double> weights,
                                                       const ExtractionParams& params = {});

}  // namespace cuvtrack::phd
