#pragma once
// Depth uncertainty of a surface point from two views (Eq. 6-12) and the directional covariances
// built from it (MODEL.md section 4). World frame, metres; variances in m^2.

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

namespace vantage {

// The camera constants of Eq. 6-12, with the pixel angle eps of Eq. (10) kept as its cosine and
// sine: computed once per camera rather than once per voxel and view pair.
struct DepthModel {
  double sigma_img_px = 1.0, focal_px = 1.0, sigma_max_sq = 1.0;
  double cos_eps = 1.0, sin_eps = 0.0;
  double lat_per_r2 = 1.0;  // (sigma_img / f)^2: sigma_lat^2 per m^2 of squared range
  DepthModel() = default;
  DepthModel(double sigma_img_px, double focal_px, double sigma_max_sq);
};

// Eq. (6)-(12): variance of the depth of x seen from view centre c_i once a second view c_k has
// seen it. Degenerate geometry (|b| < 1e-6 m, gamma <= 0, sin(gamma) <= 0, any NaN) gives
// sigma_max_sq; the result is never NaN, negative, or above sigma_max_sq.
double depthVariance(const Eigen::Vector3d& x, const Eigen::Vector3d& c_i, const Eigen::Vector3d& c_k,
                     double sigma_img_px, double focal_px, double sigma_max_sq);
double depthVariance(const Eigen::Vector3d& x, const Eigen::Vector3d& c_i, const Eigen::Vector3d& c_k,
                     const DepthModel& m);

// Lateral variance sigma_lat^2 = (|x - c| sigma_img / f)^2 (the pixel footprint at that range).
double lateralVariance(double range_m, double sigma_img_px, double focal_px);

// MODEL 4: Sigma_ik = sigma_ik^2 d d^T + sigma_lat^2 (I - d d^T), d the unit ray from c_i to x.
Eigen::Matrix3d pairCovariance(const Eigen::Vector3d& x, const Eigen::Vector3d& c_i,
                               const Eigen::Vector3d& c_k, double sigma_img_px, double focal_px,
                               double sigma_max_sq);
// Its inverse (information matrix) in closed form, without a matrix inversion.
Eigen::Matrix3d pairInformation(const Eigen::Vector3d& x, const Eigen::Vector3d& c_i,
                                const Eigen::Vector3d& c_k, double sigma_img_px, double focal_px,
                                double sigma_max_sq);
Eigen::Matrix3d pairInformation(const Eigen::Vector3d& x, const Eigen::Vector3d& c_i,
                                const Eigen::Vector3d& c_k, const DepthModel& m);

// The same information matrices as their parts, B = along d d^T + across (I - d d^T) (along =
// 1 / sigma^2 on the ray, across = 1 / sigma_lat^2, d the unit ray from the view centre to x):
// what the gain's rank-one CI (core/rank_one_ci.h) reads instead of the matrix.
struct RankOneInformation {
  Eigen::Vector3d d = Eigen::Vector3d::UnitZ();
  double along = 1.0, across = 1.0;
  Eigen::Matrix3d matrix() const;
};

// MODEL 4: first sight from c: sigma_max^2 along the ray, sigma_lat^2 across it.
Eigen::Matrix3d singleViewCovariance(const Eigen::Vector3d& x, const Eigen::Vector3d& c,
                                     double sigma_img_px, double focal_px, double sigma_max_sq);
Eigen::Matrix3d singleViewInformation(const Eigen::Vector3d& x, const Eigen::Vector3d& c,
                                      double sigma_img_px, double focal_px, double sigma_max_sq);
Eigen::Matrix3d singleViewInformation(const Eigen::Vector3d& x, const Eigen::Vector3d& c,
                                      const DepthModel& m);

// ---- inline: the gain engine calls these per occupied voxel and stored view ----

namespace detail {

// Eq. (6)-(12) from xi = x - c_i and a = x - c_k. The triangle (c_i, c_k, x) has the parallax
// angle theta at x (between xi and a), and gamma = pi - alpha - beta+ = theta - eps; the law of
// sines in the triangle (c_k, x, x+) then gives |x+ - x| = |a| sin(eps) / sin(theta - eps), and
// with |a| |xi| sin(theta - eps) = |a x xi| cos(eps) - (a . xi) sin(eps):
//   sigma^2 = (|a|^2 |xi| sin(eps) / (|a x xi| cos(eps) - (a . xi) sin(eps)))^2,
// one square root instead of the angles' (tests/core/depth_uncertainty_test.cc checks it against
// the equations step by step).
inline double depthVarianceOf(const Eigen::Vector3d& xi, const Eigen::Vector3d& a, double xi2, const DepthModel& m) {
  const double smax = m.sigma_max_sq;
  const double b2 = (xi - a).squaredNorm();  // |c_k - c_i|^2
  const double a2 = a.squaredNorm();
  if (!(b2 >= 1e-12) || !(xi2 > 0) || !(a2 > 0)) return smax;  // |b| < 1e-6 m, x at a centre
  const double k2 = a.cross(xi).squaredNorm();  // (|a| |xi| sin theta)^2
  // Parallel or anti-parallel viewing rays (x on the line through both centres): sin theta = 0.
  if (!(k2 > 1e-18 * a2 * xi2)) return smax;
  const double den = std::sqrt(k2) * m.cos_eps - a.dot(xi) * m.sin_eps;
  if (!(den > 0)) return smax;  // gamma = theta - eps outside (0, pi)
  const double s = a2 * m.sin_eps / den;
  const double var = s * s * xi2;
  if (!(var == var)) return smax;
  return std::min(var, smax);
}

// 1 / sigma_lat^2 at squared range r2: sigma_lat^2 = r2 (sigma_img / f)^2, held in
// [1e-12, sigma_max^2] m^2 (lateralVariance).
inline double acrossInformation(double r2, const DepthModel& m) {
  return 1.0 / std::min(std::max(r2 * m.lat_per_r2, 1e-12), m.sigma_max_sq);
}

// The parts of an information seen along v = x - c (r2 = |v|^2) with `along` = 1 / sigma^2 on the
// ray; d is +z when x is at c.
inline RankOneInformation rankOneInformationOf(const Eigen::Vector3d& v, double r2, double along,
                                               const DepthModel& m) {
  RankOneInformation r;
  r.along = along;
  const double range = std::sqrt(r2);
  if (range > 1e-12) r.d = v / range;
  r.across = acrossInformation(r2, m);
  return r;
}

}  // namespace detail

// pairInformation(x, c_i, c_k, m) as its parts.
inline RankOneInformation pairInformationParts(const Eigen::Vector3d& x, const Eigen::Vector3d& c_i,
                                               const Eigen::Vector3d& c_k, const DepthModel& m) {
  const Eigen::Vector3d xi = x - c_i;
  const double xi2 = xi.squaredNorm();
  return detail::rankOneInformationOf(xi, xi2, 1.0 / std::max(detail::depthVarianceOf(xi, x - c_k, xi2, m), 1e-12), m);
}

// singleViewInformation(x, c, m) as its parts.
inline RankOneInformation singleViewInformationParts(const Eigen::Vector3d& x, const Eigen::Vector3d& c,
                                                     const DepthModel& m) {
  const Eigen::Vector3d v = x - c;
  return detail::rankOneInformationOf(v, v.squaredNorm(), 1.0 / m.sigma_max_sq, m);
}

}  // namespace vantage
