#include "mission/routing.h"

#include <algorithm>
#include <limits>

#include "core/check.h"
#include "mission/time_model.h"

namespace vantage::mission {

Box planningBounds(const Config& c) {
  Box b;
  const double margin = c.hull.offset_m + c.candidates.clearance_m + 4.0 * c.map.voxel_size_m;  // 2 m at 0.5 m
  b.min_m = c.mission.box.min_m - Eigen::Vector3d(margin, margin, 0.0);
  b.min_m.z() = std::min(0.0, c.mission.box.min_m.z());
  b.max_m = c.mission.box.max_m + Eigen::Vector3d::Constant(margin);
  const Eigen::Vector2d start_xy = c.mission.start_m.head<2>();
  for (int a = 0; a < 2; ++a) {  // the start must be inside the planning bounds
    b.min_m[a] = std::min(b.min_m[a], start_xy[a] - margin);
    b.max_m[a] = std::max(b.max_m[a], start_xy[a] + margin);
  }
  return b;
}

Eigen::Vector3d aboveHome(const MissionOptions& mo, const Eigen::Vector3d& p) {
  return {mo.start_m.x(), mo.start_m.y(), std::clamp(p.z(), mo.min_altitude_m, mo.max_altitude_m)};
}

geometry::PathResult Router::pathTo(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const {
  const MissionOptions& mo = config_.mission;
  if (from.z() >= mo.min_altitude_m - 1e-9) return planner_.plan(from, to);
  const Eigen::Vector3d top(from.x(), from.y(), std::clamp(to.z(), mo.min_altitude_m, mo.max_altitude_m));
  geometry::PathResult r;
  if (!field_.segmentClear(from + Eigen::Vector3d(0, 0, 1e-3), top, config_.candidates.clearance_m,
                           planner_.checkStepM())) {
    r.reason = "the vertical climb from the current position is blocked";
    return r;
  }
  r = planner_.plan(top, to);
  if (r.reachable) r.path.points_m.insert(r.path.points_m.begin(), from);
  return r;
}

Router::Return Router::returnFrom(const Eigen::Vector3d& p) const {
  const MissionOptions& mo = config_.mission;
  Return r;
  r.time_s = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d top = aboveHome(mo, p);
  // The descent from above home to the ground, checked as the take-off climb is.
  if ((top - mo.start_m).norm() > 1e-6 &&
      !field_.segmentClear(mo.start_m + Eigen::Vector3d(0, 0, 1e-3), top, config_.candidates.clearance_m,
                           planner_.checkStepM())) {
    r.reason = "the descent to the start from " + formatValue(top) + " is blocked";
    return r;
  }
  if ((p - top).norm() < 1e-6) {
    r.path.points_m = {p};
  } else {
    geometry::PathResult pr = pathTo(p, top);
    if (!pr.reachable) {
      r.reason = "no clear path from " + formatValue(p) + " to above the start " + formatValue(top) +
                 (pr.reason.empty() ? "" : ": " + pr.reason);
      return r;
    }
    r.path = pr.path;
  }
  r.path.points_m.push_back(mo.start_m);  // the descent
  r.time_s = flightTimeS(r.path, mo);
  r.planned = true;
  return r;
}

geometry::PathPlanner MapRouter::newPlanner() const {
  return geometry::PathPlanner(*field_, area_, planningBounds(config_), config_.paths, config_.candidates.clearance_m,
                               config_.mission.seed);
}

bool MapRouter::pathValid(const geometry::Path& path) const {
  for (std::size_t j = 1; j < path.points_m.size(); ++j)
    if (!planner_->segmentValid(path.points_m[j - 1], path.points_m[j])) return false;
  return true;
}

MapRouter::MapRouter(const Config& config, const std::vector<Eigen::Vector2d>& polygon_m,
                     const VoxelGrid& map)
    : config_(config) {
  area_.polygon_m = polygon_m;
  area_.min_altitude_m = config.mission.min_altitude_m;
  area_.max_altitude_m = config.mission.max_altitude_m;
  field_ = std::make_unique<geometry::ClearanceField>(map);
  planner_ = std::make_unique<geometry::PathPlanner>(newPlanner());
}

}  // namespace vantage::mission
