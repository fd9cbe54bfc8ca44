#include "core/rank_one_ci.h"

#include <algorithm>

#include <Eigen/Eigenvalues>

namespace vantage {

namespace {

void fill(const Eigen::Vector3d& l, const Eigen::Matrix3d& q, double* out) {
  for (int k = 0; k < 3; ++k) out[k] = 1.0 / std::max(l[k], kMinVarianceM2);
  out[3] = out[1] * out[2];
  out[4] = out[0] * out[2];
  out[5] = out[0] * out[1];
  out[6] = out[0] * out[1] * out[2];
  Eigen::Map<Eigen::Matrix3d>(out + 7) = q;
}

}  // namespace

void informationEigen(const Eigen::Matrix3d& covariance, double* out) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(covariance);
  fill(es.eigenvalues(), es.eigenvectors(), out);
}

void informationEigenIsotropic(double variance_m2, double* out) {
  fill(Eigen::Vector3d::Constant(variance_m2), Eigen::Matrix3d::Identity(), out);
}

Eigen::Matrix3d informationMatrix(const double* info) {
  const Eigen::Map<const Eigen::Matrix3d> q(info + 7);
  return q * Eigen::Vector3d(info[0], info[1], info[2]).asDiagonal() * q.transpose();
}

}  // namespace vantage
