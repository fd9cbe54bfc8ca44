#pragma once
// What every waypoint exporter needs: the firmware flavour, compass headings, and the plan's
// waypoints in WGS84 with the conventions of ground stations.

#include <string>
#include <vector>

#include "io/geodetic.h"
#include "mission/mission_plan.h"

namespace vantage::io {

enum class Firmware { Px4, ArduPilot };

// "px4" | "ardupilot" (ConfigError naming `field` and the valid names otherwise).
Firmware parseFirmware(const std::string& name, const std::string& field = "--firmware");
std::string firmwareName(Firmware firmware);

// Compass heading, degrees clockwise from north, in [0, 360), from an ENU yaw (0 = east, CCW).
double compassHeadingDeg(double yaw_rad);
// The same heading in (-180, 180] (DJI WPML).
double compassHeadingSignedDeg(double yaw_rad);

const char* waypointKindName(mission::WaypointKind kind);
// "takeoff" | "transit" | "view" | "land"; InputError naming `origin` otherwise.
mission::WaypointKind parseWaypointKind(const std::string& name, const std::string& origin);

struct GeoWaypoint {
  const mission::Waypoint* source = nullptr;
  GeodeticPoint geo;             // altitude AMSL
  double relative_altitude_m = 0.0;  // above home
  double heading_deg = 0.0;          // compass, [0, 360)
  double gimbal_pitch_deg = 0.0;     // ground-station convention: negative = down
};

// The frame at the plan's home point (ConfigError when the home point is invalid).
GeodeticFrame planFrame(const mission::MissionPlan& plan);
// Local ENU of a plan point relative to home: position_m - (start.x, start.y, 0).
Eigen::Vector3d relativeToHome(const mission::MissionPlan& plan, const Eigen::Vector3d& position_m);
// Every waypoint of the plan in WGS84. InputError when a waypoint is not finite.
std::vector<GeoWaypoint> geoWaypoints(const mission::MissionPlan& plan);
// The geofence polygon (plan.geofence_m, local) in WGS84, first vertex not repeated.
std::vector<GeodeticPoint> geoFence(const mission::MissionPlan& plan);

// Fixed-point text of `value` with `decimals` digits, C locale, "-0" printed as "0".
std::string formatFixed(double value, int decimals);

}  // namespace vantage::io
