#pragma once
/// @file
/// The per-robot decision of one step (Alg. 2 lines 4–11): which point the robot heads for,
/// and which controller moves it there. The simulator and the ROS node both call these, so
/// a robot decides the same way wherever it runs.

#include <cstdint>
#include <optional>
#include <span>

#include "core/control/coverage_control.h"
#include "core/geometry/types.h"

namespace cuvtrack::control {

/// How a robot builds its cells and moves.
enum class CellMethod : std::uint8_t {
  kCuv,       ///< CUV cells from the uncertainty balls, Alg. 2 with the CAR (the paper's method).
  kBaseline,  ///< Ref. [9]: Voronoi cells of the estimates with ρ ignored, no CAR.
};

/// φ(x) = Σ_k N(x; μ_k, σ² I), each component cut off beyond `cutoff_sigmas` σ: the
/// centroid ∫_P x φ / ∫_P φ over the convex polygon P. Per component it is exact when the
/// cut-off disc lies inside P (mass 1 at μ_k) or outside it (nothing); otherwise the
/// degree-5 triangle rule on P clipped to the component's cut-off box. nullopt when ∫_P φ = 0
/// or P is degenerate. Precondition: σ > 0.
[[nodiscard]] std::optional<geometry::Vec2> GaussianMixtureCentroid(const geometry::Polygon& polygon,
                                                                    std::span<const geometry::Vec2> means, double sigma,
                                                                    double cutoff_sigmas = 5.0);

/// The point c of Alg. 2 line 4: a fixed goal when the robot has one (the antipodal swap),
/// else the weighted centroid of its cell (PHD or information density) when that cell carries
/// weight, else the cell's geometric centroid.
[[nodiscard]] geometry::Vec2 ChooseTarget(const geometry::Polygon& owned_cell, const std::optional<geometry::Vec2>& goal,
                                          const std::optional<geometry::Vec2>& weighted_centroid);

/// One step's motion toward `target`: the baseline goes straight (PlanBaselineMotion); the CUV
/// method runs Alg. 2 with the CAR (PlanCoverageMotion) and, when M_i is empty, recovers toward
/// the deepest point of V_i (PlanRecoveryMotion). Throws as those functions.
[[nodiscard]] MotionCommand DecideMotion(CellMethod method, const geometry::Vec2& estimate,
                                         const geometry::Polygon& voronoi_cell, const std::optional<geometry::Polygon>& car,
                                         const geometry::Vec2& target, const MotionParams& params);

}  // namespace cuvtrack::control
