#pragma once
// The two-input CI determinant of the gain (MODEL.md sections 4-5) when the second input has the
// shape of every pair or single-view information matrix, B = a I + b d d^T with a = across > 0,
// a + b = along > 0 and |d| = 1 (RankOneInformation): the maximum of det(w A + (1 - w) B) over
// w in [0, 1] that closedFormCiWeight finds, in O(1) from the eigen-decomposition of A^-1, without
// forming B, an adjugate or a determinant per w.
//
// With v = 1 - w and C = A^-1, the matrix determinant lemma and adj(w A + c I) =
// w^2 adj A + w c (tr A I - A) + c^2 I give det(w A + (1 - w) B) as a cubic in Bernstein form,
//   f(w) = k3 w^3 + k2 w^2 v + k1 w v^2 + k0 v^3,
//   k3 = det A,                     k2 = det A (a (tr C - d^T C d) + (a + b) d^T C d),
//   k1 = a ((a + b)(tr A - d^T A d) + a d^T A d),   k0 = a^2 (a + b) = det B,
// whose coefficients are sums of non-negative terms (tr A >= d^T A d, tr C >= d^T C d), so that
// f is evaluated without cancellation.

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

namespace vantage {

// A = C^-1 by the eigen-decomposition of C (VoxelGrid::covarianceEigenArray: l0 l1 l2, then the
// unit eigenvectors q0 q1 q2), which keeps every term below a sum of non-negative parts.
struct CiInvariants {
  double lambda[3] = {1, 1, 1};      // eigenvalues of C, m^2
  double inv_lambda[3] = {1, 1, 1};  // of A
  double q[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  double det_a = 1;
  bool valid = false;
};

inline CiInvariants ciInvariantsOfEigen(const double* e) {
  CiInvariants inv;
  for (int k = 0; k < 3; ++k) {
    inv.lambda[k] = e[k];
    inv.inv_lambda[k] = 1.0 / e[k];
  }
  for (int k = 0; k < 9; ++k) inv.q[k] = e[3 + k];
  inv.det_a = inv.inv_lambda[0] * inv.inv_lambda[1] * inv.inv_lambda[2];
  inv.valid = e[0] > 0 && e[1] > 0 && e[2] > 0 && std::isfinite(inv.det_a) && inv.det_a > 0;
  return inv;
}

// max over w in [0, 1] of det(w A + (1 - w) B), B = along d d^T + across (I - d d^T), A given by
// its invariants. a + b is passed as `along` itself: forming it from b would cancel.
inline double rankOneCiMaxDeterminant(const CiInvariants& inv, double along, double across,
                                      const Eigen::Vector3d& d) {
  const double a = across, ab = along;
  // d in the eigenbasis: s_j = (q_j . d)^2; 1 - s_j is summed from the other two (no cancellation).
  double s[3];
  for (int j = 0; j < 3; ++j) {
    const double e = inv.q[3 * j] * d.x() + inv.q[3 * j + 1] * d.y() + inv.q[3 * j + 2] * d.z();
    s[j] = e * e;
  }
  const double o[3] = {s[1] + s[2], s[0] + s[2], s[0] + s[1]};
  const double* l = inv.lambda;
  const double* m = inv.inv_lambda;
  const double r = l[0] * s[0] + l[1] * s[1] + l[2] * s[2];             // d^T C d
  const double r_rest = l[0] * o[0] + l[1] * o[1] + l[2] * o[2];        // tr C - d^T C d
  const double p = m[0] * s[0] + m[1] * s[1] + m[2] * s[2];             // d^T A d
  const double p_rest = m[0] * o[0] + m[1] * o[1] + m[2] * o[2];        // tr A - d^T A d
  const double k3 = inv.det_a;
  const double k2 = inv.det_a * (a * r_rest + ab * r);
  const double k1 = a * (ab * p_rest + a * p);
  const double k0 = a * a * ab;
  auto f = [&](double w) {
    const double v = 1.0 - w;
    return ((k3 * w + k2 * v) * w + k1 * v * v) * w + k0 * v * v * v;
  };
  double best = std::max(k3, k0);  // w = 1, w = 0
  // f'(w) / 3 = e0 v^2 + 2 e1 w v + e2 w^2 with e the differences of the Bernstein coefficients
  // (k0, k1 / 3, k2 / 3, k3): a quadratic q2 w^2 + q1 w + q0.
  const double e0 = k1 / 3.0 - k0, e1 = (k2 - k1) / 3.0, e2 = k3 - k2 / 3.0;
  const double q2 = e0 - 2.0 * e1 + e2, q1 = 2.0 * (e1 - e0), q0 = e0;
  auto consider = [&](double w) {
    if (w > 0.0 && w < 1.0) best = std::max(best, f(w));
  };
  const double scale = std::max({std::abs(q2), std::abs(q1), std::abs(q0)});
  if (scale > 0) {
    if (std::abs(q2) <= 1e-14 * scale) {
      if (q1 != 0) consider(-q0 / q1);
    } else {
      const double disc = q1 * q1 - 4.0 * q2 * q0;
      if (disc >= 0) {
        const double q = -0.5 * (q1 + std::copysign(std::sqrt(disc), q1));  // stable roots
        if (q != 0) {
          consider(q / q2);
          consider(q0 / q);
        }
      }
    }
  }
  return best;
}

}  // namespace vantage
