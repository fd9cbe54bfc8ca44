#pragma once
// Plans built around a map without flying it: `vantage plan`'s pre-flight survey and `vantage
// next`'s remaining mission. Their paths follow mission/routing.h and their timing is the
// mission timeline's (mission/timeline.h), as in the simulated exploration.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/voxel_grid.h"
#include "mission/config.h"
#include "mission/explorer.h"
#include "mission/mission_plan.h"

namespace vantage::mission {

// The pre-flight survey without a prior: candidates on the first hull over the all-unknown box,
// in altitude bands of about hull.offset_m, each band by azimuth around the box centre (starting
// at the home's azimuth, alternating direction), flown from take-off, stopped before the first
// view that would break the return-home guarantee, ending with return and landing. Its
// t_critical is the timeline's (Timeline::criticalTimeFromWaypoints). It samples mission.max_views
// candidate places (not candidates.count: the survey's views are its candidates). `end_reason`
// (if given) receives how many views it has and why not more. PlanningError when no view can be
// flown; ConfigError for a start under the box.
MissionPlan initialSurvey(const Config& config, const std::vector<Eigen::Vector2d>& polygon_m,
                          std::string* end_reason = nullptr);

// The remaining mission from `state`: a clear path to each of `views` in turn (each planned from
// the previous one; the sequence stops at the start or at the first view that cannot be reached
// or flown back from), then the planned return and the landing. PlanningError when no return
// can be planned from the last point.
MissionPlan remainingPlan(const Config& config, const std::vector<Eigen::Vector2d>& polygon_m,
                          const VoxelGrid& map, const VehicleState& state,
                          const std::vector<RankedCandidate>& views);

}  // namespace vantage::mission
