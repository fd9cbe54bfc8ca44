#include "mission/explorer.h"

#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <thread>

#include "core/cost.h"
#include "core/error.h"
#include "core/flight_area.h"
#include "core/gain_model.h"
#include "core/map_update.h"
#include "core/metrics.h"
#include "geometry/candidates.h"
#include "geometry/clearance.h"
#include "geometry/hull.h"
#include "geometry/path_planner.h"
#include "mission/routing.h"
#include "mission/time_model.h"

namespace vantage::mission {

const char* statusName(MissionStatus status) {
  switch (status) {
    case MissionStatus::Explored: return "explored";
    case MissionStatus::ViewBudget: return "view_budget";
    case MissionStatus::ReturnedHome: return "returned_home";
    case MissionStatus::TimeLimit: return "time_limit";
    case MissionStatus::NoCandidates: return "no_candidates";
  }
  return "unknown";
}

namespace {

double cpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// One candidate viewpoint as scored in a decision.
struct Scored {
  Pose pose;
  bool is_home = false;
  bool valid = false;       // reachable and within the return guarantee
  std::string reason;       // why not valid
  bool out_of_time = false; // dropped by the return guarantee
  geometry::Path path;      // from the current position to the candidate
  double path_length_m = 0, max_turn_rad = 0;
  double gain = 0;          // nats (or the baseline's units), unscaled
  CostBreakdown cost;
  double utility = -std::numeric_limits<double>::infinity();
  double return_time_s = 0; // from the candidate
  int frames = 0;           // predicted frames scored
};

// Poses every `spacing_m` along `path` and at its end, yaw towards the axis, fixed pitch.
void predictedViews(const geometry::Path& path, double spacing_m, const Eigen::Vector2d& axis_xy,
                    double pitch_rad, std::vector<Pose>& out) {
  out.clear();
  const auto& p = path.points_m;
  if (p.empty()) return;
  auto poseAt = [&](const Eigen::Vector3d& x) {
    Pose pose;
    pose.position_m = x;
    pose.yaw_rad = yawTowardsAxis(x, axis_xy);
    pose.pitch_rad = pitch_rad;
    return pose;
  };
  double next_m = spacing_m;  // the current position was seen already
  double travelled_m = 0;
  for (std::size_t i = 1; i < p.size(); ++i) {
    const Eigen::Vector3d leg = p[i] - p[i - 1];
    const double len = leg.norm();
    while (len > 0 && next_m < travelled_m + len - 1e-9) {
      out.push_back(poseAt(p[i - 1] + leg * ((next_m - travelled_m) / len)));
      next_m += spacing_m;
    }
    travelled_m += len;
  }
  out.push_back(poseAt(p.back()));
}

}  // namespace

struct Explorer::Impl {
  Config config;
  SensorSource* sensor;  // null for replanning
  std::vector<std::int64_t> truth;
  int threads;
  VoxelGrid grid;
  MapUpdater updater;
  std::unique_ptr<GainModel> gain_model;
  std::mt19937_64 rng;
  FlightArea area;
  std::vector<Eigen::Vector2d> geofence_m;  // empty: the planning rectangle
  Box planning_bounds;
  Eigen::Vector2d axis_xy;
  double pitch_rad;
  Eigen::Vector3d home_m;  // the start on the ground

  // Vehicle state.
  Eigen::Vector3d position_m;
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  // of the last leg flown
  double t_s = 0, distance_m = 0;
  double t_critical_first_s = std::numeric_limits<double>::infinity();
  MissionResult result;
  DepthFrame frame;

  Impl(const Config& c, SensorSource* s, std::vector<std::int64_t> truth_voxels, int n_threads,
       VoxelGrid map)
      : config((c.validate(), c)),
        sensor(s),
        truth(std::move(truth_voxels)),
        threads(n_threads > 0 ? n_threads : std::max(1u, std::thread::hardware_concurrency())),
        grid(std::move(map)),
        updater(c.map, c.camera),
        gain_model(makeGainModel(c.gain, c.camera, c.map)),
        rng(c.mission.seed) {
    area.min_altitude_m = c.mission.min_altitude_m;
    area.max_altitude_m = c.mission.max_altitude_m;
    planning_bounds = planningBounds(c);
    axis_xy = c.mission.box.center().head<2>();
    pitch_rad = degToRad(c.camera.mount_pitch_deg);
    home_m = c.mission.start_m;
    position_m = home_m;
  }

