#include "io/export_qgc.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "io/mission_items.h"

namespace vantage::io {
namespace {

double millis(double seconds) { return std::round(seconds * 1000.0) / 1000.0; }

}  // namespace

std::string qgcPlanText(const mission::MissionPlan& plan, Firmware firmware) {
  using nlohmann::json;
  const std::vector<MissionItem> items = missionItems(plan, firmware);
  json jitems = json::array();
  int jump_id = 1;
  for (const MissionItem& item : items) {
    json j;
    j["type"] = "SimpleItem";
    j["autoContinue"] = true;
    j["command"] = item.command;
    j["doJumpId"] = jump_id++;
    j["frame"] = item.frame;
    json params = json::array();
    for (const auto& p : item.params) params.push_back(p ? json(*p) : json(nullptr));
    j["params"] = params;
    if (item.has_coordinate) {
      // As QGC saves an item that specifies an altitude (SimpleMissionItem::save).
      j["AMSLAltAboveTerrain"] = nullptr;
      j["Altitude"] = item.params[6].value_or(0.0);
      j["AltitudeMode"] = 1;  // relative to home
      // The predicted timing of the waypoint the item flies to; QGC and MAVSDK read the keys
      // they know and leave others (a plan saved again by QGC drops it).
      const mission::Waypoint& w = plan.waypoints[static_cast<std::size_t>(item.waypoint_index)];
      j["vantage"] = {{"waypoint", item.waypoint_index},
                      {"kind", waypointKindName(w.kind)},
                      {"eta_s", millis(w.eta_s)},
                      {"time_home_s", millis(w.time_home_s)},
                      {"margin_s", millis(w.margin_s)}};
    }
    jitems.push_back(j);
  }
  const GeodeticPoint home = planFrame(plan).home();
  json mission;
  mission["version"] = 2;
  mission["firmwareType"] = firmware == Firmware::Px4 ? 12 : 3;  // MAV_AUTOPILOT
  mission["vehicleType"] = 2;                                     // MAV_TYPE_QUADROTOR
  mission["cruiseSpeed"] = plan.cruise_speed_mps;
  mission["hoverSpeed"] = plan.cruise_speed_mps;
  mission["globalPlanAltitudeMode"] = 1;
  mission["plannedHomePosition"] = {home.latitude_deg, home.longitude_deg, home.altitude_amsl_m};
  mission["items"] = jitems;

  json polygons = json::array();
  const std::vector<GeodeticPoint> fence = geoFence(plan);
  if (fence.size() >= 3) {
    json ring = json::array();
    for (const GeodeticPoint& p : fence) ring.push_back({p.latitude_deg, p.longitude_deg});
    polygons.push_back({{"inclusion", true}, {"polygon", ring}, {"version", 1}});
  }
  json root;
  root["fileType"] = "Plan";
  root["version"] = 1;
  root["groundStation"] = "QGroundControl";
  root["mission"] = mission;
  root["geoFence"] = {{"circles", json::array()}, {"polygons", polygons}, {"version", 2}};
  root["rallyPoints"] = {{"points", json::array()}, {"version", 2}};
  return root.dump(4) + "\n";
}

void writeQgcPlan(const mission::MissionPlan& plan, Firmware firmware, const std::string& path) {
  writeFileAtomic(path, qgcPlanText(plan, firmware));
}

}  // namespace vantage::io
