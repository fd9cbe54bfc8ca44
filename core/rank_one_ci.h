#pragma once
// The two-input CI determinant of the gain (MODEL.md sections 4-5) when the second input has the
// shape of every pair or single-view information matrix, B = a I + b d d^T with a = across > 0,
// a + b = along > 0 and |d| = 1 (RankOneInformation): the maximum of det(w A + (1 - w) B) over
// w in [0, 1] that closedFormCiWeight finds, in O(1) from the eigen-decomposition of A, without
// forming B, an adjugate or a determinant per w.
//
// With u = 1 - w and C = A^-1, the matrix determinant lemma and adj(w A + c I) =
// w^2 adj A + w c (tr A I - A) + c^2 I give det(w A + (1 - w) B) as a cubic in Bernstein form,
//   f(w) = k3 w^3 + k2 w^2 u + k1 w u^2 + k0 u^3,
//   k3 = det A,                     k2 = det A (a (tr C - d^T C d) + (a + b) d^T C d),
//   k1 = a ((a + b)(tr A - d^T A d) + a d^T A d),   k0 = a^2 (a + b) = det B,
// whose coefficients are sums of non-negative terms (tr A >= d^T A d, tr C >= d^T C d), so that
// f is evaluated without cancellation.

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

namespace vantage {

// The invariants of A = C^-1 that the rank-one CI reads, from the eigen-decomposition of C
// (VoxelGrid::surfaceInformationArray keeps them per surface voxel), kInformationEigenSize values:
//   [0, 3)  m_j = 1 / l_j, the eigenvalues of A (l_j those of C, floored at kMinVarianceM2),
//   [3, 6)  m_k m_l, the eigenvalues of adj A (= l_j det A),
//   [6]     det A,
//   [7, 16) the unit eigenvectors, column after column.
// Every term below is then a sum of non-negative parts (no cancellation).
constexpr int kInformationEigenSize = 16;
constexpr double kMinVarianceM2 = 1e-12;
void informationEigen(const Eigen::Matrix3d& covariance, double* out);
// The same for C = v I (an occupied voxel without surface data: v = sigma_max^2).
void informationEigenIsotropic(double variance_m2, double* out);
// A = Q diag(m) Q^T.
Eigen::Matrix3d informationMatrix(const double* info);
inline bool informationValid(const double* info) { return info[6] > 0 && std::isfinite(info[6]); }

// max over w in [0, 1] of det(w A + (1 - w) B), B = along d d^T + across (I - d d^T), A given by
// its invariants. a + b is passed as `along` itself: forming it from b would cancel.
// `v` is d or any multiple of it, with inv_norm_sq = 1 / |v|^2 (d enters only as (q_j . d)^2).
inline double rankOneCiMaxDeterminant(const double* info, double along, double across, const Eigen::Vector3d& v,
                                      double inv_norm_sq = 1.0) {
  const double a = across, ab = along;
  // d in the eigenbasis: s_j = (q_j . d)^2; 1 - s_j is summed from the other two.
  const double* q = info + 7;
  double s[3];
  for (int j = 0; j < 3; ++j) {
    const double e = q[3 * j] * v.x() + q[3 * j + 1] * v.y() + q[3 * j + 2] * v.z();
    s[j] = e * e * inv_norm_sq;
  }
  const double o[3] = {s[1] + s[2], s[0] + s[2], s[0] + s[1]};
  const double* m = info;       // eigenvalues of A
  const double* mu = info + 3;  // eigenvalues of adj A
  const double k3 = info[6];
  // det A (a (tr C - d^T C d) + (a + b) d^T C d) with det A * C = adj A:
  const double k2 = a * (mu[0] * o[0] + mu[1] * o[1] + mu[2] * o[2]) + ab * (mu[0] * s[0] + mu[1] * s[1] + mu[2] * s[2]);
  // a ((a + b)(tr A - d^T A d) + a d^T A d):
  const double k1 = a * (ab * (m[0] * o[0] + m[1] * o[1] + m[2] * o[2]) + a * (m[0] * s[0] + m[1] * s[1] + m[2] * s[2]));
  const double k0 = a * a * ab;
  // log f is concave on [0, 1] (f = det B prod_j (1 + w l_j), l the eigenvalues of A - B relative
  // to B), so f' changes sign at most once there, from + to -: f'(0) <= 0 puts the maximum at
  // w = 0, f'(1) >= 0 at w = 1, otherwise at the one root of f' in (0, 1).
  // f'(w) / 3 = e0 u^2 + 2 e1 w u + e2 w^2 (u = 1 - w), e the differences of the Bernstein coefficients
  // (k0, k1 / 3, k2 / 3, k3).
  constexpr double kThird = 1.0 / 3.0;
  const double e0 = k1 * kThird - k0;
  if (!(e0 > 0)) return std::max(k0, k3);
  const double e2 = k3 - k2 * kThird;
  if (!(e2 < 0)) return std::max(k0, k3);
  const double e1 = (k2 - k1) * kThird;
  const double q2 = e0 - 2.0 * e1 + e2, q1 = 2.0 * (e1 - e0), q0 = e0;  // q2 w^2 + q1 w + q0
  double w;
  if (std::abs(q2) <= 1e-14 * std::max(std::abs(q1), q0)) {
    w = -q0 / q1;
  } else {
    // q0 > 0 > q2 + q1 + q0: a real root in (0, 1); the stable pair of roots, and the one inside.
    const double disc = std::max(0.0, q1 * q1 - 4.0 * q2 * q0);
    const double q = -0.5 * (q1 + std::copysign(std::sqrt(disc), q1));
    const double w1 = q / q2, w2 = q0 / q;
    w = (w1 > 0.0 && w1 < 1.0) ? w1 : w2;
  }
  w = std::min(1.0, std::max(0.0, w));
  const double u = 1.0 - w;
  const double best = ((k3 * w + k2 * u) * w + k1 * u * u) * w + k0 * u * u * u;
  return std::max(best, std::max(k0, k3));
}

}  // namespace vantage
