#include "core/depth_uncertainty.h"

#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

namespace vantage {
namespace {

constexpr double kSmax = 1e7;

// Right angle at c_i: x = (0, 0, 10), c_i = 0, c_k = (10, 0, 0). Then alpha = 90 deg,
// beta = 45 deg, beta+ = 45 deg + e with e = 2 atan(sigma / 2f), gamma = 45 deg - e, and
// |x+| = 10 sin(45 + e) / sin(45 - e) = 10 (1 + tan e) / (1 - tan e), so
// sigma^2 = (|x+| - 10)^2 = (20 tan e / (1 - tan e))^2.
TEST(DepthVariance, RightAngleMatchesHandDerivation) {
  const double f = 1000.0, sigma = 1.0;
  const double t = std::tan(2.0 * std::atan(sigma / (2.0 * f)));
  const double expected = std::pow(20.0 * t / (1.0 - t), 2);
  const double v = depthVariance({0, 0, 10}, {0, 0, 0}, {10, 0, 0}, sigma, f, kSmax);
  EXPECT_NEAR(v, expected, 1e-12);
  EXPECT_NEAR(v, 4.008e-4, 1e-6);  // 20 mm standard deviation at 10 m with a 10 m baseline
}

TEST(DepthVariance, ShorterBaselineIsWorse) {
  const double wide = depthVariance({0, 0, 10}, {0, 0, 0}, {10, 0, 0}, 1.0, 1000.0, kSmax);
  const double narrow = depthVariance({0, 0, 10}, {0, 0, 0}, {1, 0, 0}, 1.0, 1000.0, kSmax);
  EXPECT_GT(narrow, 10 * wide);
}

TEST(DepthVariance, DegenerateGeometryGivesSigmaMax) {
  const Eigen::Vector3d x(0, 0, 10), c(0, 0, 0);
  EXPECT_EQ(depthVariance(x, c, c, 1.0, 1000.0, kSmax), kSmax);                        // zero baseline
  EXPECT_EQ(depthVariance(x, c, {0, 0, 5e-7}, 1.0, 1000.0, kSmax), kSmax);             // |b| < 1e-6
  EXPECT_EQ(depthVariance(x, c, {0, 0, 5}, 1.0, 1000.0, kSmax), kSmax);                // along the ray
  EXPECT_EQ(depthVariance(x, c, {0, 0, -5}, 1.0, 1000.0, kSmax), kSmax);               // behind
  EXPECT_EQ(depthVariance(x, c, {0, 0, 20}, 1.0, 1000.0, kSmax), kSmax);               // beyond x
  EXPECT_EQ(depthVariance(x, x, {1, 0, 0}, 1.0, 1000.0, kSmax), kSmax);                // x at c_i
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(depthVariance({nan, 0, 10}, c, {1, 0, 0}, 1.0, 1000.0, kSmax), kSmax);
  // Nearly parallel rays: never negative, never above sigma_max^2.
  for (double dx : {1e-5, 1e-4, 1e-3}) {
    const double v = depthVariance(x, c, {dx, 0, 0}, 1.0, 1000.0, kSmax);
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, kSmax);
  }
}

TEST(PairCovariance, EigenvaluesAreDepthAndLateralVariance) {
  const Eigen::Vector3d x(3, 4, 0), ci(0, 0, 0), ck(4, -3, 0);
  const double f = 1000.0;
  const Eigen::Matrix3d S = pairCovariance(x, ci, ck, 1.0, f, kSmax);
  const double along = depthVariance(x, ci, ck, 1.0, f, kSmax);
  const double lat = std::pow(5.0 * 1.0 / f, 2);
  const Eigen::Vector3d d = x.normalized();
  EXPECT_NEAR(d.dot(S * d), along, 1e-15);
  const Eigen::Vector3d e = Eigen::Vector3d(0, 0, 1);
  EXPECT_NEAR(e.dot(S * e), lat, 1e-15);
  const Eigen::Matrix3d I = pairInformation(x, ci, ck, 1.0, f, kSmax);
  EXPECT_LT((S * I - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(SingleViewCovariance, SigmaMaxAlongTheRay) {
  const Eigen::Matrix3d S = singleViewCovariance({0, 0, 10}, {0, 0, 0}, 1.0, 1000.0, kSmax);
  EXPECT_DOUBLE_EQ(S(2, 2), kSmax);
  EXPECT_NEAR(S(0, 0), 1e-4, 1e-18);
  EXPECT_NEAR(S(1, 1), 1e-4, 1e-18);
}

}  // namespace
}  // namespace vantage
