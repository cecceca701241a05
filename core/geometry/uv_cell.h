#pragma once
/// @file
/// The uncertain Voronoi (UV) cell of Def. 1, as a membership predicate.

#include <cstddef>
#include <span>

#include "core/geometry/environment.h"
#include "core/geometry/types.h"

namespace cuvtrack::geometry {

/// max_{j≠i} (‖x − q̂_i‖ − ‖x − q̂_j‖ − (ρ_i + ρ_j)): ≤ 0 exactly when every UV constraint of i
/// holds at x (eq. 7 corrected: the nearest point of B_i no farther than the farthest of B_j).
/// −∞ when there is no other robot.
[[nodiscard]] double UvConstraintMargin(const Vec2& x, std::size_t index, std::span<const RobotEstimate> robots);

/// Def. 1: x ∈ U_i ⇔ x ∈ E and ‖x − q̂_i‖ − ‖x − q̂_j‖ ≤ ρ_i + ρ_j for all j ≠ i.
[[nodiscard]] bool IsInUvCell(const Environment& environment, const Vec2& x, std::size_t index,
                              std::span<const RobotEstimate> robots);

}  // namespace cuvtrack::geometry
