#pragma once
// A hand-made mission for the exporter tests: home near Bonn, start (local) at (0, -23, 0),
// take-off to 20 m, 8 views on a 20 m square around home at 20 m looking at home with the
// gimbal 30 deg down, land at the start: 10 waypoints. Geofence: a 60 m square around home.

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mission/mission_plan.h"
#include "tests/temp_dir.h"

namespace vantage::io::test {

// Appends a waypoint flown straight from the last one at cruise speed (no hover): its distance,
// ETA, straight-line time home, margin and after_critical flag; views trigger the camera.
inline void addWaypoint(mission::MissionPlan& plan, mission::WaypointKind kind, const Eigen::Vector3d& p,
                        double yaw, double pitch) {
  mission::Waypoint w;
  w.kind = kind;
  w.position_m = p;
  w.yaw_rad = yaw;
  w.gimbal_pitch_rad = pitch;
  const double d = plan.waypoints.empty()
                       ? 0.0
                       : plan.waypoints.back().distance_m + (p - plan.waypoints.back().position_m).norm();
  w.distance_m = d;
  w.eta_s = d / plan.cruise_speed_mps;
  w.time_home_s = (p - plan.start_m).norm() / plan.cruise_speed_mps;
  w.margin_s = plan.time_limit_s - (w.eta_s + w.time_home_s);
  w.after_critical = w.eta_s >= plan.t_critical_s;
  w.trigger_camera = kind == mission::WaypointKind::View;
  plan.waypoints.push_back(w);
}

inline mission::MissionPlan squarePlan() {
  mission::MissionPlan plan;
  plan.home.latitude_deg = 50.7260;
  plan.home.longitude_deg = 7.0863;
  plan.home.altitude_amsl_m = 60.0;
  plan.start_m = Eigen::Vector3d(0.0, -23.0, 0.0);
  plan.time_limit_s = 1200.0;
  plan.cruise_speed_mps = 2.0;
  plan.t_critical_s = 40.0;
  const Eigen::Vector2d home(plan.start_m.x(), plan.start_m.y());
  for (const Eigen::Vector2d& c : {Eigen::Vector2d(-30, -30), Eigen::Vector2d(30, -30),
                                   Eigen::Vector2d(30, 30), Eigen::Vector2d(-30, 30)})
    plan.geofence_m.push_back(home + c);

  auto add = [&](mission::WaypointKind kind, Eigen::Vector3d p, double yaw, double pitch) {
    addWaypoint(plan, kind, p, yaw, pitch);
  };
  add(mission::WaypointKind::Takeoff, plan.start_m + Eigen::Vector3d(0, 0, 20), M_PI / 2, 0.0);
  const double pitch = 30.0 * M_PI / 180.0;
  for (int k = 0; k < 8; ++k) {
    // Corners and edge midpoints of the square of half-side 10 m around home, counter-clockwise.
    static const double offsets[8][2] = {{10, 0},  {10, 10},  {0, 10},  {-10, 10},
                                         {-10, 0}, {-10, -10}, {0, -10}, {10, -10}};
    const Eigen::Vector2d xy = home + Eigen::Vector2d(offsets[k][0], offsets[k][1]);
    const double yaw = std::atan2(home.y() - xy.y(), home.x() - xy.x());  // facing home
    add(mission::WaypointKind::View, Eigen::Vector3d(xy.x(), xy.y(), 20.0), yaw, pitch);
  }
  add(mission::WaypointKind::Land, plan.start_m, 0.0, 0.0);
  return plan;
}

// A plan with `n` waypoints: take-off, n-2 views on a line, land.
inline mission::MissionPlan longPlan(int n) {
  mission::MissionPlan plan = squarePlan();
  plan.waypoints.resize(1);
  for (int k = 0; k < n - 2; ++k) {
    mission::Waypoint w;
    w.kind = mission::WaypointKind::View;
    w.position_m = plan.start_m + Eigen::Vector3d(k * 1.0, 5.0, 20.0);
    w.trigger_camera = true;
    w.eta_s = 10.0 + k;
    plan.waypoints.push_back(w);
  }
  mission::Waypoint land;
  land.kind = mission::WaypointKind::Land;
  land.position_m = plan.start_m;
  plan.waypoints.push_back(land);
  return plan;
}

inline std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

inline std::string formatsDir() { return VANTAGE_FORMATS_DIR; }

// A fresh folder, removed when the test program ends (tests/temp_dir.h).
inline std::string tempDir(const std::string& name) {
  return vantage_test::freshTempDir("io", name);
}

inline std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

inline std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t p = line.find(sep, start);
    out.push_back(line.substr(start, p == std::string::npos ? std::string::npos : p - start));
    if (p == std::string::npos) break;
    start = p + 1;
  }
  return out;
}

}  // namespace vantage::io::test
