#pragma once
// A planned mission on disk: DIR/plan.json (format "vantage-plan", version 1), so that
// `vantage export --plan DIR` can convert it later. Doubles are written round-trip exact.

#include <string>

#include "mission/mission_plan.h"

namespace vantage::io {

std::string planJsonText(const mission::MissionPlan& plan);
// InputError naming `origin` on malformed JSON, a missing or mistyped key, a wrong format/version.
mission::MissionPlan parsePlanJson(const std::string& text, const std::string& origin);

// Writes DIR/plan.json atomically (creates DIR). Returns the path written.
std::string savePlan(const mission::MissionPlan& plan, const std::string& dir);
// Reads DIR/plan.json, or the file itself when `dir_or_file` is a file.
mission::MissionPlan loadPlan(const std::string& dir_or_file);

}  // namespace vantage::io
