#include "core/depth_uncertainty.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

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

// Eq. (6)-(12) step by step, with the angles themselves (acos, atan, sin) in long double: the
// paper's form, as an independent check of the closed form depthVariance uses. (In double, acos
// near 0 and the difference |x+| - |x| lose digits that the closed form keeps.)
double depthVarianceStepByStep(const Eigen::Vector3d& xd, const Eigen::Vector3d& c_id, const Eigen::Vector3d& c_kd,
                               double sigma_img, double f, double smax) {
  using V = Eigen::Matrix<long double, 3, 1>;
  const V x = xd.cast<long double>(), c_i = c_id.cast<long double>(), c_k = c_kd.cast<long double>();
  const V x_i = x - c_i, b = c_k - c_i, a = x_i - b;
  if (b.norm() < 1e-6L || x_i.norm() == 0 || a.norm() == 0) return smax;
  auto angle = [](const V& p, const V& q) {  // atan2 of |p x q| and p . q: accurate everywhere
    return std::atan2(p.cross(q).norm(), p.dot(q));
  };
  const long double alpha = angle(x_i, b);                                        // Eq. (8)
  const long double beta = angle(-a, b);                                          // Eq. (9)
  if (std::sin(alpha + beta) <= 1e-9L) return smax;                               // parallel rays
  const long double eps = 2.0L * std::atan(static_cast<long double>(sigma_img) / (2.0L * f));  // Eq. (10)
  const long double gamma = 3.14159265358979323846264338327950288L - alpha - (beta + eps);     // Eq. (11)
  if (!(gamma > 0 && gamma < 3.14159265358979323846264338327950288L)) return smax;
  const long double x_plus = b.norm() * std::sin(beta + eps) / std::sin(gamma);   // Eq. (12)
  return static_cast<double>(std::min<long double>(std::pow(x_plus - x_i.norm(), 2), smax));  // Eq. (6)
}

TEST(DepthVariance, ClosedFormEqualsTheEquationsStepByStep) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  const double f = 1093.8, sigma = 1.0;
  int compared = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const Eigen::Vector3d x(u(rng), u(rng), u(rng)), c_i(u(rng), u(rng), u(rng));
    // Every fourth c_k close to the line through c_i and x: near-parallel rays.
    Eigen::Vector3d c_k(u(rng), u(rng), u(rng));
    if (trial % 4 == 0) c_k = c_i + (x - c_i) * (u(rng) / 10.0) + Eigen::Vector3d(u(rng), u(rng), u(rng)) * 1e-4;
    const double fast = depthVariance(x, c_i, c_k, sigma, f, kSmax);
    const double step = depthVarianceStepByStep(x, c_i, c_k, sigma, f, kSmax);
    if (step >= kSmax || fast >= kSmax) {
      // Both give sigma_max^2 except where the step-by-step angles round across a threshold.
      const double sin_theta = (x - c_i).normalized().cross((x - c_k).normalized()).norm();
      if (sin_theta > 1e-6) {
        EXPECT_EQ(fast, step) << trial;
      }
      continue;
    }
    ++compared;
    EXPECT_NEAR(fast, step, 1e-9 * step) << "trial " << trial;
  }
  EXPECT_GT(compared, 10000);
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
