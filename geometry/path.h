#pragma once
// A flight path: a polyline in the world frame (ENU metres).

#include <vector>

#include <Eigen/Core>

namespace vantage::geometry {

struct Path {
  std::vector<Eigen::Vector3d> points_m;  // first = where the vehicle is, last = the target

  double lengthM() const;
  // Largest change of flight direction along the path, in radians (0 = straight on), including
  // the turn from `incoming_direction` (zero vector: none) into the first leg. Legs shorter than
  // 1e-6 m carry no direction.
  double maxDirectionChangeRad(const Eigen::Vector3d& incoming_direction) const;
  // Unit direction of the last leg (zero when the path has no leg).
  Eigen::Vector3d finalDirection() const;
};

// The part of `path` from its start up to arc length s_m, and the part from s_m to its end (s_m
// clamped to [0, length]); the point at s_m ends the one and starts the other.
Path pathPrefix(const Path& path, double s_m);
Path pathSuffix(const Path& path, double s_m);

// Angle in radians between two directions; 0 when either is (near) zero.
double angleBetweenRad(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace vantage::geometry
