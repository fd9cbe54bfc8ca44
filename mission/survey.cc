#include "mission/survey.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "core/camera.h"
#include "core/check.h"
#include "core/error.h"
#include "geometry/candidates.h"
#include "geometry/hull.h"
#include "mission/routing.h"
#include "mission/timeline.h"

namespace vantage::mission {

namespace {

Timeline::TimeHome timeHomeOn(const MapRouter& router) {
  return [&router](const Eigen::Vector3d& p) { return router.returnFrom(p).time_s; };
}

}  // namespace

MissionPlan initialSurvey(const Config& config, const std::vector<Eigen::Vector2d>& polygon_m) {
  const auto& mo = config.mission;
  const Eigen::Vector3d start_in_box(mo.start_m.x(), mo.start_m.y(),
                                     std::clamp(mo.start_m.z(), mo.box.min_m.z(), mo.box.max_m.z()));
  if (mo.box.contains(start_in_box))
    throw ConfigError("mission.start_m",
                      "mission.start_m = " + formatValue(mo.start_m) +
                          " lies under the box, which is all unknown before the flight: no take-off "
                          "is possible; put the start outside the box");
  const VoxelGrid grid(mo.box, config.map);  // all unknown
  const geometry::Hull hull = geometry::buildHull(grid, config.hull);
  const MapRouter router(config, polygon_m, grid);
  std::mt19937_64 rng(mo.seed);
  geometry::CandidateOptions opts = config.candidates;
  opts.count = std::min(opts.count, mo.max_views);
  std::vector<geometry::Candidate> cands =
      geometry::sampleCandidates(hull, router.field(), router.area(), mo.box, opts, config.camera, rng);
  if (cands.empty())
    throw PlanningError(
        "no candidate viewpoint on the first hull lies inside the flight area and "
        "altitude band: widen the flight area or the altitude band");

  // Altitude bands, then azimuth around the box centre from the home's azimuth, serpentine.
  const Eigen::Vector2d c = mo.box.center().head<2>();
  const double a0 = std::atan2(mo.start_m.y() - c.y(), mo.start_m.x() - c.x());
  const double band_m = std::max(config.hull.offset_m, config.map.voxel_size_m);
  double zmin = std::numeric_limits<double>::infinity();
  for (const auto& k : cands) zmin = std::min(zmin, k.pose.position_m.z());
  struct Key {
    int band;
    double azimuth;
    std::size_t index;
  };
  std::vector<Key> keys;
  for (std::size_t i = 0; i < cands.size(); ++i) {
    const Eigen::Vector3d& p = cands[i].pose.position_m;
    double a = std::atan2(p.y() - c.y(), p.x() - c.x()) - a0;
    a = std::fmod(std::fmod(a, 2.0 * kPi) + 2.0 * kPi, 2.0 * kPi);
    const int band = static_cast<int>(std::floor((p.z() - zmin) / band_m));
    keys.push_back({band, (band % 2 == 0) ? a : 2.0 * kPi - a, i});
  }
  std::sort(keys.begin(), keys.end(), [](const Key& x, const Key& y) {
    return x.band != y.band ? x.band < y.band
                            : (x.azimuth != y.azimuth ? x.azimuth < y.azimuth : x.index < y.index);
  });

  Timeline timeline(config, polygon_m);
  bool first = true;
  int views = 0;
  for (const Key& k : keys) {
    const Eigen::Vector3d target = cands[k.index].pose.position_m;
    const geometry::PathResult pr = router.pathTo(timeline.position(), target);
    if (!pr.reachable) continue;
    const Router::Return back = router.returnFrom(target);
    if (!back.planned) continue;  // MODEL 6: only a planned return counts
    const double arrive_s = timeline.timeS() + pr.path.lengthM() / mo.cruise_speed_mps + mo.hover_per_view_s;
    if (mo.return_guarantee && arrive_s + back.time_s + mo.reserve_s > mo.time_limit_s) break;
    timeline.fly(pr.path, timeHomeOn(router), true, first);  // the first leg starts with the take-off climb
    first = false;
    ++views;
  }
  if (views == 0)
    throw PlanningError(
        "no survey viewpoint can be reached and flown back from within the time limit "
        "(mission.time_limit_s = " +
        formatValue(mo.time_limit_s) + ")");
  const Router::Return back = router.returnFrom(timeline.position());
  if (!back.planned) throw PlanningError("no return home can be planned from the last survey view: " + back.reason);
  timeline.land(back.path);
  return timeline.finish(timeline.criticalTimeFromWaypoints());
}

MissionPlan remainingPlan(const Config& config, const std::vector<Eigen::Vector2d>& polygon_m,
                          const VoxelGrid& map, const VehicleState& state,
                          const std::vector<RankedCandidate>& views) {
  const MapRouter router(config, polygon_m, map);
  Timeline timeline(config, polygon_m);
  const Router::Return here = router.returnFrom(state.position_m);
  if (!here.planned)
    throw PlanningError("no return home can be planned from the vehicle's position: " + here.reason);
  timeline.startInFlight(state.position_m, state.elapsed_s, here.time_s);
  for (const auto& v : views) {
    if (v.is_home) break;
    // The first leg is the decision's own path; later ones are planned from the view before.
    geometry::PathResult pr;
    if ((timeline.position() - state.position_m).norm() < 1e-9 && !v.path_m.empty()) {
      pr.reachable = true;
      pr.path.points_m = v.path_m;
    } else {
      pr = router.pathTo(timeline.position(), v.pose.position_m);
    }
    if (!pr.reachable || !router.returnFrom(v.pose.position_m).planned) break;
    timeline.fly(pr.path, timeHomeOn(router), true);
  }
  const Router::Return back = router.returnFrom(timeline.position());
  if (!back.planned) throw PlanningError("no return home can be planned from " +
                                         formatValue(timeline.position()) + ": " + back.reason);
  timeline.land(back.path);
  return timeline.finish(timeline.criticalTimeFromWaypoints());
}

}  // namespace vantage::mission
