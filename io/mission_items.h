#pragma once
// The MAVLink mission item sequence shared by the QGroundControl .plan and QGC WPL exporters.
//
// Per plan waypoint, in order:
//   Takeoff -> NAV_TAKEOFF (22) at the take-off waypoint;
//   ArduPilot only: CONDITION_YAW (115) to the waypoint's heading, before the waypoint (ArduPilot
//     ignores NAV_WAYPOINT param 4; it keeps the fixed yaw through the waypoint only with
//     WP_YAW_BEHAVIOR = 0, see docs/formats.md);
//   View: DO_MOUNT_CONTROL (205) with the gimbal pitch, before the waypoint (the gimbal turns in
//     transit), then NAV_WAYPOINT (16) with the heading as param 4 (PX4), then the camera trigger
//     after it when trigger_camera: IMAGE_START_CAPTURE (2000) for PX4, DO_DIGICAM_CONTROL (203)
//     for ArduPilot;
//   Transit -> NAV_WAYPOINT (16); Land -> NAV_LAND (21) at the land waypoint (altitude 0).
// A plan that does not end with Land gets RETURN_TO_LAUNCH (20).

#include <array>
#include <optional>
#include <vector>

#include "io/export_common.h"

namespace vantage::io {

constexpr int kMavCmdNavWaypoint = 16;
constexpr int kMavCmdNavReturnToLaunch = 20;
constexpr int kMavCmdNavLand = 21;
constexpr int kMavCmdNavTakeoff = 22;
constexpr int kMavCmdConditionYaw = 115;
constexpr int kMavCmdDoDigicamControl = 203;
constexpr int kMavCmdDoMountControl = 205;
constexpr int kMavCmdImageStartCapture = 2000;
constexpr int kMavFrameGlobalRelativeAlt = 3;
constexpr int kMavFrameMission = 2;
constexpr int kMavMountModeMavlinkTargeting = 2;

struct MissionItem {
  int command = kMavCmdNavWaypoint;
  int frame = kMavFrameMission;
  std::array<std::optional<double>, 7> params{};  // nullopt = unused (QGC writes null, WPL 0)
  bool has_coordinate = false;                    // a NAV item at params 4..6 (lat, lon, alt)
  int waypoint_index = -1;                        // the plan waypoint it comes from, -1 = none
};

// InputError when the plan has no waypoints or a waypoint is not finite.
std::vector<MissionItem> missionItems(const mission::MissionPlan& plan, Firmware firmware);

}  // namespace vantage::io