  double clearance() const { return config.candidates.clearance_m; }

  Router router(const geometry::PathPlanner& planner, const geometry::ClearanceField& field) const {
    return Router(config, planner, field);
  }

  void integrateAt(const Pose& pose, double t) {
    if (sensor->frameAt(pose, t, frame)) updater.integrate(grid, frame);
  }

  // Flies `path` from the current position, integrating frames at the frame rate.
  void fly(const geometry::Path& path) {
    if (path.points_m.size() < 2) return;
    const auto samples = samplePath(path, config.mission.cruise_speed_mps, config.camera.frame_rate_hz,
                                    t_s, axis_xy, pitch_rad);
    for (std::size_t k = 1; k < samples.size(); ++k) {  // sample 0 is where we already are
      integrateAt(samples[k].pose, samples[k].t_s);
      result.trajectory.push_back(samples[k]);
    }
    t_s += flightTimeS(path, config.mission);
    distance_m += path.lengthM();
    const Eigen::Vector3d d = path.finalDirection();
    if (d.norm() > 0) direction = d;
    position_m = path.points_m.back();
  }

  void addWaypoint(WaypointKind kind, const Eigen::Vector3d& p, double eta, double dist,
                   double time_home, bool trigger) {
    result.plan.waypoints.push_back(makeWaypoint(kind, p, axis_xy, pitch_rad, eta, dist, time_home,
                                                 config.mission.time_limit_s, trigger));
  }

  // Appends the waypoints of `path` (interior vertices as transits) flown from time t0.
  void addPathWaypoints(const geometry::Path& path, double t0, double d0,
                        const geometry::PathPlanner& planner, const geometry::ClearanceField& field) {
    double d = d0;
    for (std::size_t i = 1; i + 1 < path.points_m.size(); ++i) {
      d += (path.points_m[i] - path.points_m[i - 1]).norm();
      const double eta = t0 + (d - d0) / config.mission.cruise_speed_mps;
      addWaypoint(WaypointKind::Transit, path.points_m[i], eta, d,
                  router(planner, field).returnFrom(path.points_m[i]).time_s, false);
    }
  }

