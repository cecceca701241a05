#pragma once
/// @file
/// Target-state extraction from the particle PHD, for OSPA: two rules, chosen by
/// ExtractionParams::method.

#include <optional>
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

/// Where a local-maxima peak's estimate is placed.
enum class PeakPosition {
  /// The window's weighted mean Σ w_j x_j / Σ w_j (the default).
  kWindowMean,
  /// An option (ours): the vertex of the parabola through ln w at the peak cell and its two
  /// neighbours, per axis (exact when the mass is a sampled Gaussian, which the product of
  /// many scans' likelihoods around a static target is), so a mass that has collapsed onto a
  /// few cells still gives a sub-cell position.
  kLogQuadratic,
};

/// How many targets a local-maxima peak stands for.
enum class TargetsPerPeak {
  /// One (the lineage's rule; the default).
  kOne,
  /// An option (ours): n = max(1, round(M₁(p))), M₁ the mass of the 3 × 3 cells around the
  /// peak rounded (half away from zero), so two targets within a cell of each other, whose
  /// mass makes one peak of about 2, are two estimates (n copies of the peak's estimate, each
  /// with mass M(p) / n). The inner 3 × 3, not the window: a neighbour's mass at the window's
  /// edge would count twice, once in each peak's window.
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
  /// kLocalMaxima, an option (off by default): when set, the peak test is the peak cell's own
  /// weight, w_p ≥ cell_weight_threshold, instead of the window mass (the per-cell test of the
  /// lineage's peak search; the window mass is then reported but not tested).
  std::optional<double> cell_weight_threshold;
  /// kLocalMaxima, an option (off by default; ours, not the paper's: it gives the extraction a
  /// memory of one step): a peak whose window holds one of the `previous` estimates passed to
  /// ExtractTargets is tested against hold_threshold instead of the threshold above (window mass
  /// or cell weight), so a found target survives a step whose misses shrank its mass.
  std::optional<double> hold_threshold;
  /// kLocalMaxima: where the estimate is placed. Default kWindowMean.
  PeakPosition position = PeakPosition::kWindowMean;
  /// kLocalMaxima: how many targets a peak stands for. Default kOne.
  TargetsPerPeak targets_per_peak = TargetsPerPeak::kOne;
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
/// there is in total. Estimates come out by ascending peak id. Options: with
/// cell_weight_threshold τ_c the test M(p) ≥ τ is replaced by w_p ≥ τ_c; with hold_threshold
/// τ_h, a peak p with some previous estimate x in its window (the cell Locate(x) within k
/// columns and k rows of p) is tested against τ_h instead (of τ or τ_c). With position
/// kLogQuadratic the estimate's x is x_p + h (L₋ − L₊) / (2 (L₋ − 2 L₀ + L₊)), L the ln w of
/// the peak's left neighbour, the peak and its right neighbour (y likewise with the rows), on
/// an axis where all three weights are > 0 and L₋ − 2 L₀ + L₊ < 0; else that coordinate of
/// the window mean. With targets_per_peak kRoundedMass a peak gives n = max(1, round(M₁(p)))
/// copies of its estimate, each of mass M(p) / n (M₁: the mass of the 3 × 3 cells around p).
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
/// ("window_half_width") for a negative half-width, or ("window_mass_threshold",
/// "cell_weight_threshold", "hold_threshold") for a threshold that is not finite and > 0.
/// `previous` (the last step's estimates) matters only with hold_threshold.
[[nodiscard]] std::vector<TargetEstimate> ExtractTargets(const ParticleGrid& grid, std::span<const double> weights,
                                                         const ExtractionParams& params = {},
                                                         std::span<const Vec2> previous = {});

/// The positions of ExtractTargets, for OSPA.
[[nodiscard]] std::vector<Vec2> ExtractTargetPositions(const ParticleGrid& grid, std::span<const double> weights,
                                                       const ExtractionParams& params = {},
                                                       std::span<const Vec2> previous = {});

}  // namespace cuvtrack::phd
