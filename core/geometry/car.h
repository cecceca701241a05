#pragma once
/// @file
/// The collision avoidance region (CAR) of Def. 4.

#include <optional>

#include "core/geometry/types.h"

namespace cuvtrack::geometry {

/// M_i = {x ∈ V_i : d(x, ∂V_i) ≥ b_i + b_buffer}. V_i is convex, so this is V_i's edge
/// half-planes each moved inward by b_i + b_buffer. ∂V_i includes the walls of E, so the CAR
/// also keeps the uncertainty ball inside E. nullopt when M_i is empty or has zero area (an
/// expected outcome, not an error). Throws std::invalid_argument when b or b_buffer is
/// negative or not finite.
[[nodiscard]] std::optional<Polygon> ComputeCar(const Polygon& voronoi_cell, double b, double b_buffer);

}  // namespace cuvtrack::geometry
