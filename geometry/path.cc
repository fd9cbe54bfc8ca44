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

namespace {

// Index i of the leg [i, i + 1] holding arc length s and the point there.
std::size_t legAt(const Path& path, double s_m, Eigen::Vector3d& at) {
  const auto& p = path.points_m;
  double run_m = 0;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const double len = (p[i + 1] - p[i]).norm();
    if (s_m <= run_m + len) {
      at = len > 0 ? Eigen::Vector3d(p[i] + (p[i + 1] - p[i]) * ((std::max(0.0, s_m - run_m)) / len)) : p[i];
      return i;
    }
    run_m += len;
  }
  at = p.back();
  return p.size() - 1;
}

}  // namespace

Path pathPrefix(const Path& path, double s_m) {
  if (path.points_m.empty()) return path;
  Eigen::Vector3d at;
  const std::size_t i = legAt(path, s_m, at);
  Path out;
  out.points_m.assign(path.points_m.begin(), path.points_m.begin() + static_cast<std::ptrdiff_t>(i) + 1);
  if ((at - out.points_m.back()).norm() > 1e-12) out.points_m.push_back(at);
  return out;
}

Path pathSuffix(const Path& path, double s_m) {
  if (path.points_m.empty()) return path;
  Eigen::Vector3d at;
  const std::size_t i = legAt(path, s_m, at);
  Path out;
  out.points_m.push_back(at);
  for (std::size_t k = i + 1; k < path.points_m.size(); ++k)
    if ((path.points_m[k] - out.points_m.back()).norm() > 1e-12) out.points_m.push_back(path.points_m[k]);
  return out;
}

}  // namespace vantage::geometry
