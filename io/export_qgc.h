#pragma once
// QGroundControl .plan (JSON): fileType "Plan", version 1, mission v2 with plannedHomePosition
// and SimpleItems (see mission_items.h for the item sequence), geoFence v2 with the flight-area
// polygon as an inclusion fence, rallyPoints v2. Heights: frame 3 / AltitudeMode 1 (relative to
// home); plannedHomePosition altitude AMSL.

#include <string>

#include "io/export_common.h"
#include "mission/mission_plan.h"

namespace vantage::io {

// The .plan text (4-space indented like QGC writes). InputError on an unexportable plan.
std::string qgcPlanText(const mission::MissionPlan& plan, Firmware firmware);
// Atomic write of qgcPlanText to `path`.
void writeQgcPlan(const mission::MissionPlan& plan, Firmware firmware, const std::string& path);

}  // namespace vantage::io
