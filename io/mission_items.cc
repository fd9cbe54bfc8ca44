#include "io/mission_items.h"

#include "core/error.h"

namespace vantage::io {
namespace {

MissionItem navItem(int command, const GeoWaypoint& g, int index, double altitude_m) {
  MissionItem item;
  item.command = command;
  item.frame = kMavFrameGlobalRelativeAlt;
  item.params = {0.0, 0.0, 0.0, std::nullopt, g.geo.latitude_deg, g.geo.longitude_deg, altitude_m};
  item.has_coordinate = true;
  item.waypoint_index = index;
  return item;
}

MissionItem doItem(int command, std::array<std::optional<double>, 7> params, int index) {
  MissionItem item;
  item.command = command;
  item.frame = kMavFrameMission;
  item.params = params;
  item.waypoint_index = index;
  return item;
}

}  // namespace

std::vector<MissionItem> missionItems(const mission::MissionPlan& plan, Firmware firmware) {
  if (plan.waypoints.empty()) throw InputError("mission plan: has no waypoints to export");
  const std::vector<GeoWaypoint> geo = geoWaypoints(plan);
  std::vector<MissionItem> items;
  bool ends_with_land = false;
  for (std::size_t i = 0; i < geo.size(); ++i) {
    const GeoWaypoint& g = geo[i];
    const int index = static_cast<int>(i);
    const mission::Waypoint& w = *g.source;
    ends_with_land = false;
    switch (w.kind) {
      case mission::WaypointKind::Takeoff:
        items.push_back(navItem(kMavCmdNavTakeoff, g, index, g.relative_altitude_m));
        break;
      case mission::WaypointKind::Land:
        items.push_back(navItem(kMavCmdNavLand, g, index, 0.0));
        ends_with_land = true;
        break;
      case mission::WaypointKind::Transit:
      case mission::WaypointKind::View: {
        const bool view = w.kind == mission::WaypointKind::View;
        if (firmware == Firmware::ArduPilot)
          items.push_back(doItem(kMavCmdConditionYaw, {g.heading_deg, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
                                 index));
        if (view)
          items.push_back(doItem(kMavCmdDoMountControl,
                                 {g.gimbal_pitch_deg, 0.0, 0.0, 0.0, 0.0, 0.0,
                                  static_cast<double>(kMavMountModeMavlinkTargeting)},
                                 index));
        MissionItem wp = navItem(kMavCmdNavWaypoint, g, index, g.relative_altitude_m);
        if (firmware == Firmware::Px4) wp.params[3] = g.heading_deg;
        items.push_back(wp);
        if (view && w.trigger_camera) {
          if (firmware == Firmware::Px4)
            items.push_back(doItem(kMavCmdImageStartCapture, {0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0},
                                   index));
          else
            items.push_back(doItem(kMavCmdDoDigicamControl, {0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0},
                                   index));
        }
        break;
      }
    }
  }
  if (!ends_with_land && plan.return_planned)  // no RTL where no return was planned: it holds there
    items.push_back(doItem(kMavCmdNavReturnToLaunch, {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0}, -1));
  return items;
}

}  // namespace vantage::io
