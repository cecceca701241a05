#pragma once
/// @file
/// Radius of the localization uncertainty ball from a position covariance (Sec. 2.2).

#include <Eigen/Core>

namespace cuvtrack::geometry {

/// Throws std::invalid_argument unless Σ is finite, symmetric (|Σ01 − Σ10| ≤ 1e-9 ·
/// max|Σ|) and positive semi-definite (λ_min ≥ −1e-12 · max|Σ|). `what` names the field.
void CheckCovariance(const Eigen::Matrix2d& sigma, const char* what = "covariance");

/// Largest eigenvalue of a symmetric 2×2 matrix, in closed form.
[[nodiscard]] double LargestEigenvalue(const Eigen::Matrix2d& sigma);

/// ρ = c · sqrt(λ_max(Σ)): eq. (5) corrected for units (the paper prints c · λ_max).
/// Throws on a bad Σ or c ≤ 0 / non-finite.
[[nodiscard]] double UncertaintyRadius(const Eigen::Matrix2d& sigma, double c = 3.0);

/// Smallest radius that the isotropic bound certifies for confidence p ∈ (0, 1):
/// P(‖q − q̂‖ ≤ ρ) ≥ 1 − exp(−ρ² / (2 λ_max)), hence ρ = sqrt(−2 λ_max ln(1 − p)).
[[nodiscard]] double RadiusForConfidence(const Eigen::Matrix2d& sigma, double p);

/// Eq. (6): P(q ∈ B(q̂, ρ)) for q ~ N(q̂, Σ). In polar coordinates the radial integral is
/// closed-form, (1 − exp(−ρ² k(θ)/2)) / k(θ) with k(θ) = u(θ)ᵀ Σ⁻¹ u(θ), and the periodic
/// angular integral uses the trapezoidal rule (exponentially convergent).
/// Σ must be positive definite; throws otherwise.
[[nodiscard]] double BallProbability(const Eigen::Matrix2d& sigma, double rho, int angular_samples = 512);

}  // namespace cuvtrack::geometry
