#pragma once
// The result of planning: waypoints in the local ENU frame with predicted timing, ready for the
// exporters in io/. Home (the start) is the origin of the geodetic frame.

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/camera.h"
#include "mission/mission_options.h"

namespace vantage::mission {

enum class WaypointKind { Takeoff, Transit, View, Land };

struct Waypoint {
  WaypointKind kind = WaypointKind::View;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // local ENU, relative to home
  double yaw_rad = 0.0;          // ENU yaw of the camera (0 = east, counter-clockwise)
  double gimbal_pitch_rad = 0.0; // below horizontal positive
  double eta_s = 0.0;            // predicted mission time on arrival
  double distance_m = 0.0;       // distance flown on arrival
  double time_home_s = 0.0;      // time to fly home and land from here
  double margin_s = 0.0;         // time_limit - (eta + time_home)
  bool after_critical = false;   // eta >= t_critical
  bool trigger_camera = false;   // take images at this waypoint
};

// A waypoint at `p` facing the vertical axis through `axis_xy` (paper 3.2), with its timing:
// the margin is what is left of `time_limit_s` after arriving at `eta_s` and flying home.
inline Waypoint makeWaypoint(WaypointKind kind, const Eigen::Vector3d& p, const Eigen::Vector2d& axis_xy,
                             double gimbal_pitch_rad, double eta_s, double distance_m,
                             double time_home_s, double time_limit_s, bool trigger_camera) {
  Waypoint w;
  w.kind = kind;
  w.position_m = p;
  w.yaw_rad = yawTowardsAxis(p, axis_xy);
  w.gimbal_pitch_rad = gimbal_pitch_rad;
  w.eta_s = eta_s;
  w.distance_m = distance_m;
  w.time_home_s = time_home_s;
  w.margin_s = time_limit_s - (eta_s + time_home_s);
  w.trigger_camera = trigger_camera;
  return w;
}

struct MissionPlan {
  HomeOptions home;                 // geodetic origin (home = local (start.x, start.y, 0))
  Eigen::Vector3d start_m = Eigen::Vector3d::Zero();  // local position of home
  double time_limit_s = 0.0;
  double cruise_speed_mps = 1.0;
  double climb_speed_mps = 0.0;    // MissionOptions' climb and descent rates (0: MODEL's clock)
  double descent_speed_mps = 0.0;
  double t_critical_s = 0.0;        // the first decision time at which T(t) became 1 (or limit)
  std::vector<Eigen::Vector2d> geofence_m;  // local polygon; empty = the box's footprint
  double max_altitude_m = 120.0;
  std::vector<Waypoint> waypoints;  // take-off first, land last
  // false: no clear return home could be planned from the last waypoint (status no_return): the
  // plan ends there and exporters add no return-to-launch (an unchecked straight line).
  bool return_planned = true;
  // The vertical axis the camera faces on every leg (local xy, paper 3.2); NaN when unknown (a
  // plan.json written before 2026-12-17).
  Eigen::Vector2d camera_axis_xy_m =
      Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  // > 0: the camera also records along the legs at this rate (camera.record_legs, frame_rate_hz);
  // 0: photos at the views only.
  double leg_frame_rate_hz = 0.0;
};

}  // namespace vantage::mission
