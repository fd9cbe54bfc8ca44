#pragma once
// DIR/timeline.csv: one row per waypoint with its local and geodetic position and the predicted
// timing: index,kind,x_m,y_m,z_m,lat_deg,lon_deg,alt_amsl_m,heading_deg,gimbal_pitch_deg,
// eta_s,distance_m,time_home_s,margin_s,after_critical. x/y/z are the plan's local ENU metres
// (world frame of the mission), heading compass degrees [0, 360), gimbal pitch negative down,
// after_critical 0/1.

#include <string>

#include "mission/mission_plan.h"

namespace vantage::io {

const std::string& timelineHeader();
std::string timelineCsv(const mission::MissionPlan& plan);
void writeTimeline(const mission::MissionPlan& plan, const std::string& path);

}  // namespace vantage::io
