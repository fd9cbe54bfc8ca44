#include "core/depth_uncertainty.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace vantage {

namespace {

// sigma^2 d d^T + lat^2 (I - d d^T) for a unit d.
Eigen::Matrix3d directional(const Eigen::Vector3d& d, double along, double across) {
  const Eigen::Matrix3d ddt = d * d.transpose();
  return along * ddt + across * (Eigen::Matrix3d::Identity() - ddt);
}

// Unit ray from c to x; falls back to +z when x == c (a degenerate single view).
Eigen::Vector3d unitRay(const Eigen::Vector3d& x, const Eigen::Vector3d& c, double* range) {
  const Eigen::Vector3d v = x - c;
  *range = v.norm();
  if (!(*range > 1e-12)) return Eigen::Vector3d::UnitZ();
  return v / *range;
}

}  // namespace

DepthModel::DepthModel(double sigma_img, double focal, double sigma_max2)
    : sigma_img_px(sigma_img), focal_px(focal), sigma_max_sq(sigma_max2) {
  const double eps = 2.0 * std::atan(sigma_img_px / (2.0 * focal_px));  // Eq. (10)
  cos_eps = std::cos(eps);
  sin_eps = std::sin(eps);
  const double k = sigma_img_px / focal_px;
  lat_per_r2 = k * k;
}

double depthVariance(const Eigen::Vector3d& x, const Eigen::Vector3d& c_i, const Eigen::Vector3d& c_k,
                     double sigma_img_px, double focal_px, double sigma_max_sq) {
  return depthVariance(x, c_i, c_k, DepthModel(sigma_img_px, focal_px, sigma_max_sq));
}

double depthVariance(const Eigen::Vector3d& x, const Eigen::Vector3d& c_i, const Eigen::Vector3d& c_k,
                     const DepthModel& m) {
  const Eigen::Vector3d xi = x - c_i;
  return detail::depthVarianceOf(xi, x - c_k, xi.squaredNorm(), m);
}

double lateralVariance(double range_m, double sigma_img_px, double focal_px) {
  const double s = range_m * sigma_img_px / focal_px;
  return s * s;
}

Eigen::Matrix3d pairCovariance(const Eigen::Vector3d& x, const Eigen::Vector3d& c_i,
                               const Eigen::Vector3d& c_k, double sigma_img_px, double focal_px,
                               double sigma_max_sq) {
  double range = 0;
  const Eigen::Vector3d d = unitRay(x, c_i, &range);
  const double lat = std::max(lateralVariance(range, sigma_img_px, focal_px), 1e-12);
  return directional(d, depthVariance(x, c_i, c_k, sigma_img_px, focal_px, sigma_max_sq),
                     std::min(lat, sigma_max_sq));
}

Eigen::Matrix3d pairInformation(const Eigen::Vector3d& x, const Eigen::Vector3d& c_i,
                                const Eigen::Vector3d& c_k, double sigma_img_px, double focal_px,
                                double sigma_max_sq) {
  return pairInformation(x, c_i, c_k, DepthModel(sigma_img_px, focal_px, sigma_max_sq));
}

Eigen::Matrix3d RankOneInformation::matrix() const { return directional(d, along, across); }

Eigen::Matrix3d pairInformation(const Eigen::Vector3d& x, const Eigen::Vector3d& c_i,
                                const Eigen::Vector3d& c_k, const DepthModel& m) {
  return pairInformationParts(x, c_i, c_k, m).matrix();
}

Eigen::Matrix3d singleViewCovariance(const Eigen::Vector3d& x, const Eigen::Vector3d& c,
                                     double sigma_img_px, double focal_px, double sigma_max_sq) {
  double range = 0;
  const Eigen::Vector3d d = unitRay(x, c, &range);
  const double lat = std::max(lateralVariance(range, sigma_img_px, focal_px), 1e-12);
  return directional(d, sigma_max_sq, std::min(lat, sigma_max_sq));
}

Eigen::Matrix3d singleViewInformation(const Eigen::Vector3d& x, const Eigen::Vector3d& c,
                                      const DepthModel& m) {
  return singleViewInformationParts(x, c, m).matrix();
}

Eigen::Matrix3d singleViewInformation(const Eigen::Vector3d& x, const Eigen::Vector3d& c,
                                      double sigma_img_px, double focal_px, double sigma_max_sq) {
  return singleViewInformation(x, c, DepthModel(sigma_img_px, focal_px, sigma_max_sq));
}

}  // namespace vantage
