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
#include "mission/site.h"
#include "mission/timeline.h"
#include "mission/time_model.h"

namespace vantage::mission {

namespace {

Timeline::TimeHome timeHomeOn(const MapRouter& router) {
  return [&router](const Eigen::Vector3d& p) { return router.returnFrom(p).time_s; };
}

}  // namespace

MissionPlan initialSurvey(const Config& config, const std::vector<Eigen::Vector2d>& polygon_m,
                          std::string* end_reason) {
  const auto& mo = config.mission;
  checkStartOutsideBox(mo);
  const VoxelGrid grid(mo.box, config.map);  // all unknown
  const geometry::Hull hull = geometry::buildHull(grid, config.hull);
  const MapRouter router(config, polygon_m, grid);
  std::mt19937_64 rng(mo.seed);
  geometry::CandidateOptions opts = config.candidates;
  opts.count = mo.max_views;  // one candidate place per view wanted (not candidates.count)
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
  int views = 0, no_path = 0, no_return = 0;
  bool out_of_time = false;
  for (const Key& k : keys) {
    const Eigen::Vector3d target = cands[k.index].pose.position_m;
    const geometry::PathResult pr = router.pathTo(timeline.position(), target);
    if (!pr.reachable) {
      ++no_path;
      continue;
    }
    const Router::Return back = router.returnFrom(target);
    if (!back.planned) {  // MODEL 6: only a planned return counts
      ++no_return;
      continue;
    }
    const double arrive_s = timeline.timeS() + flightTimeS(pr.path, mo) + mo.hover_per_view_s;
    if (mo.return_guarantee && arrive_s + back.time_s + mo.reserve_s > mo.time_limit_s) {
      out_of_time = true;
      break;
    }
    // The first leg starts with the take-off climb.
    timeline.fly(pr.path, Timeline::viaTheView(pr.path, back.time_s, mo, timeHomeOn(router)), true, first);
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
  if (end_reason) {
    *end_reason = std::to_string(views) + " of mission.max_views " + std::to_string(mo.max_views) + " views on " +
                  std::to_string(cands.size()) + " candidate places of the first hull";
    if (out_of_time) *end_reason += "; stopped by the return guarantee (home within the time limit)";
    if (no_path + no_return > 0)
      *end_reason += "; skipped " + std::to_string(no_path) + " without a clear path, " +
                     std::to_string(no_return) + " without a planned return";
    if (static_cast<int>(cands.size()) < mo.max_views)
      *end_reason += "; fewer places than views: the flight area or the altitude band leaves no room for more";
  }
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
    const Router::Return view_back = router.returnFrom(v.pose.position_m);
    if (!pr.reachable || !view_back.planned) break;
    timeline.fly(pr.path, Timeline::viaTheView(pr.path, view_back.time_s, config.mission, timeHomeOn(router)), true);
  }
  const Router::Return back = router.returnFrom(timeline.position());
  if (!back.planned) throw PlanningError("no return home can be planned from " +
                                         formatValue(timeline.position()) + ": " + back.reason);
  timeline.land(back.path);
  return timeline.finish(timeline.criticalTimeFromWaypoints());
}

}  // namespace vantage::mission
