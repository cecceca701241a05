#pragma once
/// @file
/// Target-state extraction from the particle PHD, for OSPA: two rules, chosen by
/// ExtractionParams::method.

#include <span>
#include <string_view>
#include <vector>

#include "core/phd/particle_grid.h"

namespace cuvtrack::phd {

/// How target states are read off the PHD.
enum class ExtractionMethod {
  /// Local maxima of the grid weight over a (2k+1) × (2k+1) cell window whose window mass is at
  /// least a threshold (the rule of the paper's filter lineage; the default).
  kLocalMaxima,
  /// N̂ = round(Σ w) peaks by greedy non-maximum suppression (this project's first rule).
  kRoundedMass,
};

/// "local_maxima" or "rounded_mass".
[[nodiscard]] std::string_view ExtractionMethodName(ExtractionMethod method);

/// Parameters of the extraction.
struct ExtractionParams {
  /// Which rule. Default kLocalMaxima (the paper's lineage: the authors' public PHD filter).
  ExtractionMethod method = ExtractionMethod::kLocalMaxima;
  /// kLocalMaxima: the window is (2 k + 1) cells on a side, k = window_half_width. Default 2,
  /// a 5 × 5 window (the lineage's window; 5 m on the 1 m grid of Sec. 5.2).
  int window_half_width = 2;
  /// kLocalMaxima: the least window mass Σ_{j∈W} w_j of a peak. Default 0.5 (ours: the window
  /// mass is the expected number of targets in it, and 0.5 is where rounding that count, the
  /// kRoundedMass rule applied to one window, gives one target).
  double window_mass_threshold = 0.5;
  /// kRoundedMass: radius ρ_s in m of the neighbourhood a peak absorbs (non-maximum
  /// suppression) and over which its position is averaged. Default 2 m (ours: twice the grid
  /// resolution of Sec. 5.2, about the distance one target's mass spreads in a step on a 1 m
  /// grid).
  double suppression_radius = 2.0;
};

/// One extracted target: its position and the PHD mass it stands for.
struct TargetEstimate {
  /// Weighted mean of the window or absorbed neighbourhood.
  Vec2 position = Vec2::Zero();
  /// Σ w over the window or absorbed neighbourhood.
  double mass = 0.0;
};

/// Extracts target states with params.method:
///
/// **kLocalMaxima.** With W(p) the cells of the window of half-width k around particle p,
/// clipped to the grid (so smaller at the edges), p is a peak when
///   w_p > 0,  every j ∈ W(p) \ {p} has w_j < w_p or (w_j = w_p and j > p)  (a plateau's
///   lowest id wins),  and  M(p) = Σ_{j∈W(p)} w_j ≥ window_mass_threshold.
/// Its estimate is the weighted mean Σ_{j∈W(p)} w_j x_j / M(p), its mass M(p) (exact sums).
/// Diffuse mass (the initial weight, unobserved clutter) makes no peak however much of it
/// there is in total. Estimates come out by ascending peak id.
///
/// **kRoundedMass.** N̂ = round(Σ_j w_j) (Σ exact, rounded half away from zero) by greedy
/// peak selection with non-maximum suppression:
///   1. visit particles by weight descending, ties by ascending id;
///   2. an unsuppressed particle p with w_p > 0 becomes a peak; its neighbourhood is the set
///      A of unsuppressed particles j with ‖x_j − x_p‖ ≤ ρ_s; the estimate is the weighted
///      mean Σ_{j∈A} w_j x_j / Σ_{j∈A} w_j (exact sums), its mass Σ_{j∈A} w_j;
///   3. mark A suppressed; stop after N̂ peaks or when no positive weight is left.
/// Estimates come out in the order found (heaviest peak particle first).
///
/// Both are deterministic. @throws std::invalid_argument ("weights") for a size other than
/// the grid's, ("suppression_radius") for a negative or non-finite radius,
/// ("window_half_width") for a negative half-width, or ("window_mass_threshold") for a
/// threshold that is not finite and > 0.
[[nodiscard]] std::vector<TargetEstimate> ExtractTargets(const ParticleGrid& grid, std::span<const double> weights,
                                                         const ExtractionParams& params = {});

/// The positions of ExtractTargets, for OSPA.
[[nodiscard]] std::vector<Vec2> ExtractTargetPositions(const ParticleGrid& grid, std::span<const double> weights,
                                                       const ExtractionParams& params = {});

}  // namespace cuvtrack::phd