  // Scores all candidates in parallel: path, return guarantee, predicted gain, cost, utility.
  void score(std::vector<Scored>& cands, const geometry::ClearanceField& field, bool time_cost_active) {
    const int n = static_cast<int>(cands.size());
    const int workers = std::max(1, std::min(threads, n));
    std::atomic<int> next{0};
    auto work = [&] {
      geometry::PathPlanner planner(field, area, planning_bounds, config.paths, clearance(),
                                    config.mission.seed);
      GainScratch scratch;
      std::vector<Pose> views;
      // Candidates are handed out one at a time (their paths differ in length); a candidate's
      // score does not depend on the thread or on the order (the planner seeds each query itself).
      for (int i = next.fetch_add(1); i < n; i = next.fetch_add(1)) {
        Scored& c = cands[i];
        geometry::PathResult pr;
        if (c.is_home) {
          Router::Return back = router(planner, field).returnFrom(position_m);
          pr.reachable = true;
          pr.path = back.path;
        } else {
          pr = router(planner, field).pathTo(position_m, c.pose.position_m);
        }
        if (!pr.reachable) {
          c.reason = pr.reason.empty() ? "no path" : pr.reason;
          continue;
        }
        c.path = pr.path;
        c.path_length_m = c.path.lengthM();
        c.max_turn_rad = c.path.maxDirectionChangeRad(direction);
        c.return_time_s = c.is_home ? 0.0 : router(planner, field).returnFrom(c.pose.position_m).time_s;
        const double arrival = t_s + c.path_length_m / config.mission.cruise_speed_mps +
                               config.mission.hover_per_view_s;
        if (config.mission.return_guarantee &&
            arrival + c.return_time_s + config.mission.reserve_s > config.mission.time_limit_s) {
          c.reason = "home could not be reached in time from it";
          c.out_of_time = true;
          continue;
        }
        predictedViews(c.path, config.gain.frame_spacing_m, axis_xy, pitch_rad, views);
        c.frames = static_cast<int>(views.size());
        c.gain = gain_model->expectedGain(grid, views, scratch);
        CostInputs in;
        in.path_length_m = c.path_length_m;
        in.max_turn_rad = c.max_turn_rad;
        const Eigen::Vector3d& p = c.pose.position_m;
        in.obstacle_below = !c.is_home && occupiedBelow(grid, p);
        in.distance_to_start_m = c.is_home ? 0.0 : (p - home_m).norm();
        in.altitude_m = c.is_home ? 0.0 : p.z();
        in.t_s = t_s;
        in.t_max_s = config.mission.time_limit_s;
        in.time_cost_active = time_cost_active;
        c.cost = computeCost(config.cost, in);
        c.valid = true;
      }
    };
    std::vector<std::thread> pool;
    for (int w = 1; w < workers; ++w) pool.emplace_back(work);
    work();
    for (auto& th : pool) th.join();

    if (gain_model->isBaseline()) {  // MODEL 9: gain normalised over the candidates, no cost
      double best = 0;
      for (const auto& c : cands)
        if (c.valid) best = std::max(best, c.gain);
      for (auto& c : cands) {
        if (!c.valid) continue;
        c.cost = CostBreakdown{};
        c.utility = best > 0 ? c.gain / best : 0.0;
      }
    } else {
      for (auto& c : cands)
        if (c.valid) c.utility = utility(c.gain, config.gain.gain_scale, c.cost.total);
    }
  }

  // One decision from the current state: hull, candidates, paths, scores (nothing is flown).
  struct Decide {
    std::unique_ptr<geometry::ClearanceField> field;
    std::unique_ptr<geometry::PathPlanner> planner;
    Router::Return back;
    double t_critical = 0;
    bool time_cost_active = false;
    std::vector<Scored> cands;
    int sampled = 0, best = -1, reachable = 0, out_of_time = 0, frames = 0;
    double best_gain = 0;
  };
  Decide decide() {
    const MissionOptions& mo = config.mission;
    Decide d;
    d.field = std::make_unique<geometry::ClearanceField>(grid);
    d.planner = std::make_unique<geometry::PathPlanner>(*d.field, area, planning_bounds, config.paths,
                                                        clearance(), mo.seed);
    d.back = router(*d.planner, *d.field).returnFrom(position_m);
    d.t_critical = criticalTime(mo.time_limit_s, d.back.time_s, mo.reserve_s);
    d.time_cost_active = mo.time_cost && t_s >= d.t_critical;
    try {
      const geometry::Hull hull = geometry::buildHull(grid, config.hull);
      const auto samples =
          geometry::sampleCandidates(hull, *d.field, area, mo.box, config.candidates, config.camera, rng);
      d.sampled = static_cast<int>(samples.size());
      for (const auto& sample : samples) {
        Scored c;
        c.pose = sample.pose;
        d.cands.push_back(c);
      }
    } catch (const InputError&) {
      // No non-free voxel left: nothing to wrap, nothing left to explore.
    }
    if (d.time_cost_active) {  // after t_critical the start is a candidate (paper 3.8)
      Scored h;
      h.is_home = true;
      h.pose = Pose{home_m, yawTowardsAxis(home_m, axis_xy), pitch_rad};
      d.cands.push_back(h);
    }
    score(d.cands, *d.field, d.time_cost_active);
    for (int i = 0; i < static_cast<int>(d.cands.size()); ++i) {
      d.out_of_time += d.cands[i].out_of_time ? 1 : 0;
      d.frames += d.cands[i].frames;
      if (!d.cands[i].valid) continue;
      ++d.reachable;
      d.best_gain = std::max(d.best_gain, d.cands[i].gain);
      if (d.best < 0 || d.cands[i].utility > d.cands[d.best].utility) d.best = i;
    }
    return d;
  }

