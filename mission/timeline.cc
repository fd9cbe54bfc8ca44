#include "mission/timeline.h"

#include <algorithm>

#include "core/camera.h"
#include "core/cost.h"
#include "mission/routing.h"
#include "mission/time_model.h"

namespace vantage::mission {

Timeline::Timeline(const Config& config, const std::vector<Eigen::Vector2d>& geofence_m)
    : mission_(config.mission),
      axis_xy_(config.mission.box.center().head<2>()),
      pitch_rad_(degToRad(config.camera.mount_pitch_deg)),
      position_(config.mission.start_m) {
  plan_.home = config.home;
  plan_.start_m = config.mission.start_m;
  plan_.time_limit_s = config.mission.time_limit_s;
  plan_.cruise_speed_mps = config.mission.cruise_speed_mps;
  plan_.climb_speed_mps = config.mission.climb_speed_mps;
  plan_.descent_speed_mps = config.mission.descent_speed_mps;
  plan_.max_altitude_m = config.mission.max_altitude_m;
  plan_.camera_axis_xy_m = axis_xy_;
  plan_.leg_frame_rate_hz = config.camera.record_legs ? config.camera.frame_rate_hz : 0.0;
  if (geofence_m.size() >= 3) {
    plan_.geofence_m = geofence_m;
  } else {
    const Box b = planningBounds(config);
    plan_.geofence_m = {b.min_m.head<2>(),
                        {b.max_m.x(), b.min_m.y()},
                        b.max_m.head<2>(),
                        {b.min_m.x(), b.max_m.y()}};
  }
}

void Timeline::add(WaypointKind kind, const Eigen::Vector3d& p, double time_home_s, bool trigger) {
  plan_.waypoints.push_back(
      makeWaypoint(kind, p, axis_xy_, pitch_rad_, t_s_, d_m_, time_home_s, mission_.time_limit_s, trigger));
}

void Timeline::startInFlight(const Eigen::Vector3d& p, double t_s, double time_home_s) {
  position_ = p;
  t_s_ = t_s;
  d_m_ = 0;
  add(WaypointKind::Transit, p, time_home_s, false);
}

void Timeline::moveTo(const Eigen::Vector3d& p) {
  const double leg_m = (p - position_).norm();
  d_m_ += leg_m;
  t_s_ += mission_.legTimeS(position_, p);
  position_ = p;
}

void Timeline::fly(const geometry::Path& path, const LegTimeHome& time_home, bool view_at_end, bool takeoff) {
  const auto& pts = path.points_m;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    moveTo(pts[i]);
    const bool last = i + 1 == pts.size();
    WaypointKind kind = WaypointKind::Transit;
    if (takeoff && i == 1 && !last) kind = WaypointKind::Takeoff;
    if (last && view_at_end) {
      kind = WaypointKind::View;
      t_s_ += mission_.hover_per_view_s;
    }
    add(kind, pts[i], time_home(i, pts[i]), last && view_at_end);
  }
}

Timeline::LegTimeHome Timeline::eachOwn(TimeHome own) {
  return [own = std::move(own)](std::size_t, const Eigen::Vector3d& p) { return own(p); };
}

Timeline::LegTimeHome Timeline::viaTheView(const geometry::Path& path, double view_return_s, const MissionOptions& o,
                                           TimeHome own) {
  const std::vector<Eigen::Vector3d>& pts = path.points_m;
  std::vector<double> on_s(pts.size(), 0.0);  // on_s[i]: from pts[i] to the view, then home
  if (!pts.empty()) on_s.back() = view_return_s;
  for (std::size_t i = pts.size(); i-- > 1;) on_s[i - 1] = on_s[i] + o.legTimeS(pts[i - 1], pts[i]);
  return [on_s, own = std::move(own)](std::size_t i, const Eigen::Vector3d& p) {
    if (i >= on_s.size()) return own(p);
    return i + 1 == on_s.size() ? on_s[i] : std::min(own(p), on_s[i]);
  };
}

void Timeline::takeoffTo(const Eigen::Vector3d& p) {
  moveTo(p);
  add(WaypointKind::Takeoff, p, mission_.legTimeS(p, mission_.start_m), false);
}

void Timeline::land(const geometry::Path& return_path) {
  const auto& pts = return_path.points_m;
  double rest_s = flightTimeS(return_path, mission_);  // the remaining return from the current point
  for (std::size_t i = 1; i < pts.size(); ++i) {
    rest_s -= mission_.legTimeS(pts[i - 1], pts[i]);
    moveTo(pts[i]);
    const bool last = i + 1 == pts.size();
    add(last ? WaypointKind::Land : WaypointKind::Transit, pts[i], last ? 0.0 : std::max(0.0, rest_s), false);
  }
}

double Timeline::criticalTimeFromWaypoints() const {
  for (const auto& w : plan_.waypoints)
    if (w.eta_s >= criticalTime(mission_.time_limit_s, w.time_home_s, mission_.reserve_s, mission_.leadS()))
      return std::min(w.eta_s, mission_.time_limit_s);
  return mission_.time_limit_s;
}

MissionPlan Timeline::finish(double t_critical_s, bool return_planned) {
  plan_.t_critical_s = t_critical_s;
  plan_.return_planned = return_planned;
  for (auto& w : plan_.waypoints) w.after_critical = w.eta_s >= t_critical_s;
  return plan_;
}

}  // namespace vantage::mission
