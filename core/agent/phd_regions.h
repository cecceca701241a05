#pragma once
/// @file
/// The regions S over which a robot of the distributed PHD filter finds its exchange sets
/// E_r(S) = {k : S ∩ C_k ≠ ∅}: the expanded cell C̃_r (whom to ask for the prior) and the
/// field-of-view polygon ⊇ F_r (who holds particles its scan updates). Both are conservative
/// supersets, so an exchange set found over them can only hold extra robots, never miss one.

#include <optional>

#include "core/geometry/types.h"

namespace cuvtrack::agent {

struct PhdContext;  // core/agent/phd_agent.h

/// C̃_r = conv(C_r ⊕ B(ε)), ε = v_max Δt (1 + 10⁻⁶) + 10⁻⁹ h: contains every source x − o of
/// the motion kernel for x ∈ C_r; C_r itself for static targets.
[[nodiscard]] geometry::Polygon ExpandedCell(const PhdContext& context, const geometry::Polygon& cell);

/// RegionMeetsCell(ExpandedCell(context, cell), other) when cheap bounds settle it without
/// building C̃_r (ExpandedPolygonMeetsIfClear), nullopt otherwise.
[[nodiscard]] std::optional<bool> ExpandedCellMeetsIfClear(const PhdContext& context, const geometry::Polygon& cell,
                                                           const geometry::Polygon& other);

/// RegionMeetsCell(FieldOfViewPolygon(context, position), cell) when cheap bounds settle it
/// without building the polygon (DiscPolygonMeetsIfClear), nullopt otherwise.
[[nodiscard]] std::optional<bool> FieldOfViewMeetsIfClear(const PhdContext& context, const geometry::Vec2& position,
                                                          const geometry::Polygon& cell);

/// A convex polygon containing the closed sensor disc F_r = B(q̂, R) with a relative margin
/// of 10⁻⁹ (so every particle phd::FieldOfViewIds returns lies inside).
[[nodiscard]] geometry::Polygon FieldOfViewPolygon(const PhdContext& context, const geometry::Vec2& position);

/// How far ExpandedCell reaches beyond the cell, at most: every point of C̃_r lies within this
/// distance of C_r in each coordinate (the circumradius of its 16-gons), so cells whose boxes are
/// farther apart cannot meet it. 0 for static targets.
[[nodiscard]] double ExpandedCellReach(const PhdContext& context);

/// How far FieldOfViewPolygon reaches from q̂, at most (its circumradius).
[[nodiscard]] double FieldOfViewReach(const PhdContext& context);

}  // namespace cuvtrack::agent
