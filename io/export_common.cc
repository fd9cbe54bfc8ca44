#include "io/export_common.h"

#include <cmath>
#include <cstdio>

#include "core/error.h"

namespace vantage::io {

Firmware parseFirmware(const std::string& name, const std::string& field) {
  if (name == "px4") return Firmware::Px4;
  if (name == "ardupilot") return Firmware::ArduPilot;
  throw ConfigError(field, field + " = \"" + name + "\": must be one of px4, ardupilot");
}

std::string firmwareName(Firmware firmware) {
  return firmware == Firmware::Px4 ? "px4" : "ardupilot";
}

double compassHeadingDeg(double yaw_rad) {
  double h = std::fmod(90.0 - yaw_rad * 180.0 / M_PI, 360.0);
  if (h < 0) h += 360.0;
  if (h >= 360.0) h -= 360.0;
  return h;
}

double compassHeadingSignedDeg(double yaw_rad) {
  double h = compassHeadingDeg(yaw_rad);
  if (h > 180.0) h -= 360.0;
  return h;
}

const char* waypointKindName(mission::WaypointKind kind) {
  switch (kind) {
    case mission::WaypointKind::Takeoff: return "takeoff";
    case mission::WaypointKind::Transit: return "transit";
    case mission::WaypointKind::View: return "view";
    case mission::WaypointKind::Land: return "land";
  }
  return "view";
}

mission::WaypointKind parseWaypointKind(const std::string& name, const std::string& origin) {
  if (name == "takeoff") return mission::WaypointKind::Takeoff;
  if (name == "transit") return mission::WaypointKind::Transit;
  if (name == "view") return mission::WaypointKind::View;
  if (name == "land") return mission::WaypointKind::Land;
  throw InputError(origin + ": waypoint kind \"" + name +
                   "\" is not one of takeoff, transit, view, land");
}

GeodeticFrame planFrame(const mission::MissionPlan& plan) { return GeodeticFrame(plan.home); }

Eigen::Vector3d relativeToHome(const mission::MissionPlan& plan, const Eigen::Vector3d& position_m) {
  return position_m - Eigen::Vector3d(plan.start_m.x(), plan.start_m.y(), 0.0);
}

std::vector<GeoWaypoint> geoWaypoints(const mission::MissionPlan& plan) {
  const GeodeticFrame frame = planFrame(plan);
  std::vector<GeoWaypoint> out;
  out.reserve(plan.waypoints.size());
  for (std::size_t i = 0; i < plan.waypoints.size(); ++i) {
    const mission::Waypoint& w = plan.waypoints[i];
    if (!w.position_m.allFinite() || !std::isfinite(w.yaw_rad) || !std::isfinite(w.gimbal_pitch_rad))
      throw InputError("mission plan: waypoint " + std::to_string(i) +
                       " has a position, yaw or gimbal pitch that is not finite");
    GeoWaypoint g;
    g.source = &w;
    const Eigen::Vector3d enu = relativeToHome(plan, w.position_m);
    g.geo = frame.toGeodetic(enu);
    g.relative_altitude_m = enu.z();
    // Angles rounded to 1e-6 deg (far below any autopilot's resolution) so that exact values
    // such as -30 print as such.
    g.heading_deg = std::round(compassHeadingDeg(w.yaw_rad) * 1e6) / 1e6;
    if (g.heading_deg >= 360.0) g.heading_deg -= 360.0;
    g.gimbal_pitch_deg = std::round(-w.gimbal_pitch_rad * 180.0 / M_PI * 1e6) / 1e6;
    if (g.gimbal_pitch_deg == 0.0) g.gimbal_pitch_deg = 0.0;  // no "-0"
    out.push_back(g);
  }
  return out;
}

std::vector<GeodeticPoint> geoFence(const mission::MissionPlan& plan) {
  const GeodeticFrame frame = planFrame(plan);
  std::vector<GeodeticPoint> out;
  for (const Eigen::Vector2d& p : plan.geofence_m) {
    const Eigen::Vector3d enu = relativeToHome(plan, Eigen::Vector3d(p.x(), p.y(), 0.0));
    out.push_back(frame.toGeodetic(enu));
  }
  return out;
}

std::string formatFixed(double value, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  std::string s(buf);
  // "-0.000" -> "0.000"
  if (s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

}  // namespace vantage::io
