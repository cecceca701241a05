#include "core/geometry/uncertainty.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <Eigen/LU>

namespace cuvtrack::geometry {

void CheckCovariance(const Eigen::Matrix2d& sigma, const char* what) {
  const std::string name(what);
  if (!sigma.allFinite()) throw std::invalid_argument(name + ": entries must be finite");
  const double scale = sigma.cwiseAbs().maxCoeff();
  if (std::abs(sigma(0, 1) - sigma(1, 0)) > 1e-9 * scale) throw std::invalid_argument(name + ": not symmetric");
  const double trace = sigma(0, 0) + sigma(1, 1);
  const double det = sigma(0, 0) * sigma(1, 1) - sigma(0, 1) * sigma(1, 0);
  const double tolerance = 1e-12 * scale;
  if (sigma(0, 0) < -tolerance || sigma(1, 1) < -tolerance || trace < -tolerance || det < -tolerance * scale)
    throw std::invalid_argument(name + ": not positive semi-definite");
}

double LargestEigenvalue(const Eigen::Matrix2d& sigma) {
  const double mean = 0.5 * (sigma(0, 0) + sigma(1, 1));
  const double half_gap = 0.5 * (sigma(0, 0) - sigma(1, 1));
  const double off = 0.5 * (sigma(0, 1) + sigma(1, 0));
  return mean + std::hypot(half_gap, off);
}

double UncertaintyRadius(const Eigen::Matrix2d& sigma, double c) {
  if (!std::isfinite(c) || c <= 0.0) throw std::invalid_argument("c: must be a finite positive number");
  CheckCovariance(sigma);
  return c * std::sqrt(std::max(0.0, LargestEigenvalue(sigma)));
}

double RadiusForConfidence(const Eigen::Matrix2d& sigma, double p) {
  if (!(p > 0.0 && p < 1.0)) throw std::invalid_argument("confidence: must lie in (0, 1)");
  CheckCovariance(sigma);
  return std::sqrt(-2.0 * std::max(0.0, LargestEigenvalue(sigma)) * std::log1p(-p));
}

double BallProbability(const Eigen::Matrix2d& sigma, double rho, int angular_samples) {
  CheckCovariance(sigma);
  if (!std::isfinite(rho) || rho < 0.0) throw std::invalid_argument("rho: must be finite and non-negative");
  if (angular_samples < 8) throw std::invalid_argument("angular_samples: must be at least 8");
  const double det = sigma.determinant();
  if (!(det > 0.0)) throw std::invalid_argument("covariance: must be positive definite");
  const Eigen::Matrix2d info = sigma.inverse();
  double sum = 0.0;
  const double step = 2.0 * std::numbers::pi / angular_samples;
  for (int k = 0; k < angular_samples; ++k) {
    const Eigen::Vector2d u(std::cos(k * step), std::sin(k * step));
    const double kappa = u.dot(info * u);
    sum += -std::expm1(-0.5 * rho * rho * kappa) / kappa;
  }
  return sum * step / (2.0 * std::numbers::pi * std::sqrt(det));
}

}  // namespace cuvtrack::geometry
