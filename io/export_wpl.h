#pragma once
// "QGC WPL 110" text (Mission Planner / ArduPilot / QGC): a header line, then one row per mission
// item with exactly 12 TAB-separated columns
//   index  current  frame  command  p1  p2  p3  p4  latitude  longitude  altitude  autocontinue
// Row 0 is the home point (current 1, frame 0 = absolute, altitude AMSL) as Mission Planner
// writes it; the items follow mission_items.h. Unused parameters are 0 (never NaN). Lines end
// with CRLF like Mission Planner's files (every loader checked accepts both).

#include <string>
#include <vector>

#include "io/export_common.h"
#include "mission/mission_plan.h"

namespace vantage::io {

std::string wplText(const mission::MissionPlan& plan, Firmware firmware);
void writeWpl(const mission::MissionPlan& plan, Firmware firmware, const std::string& path);

struct WplRow {
  int index = 0;
  int current = 0;
  int frame = 0;
  int command = 0;
  double params[4] = {0, 0, 0, 0};
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double altitude_m = 0.0;
  int autocontinue = 1;
};
// Reads a QGC WPL 110 file's rows (LF or CRLF). InputError naming `origin` when malformed.
std::vector<WplRow> parseWpl(const std::string& text, const std::string& origin);

}  // namespace vantage::io
