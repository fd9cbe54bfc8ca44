#include "core/covariance_intersection.h"

#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "core/depth_uncertainty.h"

namespace vantage {
namespace {

Eigen::MatrixXd randomSpd(int n, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> logscale(-3.0, 3.0);
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) q(i, j) = g(rng);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(q);
  const Eigen::MatrixXd Q = qr.householderQ();
  Eigen::VectorXd ev(n);
  for (int i = 0; i < n; ++i) ev[i] = std::pow(10.0, logscale(rng));
  return Q * ev.asDiagonal() * Q.transpose();
}

// Brute force: dense grid over w, then a fine grid around the best cell.
double bruteForceWeight(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  auto det = [&](double w) { return (w * A + (1 - w) * B).determinant(); };
  double best_w = 0, best = det(0);
  for (int k = 1; k <= 10000; ++k) {
    const double w = k / 10000.0;
    if (det(w) > best) best = det(w), best_w = w;
  }
  const double lo = std::max(0.0, best_w - 1e-4), hi = std::min(1.0, best_w + 1e-4);
  for (int k = 0; k <= 10000; ++k) {
    const double w = lo + (hi - lo) * k / 10000.0;
    if (det(w) > best) best = det(w), best_w = w;
  }
  return best_w;
}

TEST(ClosedFormCiWeight, EqualsBruteForceOnRandomSpd) {
  std::mt19937_64 rng(42);
  for (int n = 1; n <= 3; ++n) {
    for (int trial = 0; trial < 60; ++trial) {
      const Eigen::MatrixXd A = randomSpd(n, rng), B = randomSpd(n, rng);
      const double w = closedFormCiWeight(A, B);
      const double wb = bruteForceWeight(A, B);
      const double det_w = (w * A + (1 - w) * B).determinant();
      const double det_b = (wb * A + (1 - wb) * B).determinant();
      EXPECT_GE(det_w, det_b * (1 - 1e-9)) << "n=" << n << " trial " << trial;
      EXPECT_NEAR(w, wb, 2e-3) << "n=" << n << " trial " << trial;
      if (n == 3) {
        const Eigen::Matrix3d A3 = A, B3 = B;
        EXPECT_NEAR(closedFormCiWeight(A3, B3), w, 1e-6) << "trial " << trial;
      }
    }
  }
}

TEST(ClosedFormCiWeight, OneDimensionKeepsTheSmallerVariance) {
  Eigen::MatrixXd a(1, 1), b(1, 1);
  a << 4.0;  // information: variance 0.25
  b << 1.0;
  EXPECT_EQ(closedFormCiWeight(a, b), 1.0);
  EXPECT_EQ(closedFormCiWeight(b, a), 0.0);
}

TEST(ClosedFormCiWeight, OrthogonalDirectionalEstimatesMixHalfAndHalf) {
  // diag(1, 100) and diag(100, 1): det(w A + (1-w) B) is symmetric about w = 1/2.
  const Eigen::Matrix3d A = Eigen::Vector3d(1, 100, 1).asDiagonal();
  const Eigen::Matrix3d B = Eigen::Vector3d(100, 1, 1).asDiagonal();
  EXPECT_NEAR(closedFormCiWeight(A, B), 0.5, 1e-12);
}

std::vector<Eigen::Matrix3d> randomInputs(int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  std::vector<Eigen::Matrix3d> covs;
  const Eigen::Vector3d x(0, 0, 0);
  for (int j = 0; j < n; ++j) {
    if (j % 2 == 0) {
      covs.push_back(randomSpd(3, rng));
    } else {  // directional pair estimates, as the map produces (1e-4 .. 1e7 m^2)
      const Eigen::Vector3d ci(u(rng), u(rng), u(rng) + 15.0), ck(u(rng), u(rng), u(rng) + 15.0);
      covs.push_back(pairCovariance(x, ci, ck, 1.0, 1093.8, 1e7));
    }
  }
  return covs;
}

TEST(CovarianceIntersection, CeresNeverWorseThanSeedAndNoWorseThanAnyInput) {
  std::mt19937_64 rng(7);
  int refined = 0;
  for (int trial = 0; trial < 80; ++trial) {
    const int n = 2 + trial % 6;
    const auto covs = randomInputs(n, rng);
    const CiResult seed = fuseSequentialClosedForm(covs);
    const CiResult r = fuseCovarianceIntersection(covs);
    EXPECT_LE(r.trace, seed.trace) << "trial " << trial;
    double min_input = 1e300;
    for (const auto& c : covs) min_input = std::min(min_input, c.trace());
    EXPECT_LE(r.trace, min_input * (1 + 1e-9)) << "trial " << trial;
    double sum = 0;
    for (double w : r.weights) {
      EXPECT_GE(w, 0.0);
      sum += w;
    }
    EXPECT_NEAR(sum, 1.0, 1e-9);
    EXPECT_NEAR(r.trace, r.covariance.trace(), 1e-12 * r.trace);
    refined += r.refined ? 1 : 0;
  }
  EXPECT_GT(refined, 10);  // the trace criterion differs from the determinant seed
}

TEST(CovarianceIntersection, TwoInputsMatchBruteForceTrace) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const auto covs = randomInputs(2, rng);
    const Eigen::Matrix3d A = covs[0].inverse(), B = covs[1].inverse();
    double best = 1e300;
    for (int k = 0; k <= 100000; ++k) {
      const double w = k / 100000.0;
      best = std::min(best, (w * A + (1 - w) * B).inverse().trace());
    }
    const CiResult r = fuseCovarianceIntersection(covs);
    EXPECT_LE(r.trace, best * (1 + 1e-6)) << "trial " << trial;
  }
}

TEST(CovarianceIntersection, SequentialSeedWeightsAreOnTheSimplex) {
  const Eigen::Matrix3d A = Eigen::Vector3d(1, 100, 1).asDiagonal();
  const Eigen::Matrix3d B = Eigen::Vector3d(100, 1, 1).asDiagonal();
  const CiResult r = fuseSequentialClosedFormInfo({A, B});
  ASSERT_EQ(r.weights.size(), 2u);
  EXPECT_NEAR(r.weights[0], 0.5, 1e-12);
  EXPECT_NEAR(r.weights[1], 0.5, 1e-12);
  // (0.5 A + 0.5 B)^-1 = diag(1/50.5, 1/50.5, 1)
  EXPECT_NEAR(r.trace, 2.0 / 50.5 + 1.0, 1e-12);
}

}  // namespace
}  // namespace vantage
