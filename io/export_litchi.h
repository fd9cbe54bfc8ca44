#pragma once
// Litchi Mission Hub CSV: the canonical 46-column header, one row per waypoint (take-off and
// view/transit waypoints; the Land waypoint is left out: Litchi ends a mission with its own
// finish action, e.g. RTH). latitude/longitude WGS84, altitude(m) relative to home
// (altitudemode 0), heading compass degrees [0, 360), curvesize 0 (stop at each waypoint),
// rotationdir 0, gimbalmode 2 (interpolate) with gimbalpitchangle negative down, actions
// "stay 1500 ms" + "take photo" at camera waypoints (as in the Mission Hub fixture), speed =
// cruise speed. At most 99 waypoints per file: longer missions are split into parts, each part
// starting at the waypoint where the previous one ended.

#include <string>
#include <vector>

#include "mission/mission_plan.h"

namespace vantage::io {

constexpr int kLitchiMaxWaypoints = 99;

// The header line (no line end).
const std::string& litchiHeader();
// The CSV text of every part (one element when the mission fits into 99 waypoints).
std::vector<std::string> litchiCsvParts(const mission::MissionPlan& plan);
// Writes mission_litchi.csv (= `path`), or when split `<stem>_1.csv`, `<stem>_2.csv`, ...;
// atomic per file. Returns the paths written.
std::vector<std::string> writeLitchi(const mission::MissionPlan& plan, const std::string& path);

}  // namespace vantage::io
