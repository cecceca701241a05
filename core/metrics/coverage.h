#pragma once
/// @file
/// Coverage metrics of Sec. 5.1.2: the dense-information proportion (DIP) and the optimized
/// robot proportion (OSP).
///
/// The dense-information region is D = E ∩ ⋃_k B(μ_k, r): the points of the environment E within
/// r = 3σ_env of a mean μ_k of the information density's Gaussians (closed discs; the boundary
/// has zero area and does not change DIP).

#include <span>

#include "core/geometry/types.h"

namespace cuvtrack::metrics {

/// area(D) for D = E ∩ ⋃_k B(μ_k, r), exactly up to rounding, by Green's theorem:
/// area(D) = ½ ∮_{∂D} (x dy − y dx), where ∂D (counter-clockwise) is made of
///   - the parts of E's edges inside ⋃_k B(μ_k, r): on edge a + t d (t ∈ [0, 1], d = b − a) a
///     union of t-intervals, each contributing ½ (t₁ − t₀) (a × d), and
///   - the arcs of the circles ∂B(μ_k, r) outside every other disc and inside E: on
///     μ + r(cos θ, sin θ), θ ∈ [θ₀, θ₁], each contributing
///     ½ [r μ_x (sin θ₁ − sin θ₀) − r μ_y (cos θ₁ − cos θ₀) + r² (θ₁ − θ₀)].
/// Disc j removes from circle k the angles within arccos(‖μ_j − μ_k‖ / 2r) of the direction
/// μ_j − μ_k; the half-plane outside E's edge with outward unit normal n removes those within
/// arccos((h − n·μ_k) / r) of n, h the edge's offset. Repeated means count once. O(K² + K |E|)
/// for K means, plus sorting the intervals.
/// @throws std::invalid_argument ("environment") unless E is convex, counter-clockwise and
/// finite (geometry::IsConvexCcw), ("means") for a non-finite mean, ("radius") unless
/// 0 ≤ r < ∞.
[[nodiscard]] double DenseInformationArea(const geometry::Polygon& environment, std::span<const geometry::Vec2> means,
                                          double radius);

/// DIP = area(D) / area(E), in [0, 1] (DenseInformationArea over geometry::Area(E), clamped
/// against rounding). Same exceptions as DenseInformationArea.
[[nodiscard]] double DenseInformationProportion(const geometry::Polygon& environment,
                                                std::span<const geometry::Vec2> means, double radius);

/// OSP = |{i : ‖q̂_i − μ_k‖ ≤ r for some k}| / n, the fraction of the n robots whose estimate q̂_i
/// lies in D (estimates are taken to lie in E, as the controller keeps them there); 0 for an
/// empty team.
/// @throws std::invalid_argument ("estimates") or ("means") for a non-finite point, ("radius")
/// unless 0 ≤ r < ∞.
[[nodiscard]] double OptimizedRobotProportion(std::span<const geometry::Vec2> estimates,
                                              std::span<const geometry::Vec2> means, double radius);

}  // namespace cuvtrack::metrics
