#pragma once
// DJI WPML route (KMZ): a ZIP (stored entries) holding wpmz/template.kml and wpmz/waylines.wpml,
// laid out like a DJI Pilot 2 export (namespace http://www.dji.com/wpmz/1.0.6). Heights relative
// to the start point (heightMode relativeToStartPoint), per-waypoint heading
// (smoothTransition, compass degrees in (-180, 180]), gimbal pitch per point (usePointSetting,
// negative down), a reachPoint action group "gimbalRotate + takePhoto" at camera waypoints,
// finishAction goHome (the Land waypoint is left out). Drone: Mavic 3E (droneEnumValue 77 / sub 0,
// payload 66): edit droneInfo/payloadInfo for another aircraft.

#include <string>

#include "mission/mission_plan.h"

namespace vantage::io {

std::string wpmlTemplateKml(const mission::MissionPlan& plan);
std::string wpmlWaylines(const mission::MissionPlan& plan);
// The KMZ bytes (ZIP with both files).
std::string wpmlKmz(const mission::MissionPlan& plan);
void writeWpmlKmz(const mission::MissionPlan& plan, const std::string& path);

}  // namespace vantage::io
