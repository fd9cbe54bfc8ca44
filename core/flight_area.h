#pragma once
// Where the vehicle may fly: a horizontal polygon (geofence, local ENU metres; empty means no
// horizontal limit) and an altitude band above the ground (z = 0).

#include <vector>

#include <Eigen/Core>

namespace vantage {

struct FlightArea {
  std::vector<Eigen::Vector2d> polygon_m;  // simple polygon, either orientation; empty = none
  double min_altitude_m = 2.0;
  double max_altitude_m = 120.0;

  bool containsXY(const Eigen::Vector2d& p) const {
    if (polygon_m.size() < 3) return true;
    bool in = false;  // even-odd rule
    for (std::size_t i = 0, j = polygon_m.size() - 1; i < polygon_m.size(); j = i++) {
      const Eigen::Vector2d& a = polygon_m[i];
      const Eigen::Vector2d& b = polygon_m[j];
      if ((a.y() > p.y()) != (b.y() > p.y()) &&
          p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
        in = !in;
    }
    return in;
  }
  // Inside the polygon and the altitude band (the band's floor does not apply to take-off and
  // landing, which the mission handles).
  bool contains(const Eigen::Vector3d& p) const {
    return p.z() >= min_altitude_m && p.z() <= max_altitude_m && containsXY(p.head<2>());
  }
};

}  // namespace vantage
