#include "geometry/path.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace vantage::geometry {

namespace {
constexpr double kMinLegM = 1e-6;
}

double Path::lengthM() const {
  double length = 0.0;
  for (std::size_t i = 1; i < points_m.size(); ++i) length += (points_m[i] - points_m[i - 1]).norm();
  return length;
}

double angleBetweenRad(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double na = a.norm(), nb = b.norm();
  if (na < kMinLegM || nb < kMinLegM) return 0.0;
  // atan2 of |a x b| and a.b is accurate for small and near-pi angles alike.
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

double Path::maxDirectionChangeRad(const Eigen::Vector3d& incoming_direction) const {
  double worst = 0.0;
  Eigen::Vector3d previous = incoming_direction;
  for (std::size_t i = 1; i < points_m.size(); ++i) {
    const Eigen::Vector3d leg = points_m[i] - points_m[i - 1];
    if (leg.norm() < kMinLegM) continue;
    worst = std::max(worst, angleBetweenRad(previous, leg));
    previous = leg;
  }
  return worst;
}

Eigen::Vector3d Path::finalDirection() const {
  for (std::size_t i = points_m.size(); i-- > 1;) {
    const Eigen::Vector3d leg = points_m[i] - points_m[i - 1];
    if (leg.norm() >= kMinLegM) return leg.normalized();
  }
  return Eigen::Vector3d::Zero();
}

}  // namespace vantage::geometry
