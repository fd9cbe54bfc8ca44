#pragma once
// The path rules every plan follows, whether the Explorer flies it or a plan is built around it
// (`vantage plan`'s survey, `vantage next`'s remaining mission): the planning bounds, the vertical
// climb from the ground, and the return to above home followed by the descent.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/box.h"
#include "core/flight_area.h"
#include "core/voxel_grid.h"
#include "geometry/clearance.h"
#include "geometry/path.h"
#include "geometry/path_planner.h"
#include "mission/config.h"

namespace vantage::mission {

// The box grown by hull offset + clearance + 2 m horizontally and above (down to the ground),
// grown further to include the start with the same margin.
Box planningBounds(const Config& config);

// The point above home (the start) at the altitude of `p`, clamped to the flight band.
Eigen::Vector3d aboveHome(const MissionOptions& mission, const Eigen::Vector3d& p);

// Path queries against one clearance field with one planner; holds references only, so it is
// cheap to make per decision or per thread.
class Router {
 public:
  Router(const Config& config, const geometry::PathPlanner& planner, const geometry::ClearanceField& field)
      : config_(config), planner_(planner), field_(field) {}

  // A clear path from `from` to `to`. From below the flight floor (on the ground) the vehicle
  // first climbs vertically to the target's height, and that climb must be clear.
  geometry::PathResult pathTo(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const;

  // The return home (MODEL 6, hard guarantee): a clear path to above home, then the vertical
  // descent, which must be clear too. Nothing stands in for a path that was not found.
  struct Return {
    bool planned = false;  // false: no clear return exists from p on this map (path empty)
    geometry::Path path;   // to above home, then home (the descent)
    double time_s = 0;     // at cruise speed, descent included; +infinity when not planned
    std::string reason;    // why not planned
  };
  Return returnFrom(const Eigen::Vector3d& p) const;

 private:
  const Config& config_;
  const geometry::PathPlanner& planner_;
  const geometry::ClearanceField& field_;
};

// A Router with its own clearance field and planner over one map (the flight area's polygon and
// the configuration's altitude band): for plans built around a map without flying them.
class MapRouter {
 public:
  MapRouter(const Config& config, const std::vector<Eigen::Vector2d>& polygon_m, const VoxelGrid& map);

  geometry::PathResult pathTo(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const {
    return router().pathTo(from, to);
  }
  Router::Return returnFrom(const Eigen::Vector3d& p) const { return router().returnFrom(p); }
  Router router() const { return Router(config_, *planner_, *field_); }
  // A planner of its own on the same field, area and bounds (one per scoring thread).
  geometry::PathPlanner newPlanner() const;
  // Every segment of `path` keeps the clearance and stays in the flight area on this map.
  bool pathValid(const geometry::Path& path) const;

  const geometry::ClearanceField& field() const { return *field_; }
  const FlightArea& area() const { return area_; }

 private:
  Config config_;
  FlightArea area_;
  std::unique_ptr<geometry::ClearanceField> field_;
  std::unique_ptr<geometry::PathPlanner> planner_;
};

}  // namespace vantage::mission
