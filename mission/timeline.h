#pragma once
// The mission timeline (MODEL 6), the one owner of mission time: every plan Vantage writes (the
// simulated exploration, `plan`'s survey, `next`'s remaining mission) is built by appending flown
// paths here. A waypoint's ETA is the distance flown at cruise speed plus the hover at each view
// before it; its time home is the planned return from it (the remaining return on the return leg);
// its margin is time_limit - (ETA + time home).

#include <functional>
#include <vector>

#include <Eigen/Core>

#include "geometry/path.h"
#include "mission/config.h"
#include "mission/mission_plan.h"

namespace vantage::mission {

class Timeline {
 public:
  // Starts on the ground at the start at t = 0. `geofence_m`: the exported flight area polygon
  // (fewer than 3 points: the planning rectangle, mission/routing.h).
  Timeline(const Config& config, const std::vector<Eigen::Vector2d>& geofence_m);

  // Moves the clock to a vehicle already in flight (`next`'s state): a transit waypoint at `p`.
  void startInFlight(const Eigen::Vector3d& p, double t_s, double time_home_s);

  // Seconds home from a point (a planned return; +infinity when none).
  using TimeHome = std::function<double(const Eigen::Vector3d&)>;
  // Seconds home from the i-th point p of a leg being flown (p = path.points_m[i], i >= 1).
  using LegTimeHome = std::function<double(std::size_t i, const Eigen::Vector3d& p)>;
  // Every point of a leg: its own return.
  static LegTimeHome eachOwn(TimeHome own);
  // The time home of the points of `path`, a leg that reaches its view (the last point, whose
  // return takes view_return_s): a point's own return (`own`), or flying on along the leg to the
  // view and home from there, whichever is shorter. Both are planned and clear; the second keeps
  // every point of the leg within the view's return guarantee, which its own return, level to
  // above home and then down, need not be (docs/model.md 26). Points are told apart by their
  // index on the leg, so a leg that passes a point twice gets each pass's own time; an index
  // beyond `path`: `own`.
  static LegTimeHome viaTheView(const geometry::Path& path, double view_return_s, const MissionOptions& o,
                                TimeHome own);
  // Appends `path` (first point = the current position): its interior points become transits
  // (the first one the take-off when `takeoff`), its end a view (camera trigger, then the hover)
  // when `view_at_end`, else a transit.
  void fly(const geometry::Path& path, const LegTimeHome& time_home, bool view_at_end, bool takeoff = false);
  // Appends an explicit vertical take-off to `p` (the climb from the start).
  void takeoffTo(const Eigen::Vector3d& p);
  // Appends the return leg (first point = the current position, last = home on the ground):
  // transits with the remaining return as their time home, then the landing.
  void land(const geometry::Path& return_path);

  // The first waypoint ETA at which t_critical = t_max - time home - t_reserve - t_lead
  // (core/cost.h) is reached; time_limit when none: the survey's t_critical.
  double criticalTimeFromWaypoints() const;
  // The plan with `t_critical_s` and each waypoint's after_critical flag; `return_planned` false
  // for a plan that ends in the air because no return could be planned.
  MissionPlan finish(double t_critical_s, bool return_planned = true);

  const Eigen::Vector3d& position() const { return position_; }
  double timeS() const { return t_s_; }
  double distanceM() const { return d_m_; }
  const std::vector<Waypoint>& waypoints() const { return plan_.waypoints; }

 private:
  void moveTo(const Eigen::Vector3d& p);  // the clock advances by the leg at cruise speed
  void add(WaypointKind kind, const Eigen::Vector3d& p, double time_home_s, bool trigger);

  const MissionOptions mission_;
  MissionPlan plan_;
  Eigen::Vector2d axis_xy_;
  double pitch_rad_;
  Eigen::Vector3d position_;
  double t_s_ = 0, d_m_ = 0;
};

}  // namespace vantage::mission