  void land(const geometry::Path& return_path, const geometry::PathPlanner& planner,
            const geometry::ClearanceField& field) {
    const double t0 = t_s, d0 = distance_m;
    addPathWaypoints(return_path, t0, d0, planner, field);
    fly(return_path);
    addWaypoint(WaypointKind::Land, position_m, t_s, distance_m, 0.0, false);
    result.landed = (position_m - home_m).norm() <= config.mission.landing_tolerance_m;
    result.landing_time_s = t_s;
  }

  MissionResult run(const std::function<void(const Progress&)>& progress) {
    if (!sensor) throw PlanningError("this explorer has no sensor: it can only plan the next view");
    const MissionOptions& mo = config.mission;
    result = MissionResult{};
    result.plan.home = config.home;
    result.plan.start_m = home_m;
    result.plan.time_limit_s = mo.time_limit_s;
    result.plan.cruise_speed_mps = mo.cruise_speed_mps;
    result.plan.max_altitude_m = mo.max_altitude_m;
    result.plan.geofence_m = geofence_m;
    if (geofence_m.size() < 3)
      result.plan.geofence_m = {planning_bounds.min_m.head<2>(),
                                {planning_bounds.max_m.x(), planning_bounds.min_m.y()},
                                planning_bounds.max_m.head<2>(),
                                {planning_bounds.min_m.x(), planning_bounds.max_m.y()}};
    result.trajectory.push_back({0.0, Pose{home_m, yawTowardsAxis(home_m, axis_xy), pitch_rad}});
    integrateAt(result.trajectory.back().pose, 0.0);

    bool has_takeoff_waypoint = false;
    if (mo.takeoff_altitude_m > 0) {  // an explicit climb before the first decision
      geometry::Path climb{{home_m, home_m + Eigen::Vector3d(0, 0, mo.takeoff_altitude_m)}};
      fly(climb);
      addWaypoint(WaypointKind::Takeoff, position_m, t_s, distance_m, t_s, false);
      has_takeoff_waypoint = true;
    }

    MissionStatus status = MissionStatus::ViewBudget;
    std::string reason;
    bool landed_by_choice = false;
    geometry::Path final_return;
    std::unique_ptr<geometry::ClearanceField> last_field;

    while (true) {
      if (static_cast<int>(result.views.size()) >= mo.max_views) {
        status = MissionStatus::ViewBudget;
        reason = "the viewpoint budget of " + std::to_string(mo.max_views) + " views was reached";
        break;
      }
      if (t_s >= mo.time_limit_s) {
        status = MissionStatus::TimeLimit;
        reason = "the time limit was reached";
        break;
      }
      const auto wall0 = std::chrono::steady_clock::now();
      const double cpu0 = cpuSeconds();

      Decide d = decide();
      auto& field = d.field;
      geometry::PathPlanner& planner = *d.planner;
      const double t_critical = d.t_critical;
      const bool time_cost_active = d.time_cost_active;
      if (time_cost_active) t_critical_first_s = std::min(t_critical_first_s, t_s);
      std::vector<Scored>& cands = d.cands;
      const int sampled = d.sampled, best = d.best, reachable = d.reachable, out_of_time = d.out_of_time,
                frames = d.frames;
      const double best_gain = d.best_gain;
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      const double cpu = cpuSeconds() - cpu0;

      if (best < 0) {
        status = mo.return_guarantee && sampled > 0 ? MissionStatus::ReturnedHome
                                                    : MissionStatus::NoCandidates;
        reason = sampled == 0 ? "no candidate viewpoint could be sampled on the hull"
                 : status == MissionStatus::ReturnedHome
                     ? "no candidate left from which home can be reached in time"
                     : "no candidate is reachable";
        last_field = std::move(field);
        break;
      }
      Scored& c = cands[best];
      if (!gain_model->isBaseline() && best_gain <= 0) {
        status = MissionStatus::Explored;
        reason = "no candidate is expected to gain any information";
        last_field = std::move(field);
        break;
      }
      if (!gain_model->isBaseline() && c.utility <= 0 && !c.is_home &&
          (mo.stop_on_nonpositive_utility || time_cost_active)) {
        // Time is what ends the mission when T(t) is on or the guarantee dropped candidates.
        const bool time_bound = time_cost_active || out_of_time > 0;
        status = time_bound ? MissionStatus::ReturnedHome : MissionStatus::NoCandidates;
        reason = time_bound ? "time is running out and no candidate in reach was worth its cost: "
                              "returned home and landed"
                            : "no candidate has a positive utility (gain below cost)";
        last_field = std::move(field);
        break;
      }
      if (c.is_home) {
        status = MissionStatus::ReturnedHome;
        reason = "after t_critical the start was the best candidate: returned home and landed";
        final_return = c.path;
        last_field = std::move(field);
        landed_by_choice = true;
        break;
      }

      // Fly to the chosen view.
      const double t0 = t_s, d0 = distance_m;
      if (!has_takeoff_waypoint) {  // the vertical climb of the first leg
        addWaypoint(WaypointKind::Takeoff, c.path.points_m.size() > 1 ? c.path.points_m[1] : position_m,
                    t0, d0, 0.0, false);
        Waypoint& w = result.plan.waypoints.back();
        w.distance_m = d0 + (w.position_m - position_m).norm();
        w.eta_s = t0 + (w.distance_m - d0) / mo.cruise_speed_mps;
        w.time_home_s = w.eta_s - t0;
        w.margin_s = mo.time_limit_s - (w.eta_s + w.time_home_s);
        has_takeoff_waypoint = true;
        geometry::Path rest;
        rest.points_m.assign(c.path.points_m.begin() + 1, c.path.points_m.end());
        addPathWaypoints(rest, w.eta_s, w.distance_m, planner, *field);
      } else {
        addPathWaypoints(c.path, t0, d0, planner, *field);
      }
      fly(c.path);
      t_s += mo.hover_per_view_s;
      addWaypoint(WaypointKind::View, position_m, t_s, distance_m, c.return_time_s, true);
      result.plan.waypoints.back().after_critical = time_cost_active;

      ViewRecord v;
      v.view = static_cast<int>(result.views.size()) + 1;
      v.pose = c.pose;
      v.mission_time_s = t_s;
      v.decision_wall_s = wall;
      v.decision_cpu_s = cpu;
      v.path_length_m = distance_m;
      v.leg_length_m = c.path_length_m;
      v.global_uncertainty = globalUncertainty(grid);
      v.explored_voxels = exploredVoxels(grid);
      if (truth.empty()) {
        v.surface_observed_frac = v.surface_good_frac = std::numeric_limits<double>::quiet_NaN();
      } else {
        const SurfaceCoverage cov = surfaceCoverage(grid, truth);
        v.surface_observed_frac = cov.observed_frac;
        v.surface_good_frac = cov.good_frac;
      }
      v.gain = c.gain * (gain_model->isBaseline() ? 1.0 : config.gain.gain_scale);
      v.cost = c.cost.total;
      v.utility = c.utility;
      v.t_critical_s = t_critical;
      v.return_time_s = c.return_time_s;
      v.margin_s = mo.time_limit_s - (t_s + c.return_time_s);
      v.time_cost_active = time_cost_active;
      v.candidates_sampled = sampled;
      v.candidates_reachable = reachable;
      v.predicted_frames = frames;
      v.direction_change_deg = std::numeric_limits<double>::quiet_NaN();
      result.views.push_back(v);
      last_field = std::move(field);

      if (progress) {
        Progress p;
        p.view = v.view;
        p.max_views = mo.max_views;
        p.global_uncertainty = v.global_uncertainty;
        p.decision_wall_s = wall;
        p.mission_time_s = t_s;
        p.time_limit_s = mo.time_limit_s;
        progress(p);
      }
      if ((position_m - home_m).norm() <= mo.landing_tolerance_m) {
        status = MissionStatus::ReturnedHome;
        reason = "the vehicle is back at the start";
        break;
      }
    }

    // Direction change at each view: between the straight legs in and out (0 = straight on).
    for (std::size_t i = 0; i + 1 < result.views.size(); ++i) {
      const Eigen::Vector3d prev = i == 0 ? aboveHome(config.mission, result.views[0].pose.position_m)
                                          : result.views[i - 1].pose.position_m;
      const Eigen::Vector3d& here = result.views[i].pose.position_m;
      const Eigen::Vector3d& next = result.views[i + 1].pose.position_m;
      result.views[i].direction_change_deg = radToDeg(geometry::angleBetweenRad(here - prev, next - here));
    }

    // Return home and land (the plan always ends on the ground at the start).
    if (!last_field) last_field = std::make_unique<geometry::ClearanceField>(grid);
    geometry::PathPlanner planner(*last_field, area, planning_bounds, config.paths, clearance(), mo.seed);
    if (!landed_by_choice) final_return = router(planner, *last_field).returnFrom(position_m).path;
    land(final_return, planner, *last_field);

    result.status = status;
    result.reason = reason;
    result.mission_time_s = t_s;
    result.path_length_m = distance_m;
    result.t_critical_s = std::isfinite(t_critical_first_s) ? t_critical_first_s : mo.time_limit_s;
    result.plan.t_critical_s = result.t_critical_s;
    for (auto& w : result.plan.waypoints) w.after_critical = w.eta_s >= result.t_critical_s;
    return result;
  }
};

Explorer::Explorer(const Config& config, SensorSource& sensor, std::vector<std::int64_t> truth_voxels,
                   int threads)
    : impl_(std::make_unique<Impl>(config, &sensor, std::move(truth_voxels), threads,
                                   VoxelGrid((config.validate(), config.mission.box), config.map))) {}
Explorer::Explorer(const Config& config, VoxelGrid map, int threads)
    : impl_(std::make_unique<Impl>(config, nullptr, std::vector<std::int64_t>{}, threads, std::move(map))) {}
Explorer::~Explorer() = default;

MissionResult Explorer::run(const std::function<void(const Progress&)>& progress) {
  return impl_->run(progress);
}

const VoxelGrid& Explorer::map() const { return impl_->grid; }

void Explorer::setGeofence(std::vector<Eigen::Vector2d> polygon_m) {
  impl_->geofence_m = polygon_m;
  impl_->area.polygon_m = std::move(polygon_m);
}

Decision Explorer::decideNext(const VehicleState& state) {
  Impl& m = *impl_;
  m.position_m = state.position_m;
  m.direction = state.direction_of_motion;
  m.t_s = state.elapsed_s;
  const auto wall0 = std::chrono::steady_clock::now();
  Impl::Decide d = m.decide();
  Decision out;
  out.sampled = d.sampled;
  out.t_critical_s = d.t_critical;
  out.return_time_s = d.back.time_s;
  out.time_cost_active = d.time_cost_active;
  for (const Scored& c : d.cands) {
    if (!c.valid) continue;
    RankedCandidate r;
    r.pose = c.pose;
    r.is_home = c.is_home;
    r.path_m = c.path.points_m;
    r.path_length_m = c.path_length_m;
    r.max_turn_rad = c.max_turn_rad;
    r.gain = c.gain * (m.gain_model->isBaseline() ? 1.0 : m.config.gain.gain_scale);
    r.cost = c.cost;
    r.utility = c.utility;
    r.return_time_s = c.return_time_s;
    out.ranked.push_back(std::move(r));
  }
  std::stable_sort(out.ranked.begin(), out.ranked.end(),
                   [](const RankedCandidate& a, const RankedCandidate& b) { return a.utility > b.utility; });
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return out;
}

}  // namespace vantage::mission
