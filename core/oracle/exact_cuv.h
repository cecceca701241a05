#pragma once
/// @file
/// Exact CUV oracle: U_i, conv(U_i) and the CUV neighbours of Def. 3 computed in exact
/// arithmetic with square roots from the double inputs, and a certificate comparing a float
/// cell with them. For the property suites and `cuv cells --certify` only (slow: every number
/// is an exact algebraic expression); no production path may call it. The exact kernel lives
/// in exact_cuv.cpp alone; this header speaks Eigen.
///
/// Maths (coordinates centred on q̂_i, p_j = q̂_j − q̂_i, a_j = ρ_i + ρ_j, h_j = (‖p_j‖² − a_j²)/2):
/// constraint j is g_j(x) = ‖x‖ − ‖x − p_j‖ − a_j ≤ 0, vacuous when ‖p_j‖ ≤ a_j. Its branch
/// g_j = 0 is exactly {x : a_j ‖x‖ = p_j·x − h_j}, so a wall s + t·d meets it where
/// a_j² ‖s + t d‖² = (p_j·s − h_j + t p_j·d)² with p_j·x ≥ h_j, and two branches meet where
/// x = x₀ + r w solves both relations for r = ‖x‖ and ‖x₀ + r w‖² = r². Membership
/// g_j(x) ≤ 0 is decided without nested roots as L ≤ 2 a_j ‖x − p_j‖,
/// L = 2 p_j·x − ‖p_j‖² − a_j².

#include <cstddef>
#include <span>
#include <vector>

#include "core/geometry/cuv_cell.h"
#include "core/geometry/environment.h"
#include "core/geometry/types.h"

namespace cuvtrack::oracle {

/// A CUV neighbour found exactly: robot `id`'s branch bounds ∂U_i along arcs whose chords sum
/// to at least `arc_lower_bound` (each chord is at most its arc, and the exact sum is rounded
/// down, so this bounds the length from below).
struct ExactNeighbor {
  int id = 0;
  double arc_lower_bound = 0.0;
};

/// The exact cell of one robot, with every exact quantity rounded to double for output.
struct ExactCuvCell {
  std::vector<geometry::Vec2> corners;  ///< Corners of U_i (E's corners, wall–branch, branch–branch), deduplicated.
  geometry::Polygon hull;               ///< conv(U_i), CCW, its vertices rounded to double.
  std::vector<ExactNeighbor> neighbors; ///< Def. 3 neighbours, ascending id.
  std::vector<int> ball_overlaps;       ///< Ids with ‖q̂_i − q̂_j‖ ≤ ρ_i + ρ_j (exact comparison).
};

/// The exact cell of robots[index] against every other robot. Precondition: as
/// geometry::ValidateRobots (positions in E, distinct, ρ ≥ 0, finite). Throws
/// std::invalid_argument when index is out of range.
[[nodiscard]] ExactCuvCell ComputeExactCuvCell(const geometry::Environment& environment,
                                               std::span<const geometry::RobotEstimate> robots, std::size_t index);

/// Def. 1 decided exactly at the double point x: x ∈ E and g_j(x) ≤ 0 for every j ≠ index.
[[nodiscard]] bool IsInExactUvCell(const geometry::Environment& environment,
                                   std::span<const geometry::RobotEstimate> robots, std::size_t index,
                                   const geometry::Vec2& x);

/// What a float cell must meet to be certified, as fractions of diam(E).
struct CertifyOptions {
  /// d_H(C_i, conv(U_i)) allowed: CuvOptions::hausdorff_fraction, (1 + √2) · tolerance_fraction
  /// (a corner kept within the tolerance, then the square dilation).
  double hausdorff_fraction = geometry::CuvOptions{}.hausdorff_fraction();
  /// A neighbour whose exact arc bound exceeds this must be reported, and a robot may be
  /// reported or not only below it: 20 × the cell's resolution (docs/status.md).
  double arc_fraction = 20.0 * geometry::CuvOptions{}.tolerance_fraction;
  /// Ball-overlap lists may differ only for pairs within this of touching, | ‖q̂_i − q̂_j‖ − ρ_i − ρ_j |.
  double touching_fraction = geometry::CuvOptions{}.tolerance_fraction;
};

/// The comparison of one float cell with the exact one.
struct CellCertificate {
  /// Every exact corner of U_i lies in the float polygon (exact orientation tests); an edge of
  /// the polygon along a wall of E (both ends within 1e-13 of the coordinates' scale of the
  /// wall line) stands for the wall, since doubles cannot lie exactly on an oblique wall.
  bool contains = false;
  double outside = 0.0;      ///< Largest distance of an exact corner outside the float polygon (0 when contained).
  double hausdorff = 0.0;    ///< d_H(float polygon, exact hull), from the rounded exact hull, in metres.
  double hausdorff_bound = 0.0;  ///< The allowed d_H in metres.
  std::vector<int> missing;  ///< Exact neighbours with arc bound above the resolution not reported,
                             ///< except pairs within touching_fraction of touching.
  std::vector<int> spurious; ///< Ball overlaps reported differently from the exact test, beyond touching_fraction.
  ExactCuvCell exact;        ///< The exact cell compared against.
  [[nodiscard]] bool certified() const {
    return contains && hausdorff <= hausdorff_bound && missing.empty() && spurious.empty();
  }
};

/// Certifies `cell` (the float C_i of robots[index]) against ComputeExactCuvCell: C_i ⊇ conv(U_i)
/// exactly, d_H within the bound, neighbour sets equal up to arcs below the resolution, and the
/// same ball overlaps up to pairs within the resolution of touching.
[[nodiscard]] CellCertificate CertifyCuvCell(const geometry::Environment& environment,
                                             std::span<const geometry::RobotEstimate> robots, std::size_t index,
                                             const geometry::CuvCell& cell, const CertifyOptions& options = {});

}  // namespace cuvtrack::oracle
