#include "core/geometry/uncertainty.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

namespace cuvtrack::geometry {
namespace {

TEST(UncertaintyRadius, IsCTimesSquareRootOfLargestEigenvalue) {
  Eigen::Matrix2d sigma;
  sigma << 0.01, 0.0, 0.0, 0.04;
  EXPECT_DOUBLE_EQ(UncertaintyRadius(sigma, 3.0), 3.0 * 0.2);
}

TEST(UncertaintyRadius, RotatedCovarianceHasSameRadius) {
  const double angle = 0.7;
  Eigen::Matrix2d rotation;
  rotation << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  const Eigen::Matrix2d sigma = rotation * Eigen::Vector2d(0.09, 0.01).asDiagonal() * rotation.transpose();
  EXPECT_NEAR(UncertaintyRadius(sigma, 2.0), 2.0 * 0.3, 1e-12);
}

TEST(UncertaintyRadius, RejectsBadInput) {
  Eigen::Matrix2d asymmetric;
  asymmetric << 1.0, 0.5, 0.0, 1.0;
  EXPECT_THROW((void)UncertaintyRadius(asymmetric), std::invalid_argument);
  Eigen::Matrix2d indefinite;
  indefinite << 1.0, 2.0, 2.0, 1.0;
  EXPECT_THROW((void)UncertaintyRadius(indefinite), std::invalid_argument);
  Eigen::Matrix2d not_finite = Eigen::Matrix2d::Identity();
  not_finite(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)UncertaintyRadius(not_finite), std::invalid_argument);
  EXPECT_THROW((void)UncertaintyRadius(Eigen::Matrix2d::Identity(), 0.0), std::invalid_argument);
  EXPECT_THROW((void)UncertaintyRadius(Eigen::Matrix2d::Identity(), -1.0), std::invalid_argument);
}

TEST(UncertaintyRadius, AcceptsSingularCovariance) {
  Eigen::Matrix2d line;
  line << 0.04, 0.0, 0.0, 0.0;
  EXPECT_DOUBLE_EQ(UncertaintyRadius(line, 3.0), 0.6);
  EXPECT_DOUBLE_EQ(UncertaintyRadius(Eigen::Matrix2d::Zero(), 3.0), 0.0);
}

TEST(BallProbability, MatchesClosedFormForIsotropicGaussian) {
  // Isotropic: P(‖q − q̂‖ ≤ ρ) = 1 − exp(−ρ²/(2σ²)) exactly; c = 3 gives 98.9 %, not 99.73 %.
  const double sigma2 = 0.04;
  const Eigen::Matrix2d sigma = sigma2 * Eigen::Matrix2d::Identity();
  const double rho = UncertaintyRadius(sigma, 3.0);
  EXPECT_NEAR(BallProbability(sigma, rho), 1.0 - std::exp(-4.5), 1e-12);
  EXPECT_NEAR(BallProbability(sigma, rho), 0.98889, 1e-5);
}

TEST(BallProbability, RadiusForConfidenceIsConservative) {
  Eigen::Matrix2d sigma;
  sigma << 0.09, 0.02, 0.02, 0.03;
  for (double p : {0.5, 0.9, 0.99, 0.9973}) {
    const double rho = RadiusForConfidence(sigma, p);
    EXPECT_GE(BallProbability(sigma, rho), p - 1e-12) << "p = " << p;
  }
  EXPECT_THROW((void)RadiusForConfidence(sigma, 1.0), std::invalid_argument);
  EXPECT_THROW((void)RadiusForConfidence(sigma, 0.0), std::invalid_argument);
}

TEST(BallProbability, EccentricCovarianceCoversMoreThanIsotropic) {
  Eigen::Matrix2d eccentric;
  eccentric << 0.09, 0.0, 0.0, 0.001;
  const double rho = UncertaintyRadius(eccentric, 3.0);
  EXPECT_GT(BallProbability(eccentric, rho), 1.0 - std::exp(-4.5));
  EXPECT_LE(BallProbability(eccentric, rho), 1.0);
}

}  // namespace
}  // namespace cuvtrack::geometry
