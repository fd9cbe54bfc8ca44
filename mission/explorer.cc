#include "mission/explorer.h"

#include <time.h>

#include <algorithm>
#include <optional>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <exception>
#include <future>
#include <mutex>
#include <system_error>
#include <thread>
#include <utility>

#include "core/check.h"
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
#include "mission/screening.h"
#include "mission/time_model.h"
#include "mission/timeline.h"

namespace vantage::mission {

namespace testing {
ScoreHook score_hook = nullptr;
void setScoreHook(ScoreHook hook) { score_hook = hook; }
}  // namespace testing

const char* statusName(MissionStatus status) {
  switch (status) {
    case MissionStatus::Explored: return "explored";
    case MissionStatus::ViewBudget: return "view_budget";
    case MissionStatus::ReturnedHome: return "returned_home";
    case MissionStatus::TimeLimit: return "time_limit";
    case MissionStatus::NoCandidates: return "no_candidates";
    case MissionStatus::NoReturn: return "no_return";
  }
  return "unknown";
}

const char* decisionStatusName(DecisionStatus status) {
  switch (status) {
    case DecisionStatus::Ok: return "ok";
    case DecisionStatus::NoReturn: return "no_return";
    case DecisionStatus::InsideStructure: return "inside_structure";
    case DecisionStatus::Explored: return "explored";
    case DecisionStatus::OutsideArea: return "outside_area";
    case DecisionStatus::OutOfTime: return "out_of_time";
    case DecisionStatus::NoView: return "no_view";
  }
  return "unknown";
}

const char* returnTriggerName(ReturnTrigger trigger) {
  switch (trigger) {
    case ReturnTrigger::None: return "none";
    case ReturnTrigger::HomeCandidate: return "home_candidate";
    case ReturnTrigger::Guarantee: return "guarantee";
  }
  return "unknown";
}

namespace {

double cpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double wallSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// One candidate viewpoint as scored in a decision.
struct Scored {
  Pose pose;
  bool is_home = false;
  bool valid = false;       // reachable and within the return guarantee
  std::string reason;       // why not valid
  bool no_path = false;     // no clear path from the vehicle
  bool no_return = false;   // no clear return home from it
  bool out_of_time = false; // dropped by the return guarantee
  geometry::Path path;      // from the current position to the candidate
  double path_length_m = 0, max_turn_rad = 0;
  double gain = 0;          // nats (or the baseline's units), unscaled
  CostBreakdown cost;
  double utility = -std::numeric_limits<double>::infinity();
  double return_time_s = 0; // from the candidate
  double distance_to_start_m = 0, altitude_m = 0;  // the time terms' lengths (0 for the start)
  int frames = 0;           // predicted frames of its path (MODEL 6)
  bool gain_exact = false;  // gain over every frame and ray (else the screen's estimate)
};

// `path` without its final vertical descent (the return's landing), if it ends with one.
geometry::Path withoutDescent(geometry::Path path) {
  auto& p = path.points_m;
  while (p.size() >= 2) {
    const Eigen::Vector3d leg = p.back() - p[p.size() - 2];
    if (leg.head<2>().norm() > 1e-9 || leg.z() >= 0) break;
    p.pop_back();
  }
  return path;
}

// Calls fn(point) every `spacing_m` along `path` (not at its start: the current position was
// seen already) and at its end.
template <class Fn>
void forEachPredictedPoint(const geometry::Path& path, double spacing_m, Fn&& fn) {
  const auto& p = path.points_m;
  if (p.empty()) return;
  double next_m = spacing_m;
  double travelled_m = 0;
  for (std::size_t i = 1; i < p.size(); ++i) {
    const Eigen::Vector3d leg = p[i] - p[i - 1];
    const double len = leg.norm();
    while (len > 0 && next_m < travelled_m + len - 1e-9) {
      fn(Eigen::Vector3d(p[i - 1] + leg * ((next_m - travelled_m) / len)));
      next_m += spacing_m;
    }
    travelled_m += len;
  }
  fn(p.back());
}

// Poses every `spacing_m` along `path` and at its end, yaw towards the axis, fixed pitch.
void predictedViews(const geometry::Path& path, double spacing_m, const Eigen::Vector2d& axis_xy,
                    double pitch_rad, std::vector<Pose>& out) {
  out.clear();
  forEachPredictedPoint(path, spacing_m, [&](const Eigen::Vector3d& x) {
    out.push_back(Pose{x, yawTowardsAxis(x, axis_xy), pitch_rad});
  });
}

// How many poses predictedViews gives.
int predictedViewCount(const geometry::Path& path, double spacing_m) {
  int n = 0;
  forEachPredictedPoint(path, spacing_m, [&](const Eigen::Vector3d&) { ++n; });
  return n;
}

// Voxels of the box near `path` (cube within clearance + half a voxel of a point sampled every
// half voxel) that are free now: a new frame that turns one of them non-free may block the path.
std::vector<std::int64_t> freeVoxelsNear(const VoxelGrid& grid, const geometry::Path& path, double clearance_m) {
  std::vector<std::int64_t> out;
  const double s = grid.voxelSize(), reach = clearance_m + 0.5 * s;
  const auto& p = path.points_m;
  auto visit = [&](const Eigen::Vector3d& x) {
    const Eigen::Vector3i lo = grid.keyOf(x - Eigen::Vector3d::Constant(reach));
    const Eigen::Vector3i hi = grid.keyOf(x + Eigen::Vector3d::Constant(reach));
    for (int z = std::max(0, lo.z()); z <= std::min(grid.nz() - 1, hi.z()); ++z)
      for (int y = std::max(0, lo.y()); y <= std::min(grid.ny() - 1, hi.y()); ++y)
        for (int xk = std::max(0, lo.x()); xk <= std::min(grid.nx() - 1, hi.x()); ++xk) {
          const std::int64_t i = grid.index(xk, y, z);
          if (grid.state(i) == VoxelState::Free) out.push_back(i);
        }
  };
  for (std::size_t i = 0; i < p.size(); ++i) {
    visit(p[i]);
    if (i + 1 == p.size()) break;
    const double len = (p[i + 1] - p[i]).norm();
    const int n = static_cast<int>(std::ceil(len / (0.5 * s)));
    for (int k = 1; k < n; ++k) visit(p[i] + (p[i + 1] - p[i]) * (static_cast<double>(k) / n));
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace

struct Explorer::Impl {
  Config config;
  SensorSource* sensor;  // null for replanning
  SurfaceTruth truth;
  std::vector<std::int64_t> enclosed;  // the voxels truth.all encloses (enclosedVoxels)
  int threads;
  VoxelGrid grid;
  MapUpdater updater;
  std::unique_ptr<GainModel> gain_model;
  std::mt19937_64 rng;
  geometry::HullCache hull_cache;           // used by one decision's wrap at a time
  std::vector<Eigen::Vector2d> geofence_m;  // empty: the planning rectangle
  Eigen::Vector2d axis_xy;
  double pitch_rad;
  Eigen::Vector3d home_m;  // the start on the ground

  // Vehicle state at the decision.
  Eigen::Vector3d position_m;
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  // of the last leg flown
  // The straight line from the previous view (or above the start) to the current one: the turn
  // the direction-change metric measures (docs/model.md 6, 20). Zero: none yet.
  Eigen::Vector3d leg_direction = Eigen::Vector3d::Zero();
  double t_s = 0;
  bool latched = false;  // T(t) = 1 from t_latched_s on (MODEL 6)
  double t_latched_s = std::numeric_limits<double>::infinity();
  MissionResult result;
  DepthFrame frame;

  Impl(const Config& c, SensorSource* s, SurfaceTruth truth_voxels, int n_threads,
       VoxelGrid map)
      : config((c.validate(), c)),
        sensor(s),
        truth(std::move(truth_voxels)),
        threads(n_threads > 0 ? n_threads : std::max(1u, std::thread::hardware_concurrency())),
        grid(std::move(map)),
        updater(c.map, c.camera),
        gain_model(makeGainModel(c.gain, c.camera, c.map)),
        rng(c.mission.seed) {
    axis_xy = c.mission.box.center().head<2>();
    pitch_rad = degToRad(c.camera.mount_pitch_deg);
    home_m = c.mission.start_m;
    position_m = home_m;
    if (!truth.all.empty()) enclosed = enclosedVoxels(grid, truth.all);
  }

  double clearance() const { return config.candidates.clearance_m; }
  std::unique_ptr<MapRouter> routesOnMap() const {
    return std::make_unique<MapRouter>(config, geofence_m, grid);
  }

  void integrateAt(const Pose& pose, double t) {
    if (sensor->frameAt(pose, t, frame)) updater.integrate(grid, frame);
  }

  // Flies `path` from the current position from time t0_s, integrating frames at the frame rate.
  // When a frame turns a voxel near the rest of the path non-free, the rest is checked on a
  // fresh clearance field; if it is blocked, `replan(from, routes)` gives a new path from where
  // the vehicle is (not reachable: the flight stops there). Returns the path actually flown.
  struct Flight {
    geometry::Path flown;
    bool completed = true;
    int replans = 0;
    std::string reason;  // why not completed
  };
  using Replan = std::function<geometry::PathResult(const Eigen::Vector3d&, const MapRouter&)>;
  Flight fly(geometry::Path path, double t0_s, const Replan& replan) {
    Flight f;
    f.flown.points_m = {position_m};
    double t = t0_s;
    while (path.points_m.size() >= 2) {
      std::vector<std::int64_t> watch = freeVoxelsNear(grid, path, clearance());
      const auto samples = samplePath(path, config.mission, config.camera.frame_rate_hz, t, axis_xy, pitch_rad);
      if (sensor) {  // the frames of this leg, for a source that can prepare them
        std::vector<Pose> poses;
        poses.reserve(samples.size());
        for (std::size_t k = 1; k < samples.size(); ++k) poses.push_back(samples[k].pose);
        sensor->expect(std::move(poses));
      }
      bool rerouted = false;
      for (std::size_t k = 1; k < samples.size(); ++k) {  // sample 0 is where we already are
        integrateAt(samples[k].pose, samples[k].t_s);
        result.trajectory.push_back(samples[k]);
        bool changed = false;
        for (std::int64_t i : watch) changed = changed || grid.state(i) != VoxelState::Free;
        if (!changed || k + 1 == samples.size()) continue;
        const double arc_m = samples[k].arc_m;
        const geometry::Path rest = geometry::pathSuffix(path, arc_m);
        auto routes = routesOnMap();
        if (routes->pathValid(rest)) {
          watch = freeVoxelsNear(grid, rest, clearance());
          continue;
        }
        // Blocked: stop here and plan the rest again on the map as it now is.
        const geometry::Path done = geometry::pathPrefix(path, arc_m);
        f.flown.points_m.insert(f.flown.points_m.end(), done.points_m.begin() + 1, done.points_m.end());
        t = samples[k].t_s;
        ++f.replans;
        const geometry::PathResult pr = replan(done.points_m.back(), *routes);
        if (!pr.reachable) {
          f.completed = false;
          f.reason = pr.reason;
          path.points_m.clear();
        } else {
          path = pr.path;
        }
        rerouted = true;
        break;
      }
      if (!rerouted) {
        f.flown.points_m.insert(f.flown.points_m.end(), path.points_m.begin() + 1, path.points_m.end());
        break;
      }
    }
    if (sensor) sensor->expect({});  // nothing left rendering ahead beside the next decision
    const Eigen::Vector3d d = f.flown.finalDirection();
    if (d.norm() > 0) direction = d;
    position_m = f.flown.points_m.back();
    return f;
  }

  // What one scoring thread keeps: its planner (made on first use), gain scratch and views.
  struct Worker {
    std::optional<geometry::PathPlanner> planner;
    GainScratch scratch;
    std::vector<Pose> views;
    double gain_cpu_s = 0;  // spent in gains
  };

  // Runs fn(worker, i) for every i of `items` on up to `threads` threads, handing the items out one
  // at a time in that order (the costliest first, so that no thread is left with a long one at the
  // end); an item's result must not depend on the thread or the order. An exception in a worker
  // (out of memory, a bug) stops the others and reaches the caller as it is, after every thread
  // has joined.
  template <class Fn>
  void forEach(const std::vector<int>& items, std::vector<Worker>& workers, const Fn& fn) {
    const int n = static_cast<int>(items.size());
    const int used = std::max(1, std::min(static_cast<int>(workers.size()), n));
    std::atomic<int> next{0};
    std::exception_ptr failure;
    std::mutex failure_mutex;
    auto run = [&](Worker& w) {
      try {
        for (int k = next.fetch_add(1); k < n; k = next.fetch_add(1)) fn(w, items[static_cast<std::size_t>(k)]);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = n;
      }
    };
    std::vector<std::thread> pool;
    try {
      for (int k = 1; k < used; ++k) pool.emplace_back(run, std::ref(workers[static_cast<std::size_t>(k)]));
    } catch (const std::system_error&) {  // no more threads: the ones started and this one work
    }
    run(workers[0]);
    for (auto& th : pool) th.join();
    if (failure) std::rethrow_exception(failure);
  }

  // The gain of candidate c's path on worker w: every predicted frame and ray (exact) or the
  // screen of GainOptions::evaluation (every screen_frame_stride-th frame spacing, the rays of
  // every screen_ray_stride-th row and column).
  double pathGain(Scored& c, Worker& w, bool screen) {
    const double cpu0 = threadCpuSeconds();
    const GainOptions& go = config.gain;
    predictedViews(c.path, (screen ? go.screen_frame_stride : 1) * go.frame_spacing_m, axis_xy, pitch_rad, w.views);
    const double gain = screen ? gain_model->screenGain(grid, w.views, w.scratch)
                               : gain_model->expectedGain(grid, w.views, w.scratch);
    w.gain_cpu_s += threadCpuSeconds() - cpu0;
    return gain;
  }

  // Path, return guarantee and cost of candidate c (c.valid when it passes them all).
  void planCandidate(Scored& c, Worker& w, const MapRouter& routes, const Router::Return& back,
                     bool time_cost_active, const WeightRamp& ramp) {
    if (!w.planner) w.planner.emplace(routes.newPlanner());
    const Router router(config, *w.planner, routes.field());
    geometry::PathResult pr;
    if (c.is_home) {
      pr.reachable = back.planned;
      pr.path = back.path;
    } else {
      pr = router.pathTo(position_m, c.pose.position_m);
    }
    if (!pr.reachable) {
      c.reason = pr.reason.empty() ? "no path" : pr.reason;
      c.no_path = true;
      return;
    }
    c.path = pr.path;
    // The start's d and theta are those of the return to above it (docs/model.md 24): the
    // descent that ends it ends every mission, whichever candidate wins, and no other
    // candidate's cost counts it.
    const geometry::Path descentless = c.is_home ? withoutDescent(c.path) : geometry::Path{};
    const geometry::Path& costed = c.is_home ? descentless : c.path;
    c.path_length_m = costed.lengthM();
    c.max_turn_rad = costed.maxDirectionChangeRad(direction);
    const Eigen::Vector3d to_candidate =
        (costed.points_m.empty() ? c.pose.position_m : costed.points_m.back()) - position_m;
    if (config.cost.turn_includes_view_legs && leg_direction.norm() > 0 && to_candidate.norm() > 1e-9)
      c.max_turn_rad = std::max(c.max_turn_rad, geometry::angleBetweenRad(leg_direction, to_candidate));
    if (!c.is_home) {
      const Router::Return r = router.returnFrom(c.pose.position_m);
      if (!r.planned) {  // MODEL 6: only a planned return counts
        c.reason = "no return home can be planned from it: " + r.reason;
        c.no_return = true;
        return;
      }
      c.return_time_s = r.time_s;
    }
    const double arrival = t_s + flightTimeS(costed, config.mission) +
                           (c.is_home ? 0.0 : config.mission.hover_per_view_s);
    if (!c.is_home && config.mission.return_guarantee &&
        arrival + c.return_time_s + config.mission.reserve_s > config.mission.time_limit_s) {
      c.reason = "home could not be reached in time from it";
      c.out_of_time = true;
      return;
    }
    c.frames = predictedViewCount(c.path, config.gain.frame_spacing_m);
    CostInputs in;
    in.path_length_m = c.path_length_m;
    in.max_turn_rad = c.max_turn_rad;
    const Eigen::Vector3d& p = c.pose.position_m;
    in.obstacle_below = !c.is_home && occupiedBelow(grid, p);
    in.distance_to_start_m = c.distance_to_start_m = c.is_home ? 0.0 : (p - home_m).norm();
    in.altitude_m = c.altitude_m = c.is_home ? 0.0 : p.z();
    in.t_s = t_s;
    in.ramp = ramp;
    in.time_cost_active = time_cost_active;
    c.cost = computeCost(config.cost, in);
    c.valid = true;
  }

  // Scores all candidates in parallel: path, return guarantee, cost, gain, utility (rank). With
  // gain.evaluation "exhaustive" every valid candidate's gain is exact; with "screened" (docs/
  // model.md 23) every valid candidate is screened, the screen_recheck best by screened utility
  // and the screen_recheck_gain largest screened gains are evaluated exactly, then those that
  // could still hold I_max (GainOptions::screen_imax_search), and only those can be chosen; the
  // others keep the screen's estimate scaled to the exact ones.
  void score(std::vector<Scored>& cands, const MapRouter& routes, const Router::Return& back,
             bool time_cost_active, const WeightRamp& ramp, bool screened, std::vector<Worker>& workers,
             DecisionTiming& timing) {
    const int n = static_cast<int>(cands.size());
    const double cpu0 = cpuSeconds();
    // The farthest candidates first: their paths, and so their gains, cost the most.
    std::vector<int> items(static_cast<std::size_t>(n));
    std::vector<double> reach_m(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      items[static_cast<std::size_t>(i)] = i;
      reach_m[static_cast<std::size_t>(i)] = (cands[static_cast<std::size_t>(i)].pose.position_m - position_m).norm();
    }
    std::stable_sort(items.begin(), items.end(), [&](int a, int b) { return reach_m[a] > reach_m[b]; });
    forEach(items, workers, [&](Worker& w, int i) {
      if (testing::score_hook) testing::score_hook(i);
      Scored& c = cands[static_cast<std::size_t>(i)];
      planCandidate(c, w, routes, back, time_cost_active, ramp);
      if (!c.valid) return;
      c.gain = pathGain(c, w, screened);
      c.gain_exact = !screened;
    });
    if (screened) {
      // The screen's own ranking picks the candidates to evaluate exactly.
      rank(cands);
      std::vector<int> order;
      for (int i = 0; i < n; ++i)
        if (cands[static_cast<std::size_t>(i)].valid) order.push_back(i);
      std::vector<char> pick(static_cast<std::size_t>(n), 0);
      auto takeBest = [&](int count, auto better) {
        std::stable_sort(order.begin(), order.end(), better);
        for (int k = 0; k < std::min<int>(count, static_cast<int>(order.size())); ++k)
          pick[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])] = 1;
      };
      // With a gain floor only the candidates above it can be chosen (while any is), so those
      // above half of it by the screen come first: the screen's share of a gain can err by a
      // third and more (an exact share of 0.54 screened at 0.38 in the floor's test).
      double floor = -1;
      if (gainFloorApplies()) {
        double screen_max = 0;
        for (const int i : order)
          screen_max = std::max(screen_max, cands[static_cast<std::size_t>(i)].gain);
        floor = 0.5 * config.gain.min_gain_share * screen_max;
      }
      takeBest(config.gain.screen_recheck, [&](int a, int b) {
        const bool below_a = belowGainFloor(cands[a], floor),
                   below_b = belowGainFloor(cands[b], floor);
        if (below_a != below_b) return below_b;
        return cands[a].utility > cands[b].utility;
      });
      takeBest(config.gain.screen_recheck_gain, [&](int a, int b) { return cands[a].gain > cands[b].gain; });
      std::vector<int> recheck;
      for (int i = 0; i < n; ++i)
        if (pick[static_cast<std::size_t>(i)]) recheck.push_back(i);
      std::stable_sort(recheck.begin(), recheck.end(), [&](int a, int b) { return cands[a].frames > cands[b].frames; });
      std::vector<double> screen_gain(static_cast<std::size_t>(n), 0.0);
      for (int i = 0; i < n; ++i) screen_gain[static_cast<std::size_t>(i)] = cands[static_cast<std::size_t>(i)].gain;
      auto recheckExactly = [&](const std::vector<int>& which) {
        forEach(which, workers, [&](Worker& w, int i) {
          Scored& c = cands[static_cast<std::size_t>(i)];
          c.gain = pathGain(c, w, false);
          c.gain_exact = true;
        });
      };
      recheckExactly(recheck);
      // I_max from an exact gain (docs/model.md 23): the screen's order among the largest gains
      // is the least sure, so every candidate that could still hold I_max, by the screen's
      // error seen on the re-checked contenders, is re-checked too (not with the paper's
      // balance, whose utilities do not depend on I_max).
      if (config.gain.screen_imax_search && !paperBalance()) {
        std::vector<double> exact(static_cast<std::size_t>(n), 0.0);
        std::vector<int> more = recheck;
        for (;;) {
          for (int i : more)
            exact[static_cast<std::size_t>(i)] = cands[static_cast<std::size_t>(i)].gain;
          more = imaxContenders(order, screen_gain, exact, pick, config.gain.screen_imax_margin);
          if (more.empty()) break;
          for (int i : more) pick[static_cast<std::size_t>(i)] = 1;
          recheckExactly(more);
          recheck.insert(recheck.end(), more.begin(), more.end());
        }
      }
      // The others' estimate: the screen times the ratio of exact to screened gains over the
      // re-checked candidates (for the ranking's display and the explored test only).
      double exact_sum = 0, screen_sum = 0;
      for (int i : recheck) {
        exact_sum += cands[static_cast<std::size_t>(i)].gain;
        screen_sum += screen_gain[static_cast<std::size_t>(i)];
      }
      const double ratio = screen_sum > 0 ? exact_sum / screen_sum : 1.0;
      for (int i = 0; i < n; ++i) {
        Scored& c = cands[static_cast<std::size_t>(i)];
        if (c.valid && !c.gain_exact) c.gain = ratio * screen_gain[static_cast<std::size_t>(i)];
      }
      timing.rechecked = static_cast<int>(recheck.size());
    }
    for (Worker& w : workers) {
      timing.gain_cpu_s += w.gain_cpu_s;
      w.gain_cpu_s = 0;
    }
    timing.paths_cpu_s = std::max(0.0, cpuSeconds() - cpu0 - timing.gain_cpu_s);
  }

  // The factor of the reported gain: gain.gain_scale with balance gain_scale (the I of U = s I -
  // cost), else 1 (nats; the baselines' own units).
  double gainScale() const { return paperBalance() ? config.gain.gain_scale : 1.0; }
  // The paper's form U = s I - cost (balance gain_scale, not a baseline): the one balance whose
  // utilities do not depend on I_max.
  bool paperBalance() const {
    return !gain_model->isBaseline() && config.gain.balance == "gain_scale";
  }

  // MissionOptions::stop_when_explored: the valid candidates other than the start whose gain per
  // metre of path reaches GainOptions::worth_fraction of a new-surface frame per frame spacing.
  int countWorthy(const std::vector<Scored>& cands) const {
    const double unit = newSurfaceFrameGain(config.gain, config.camera, config.map, config.hull.offset_m);
    const double per_m = config.gain.worth_fraction * unit / config.gain.frame_spacing_m;
    int worthy = 0;
    for (const auto& c : cands)
      worthy += c.valid && !c.is_home && c.gain >= per_m * std::max(c.path_length_m, config.gain.frame_spacing_m);
    return worthy;
  }

  static bool anyExact(const std::vector<Scored>& cands) {
    for (const auto& c : cands)
      if (c.valid && c.gain_exact) return true;
    return false;
  }

  // Utilities of the valid candidates: the baselines' normalised gain (MODEL 9), or Eq. (4) with
  // the balance of GainOptions::balance.
  void rank(std::vector<Scored>& cands) const {
    // The largest gain over the exact ones (the screen's estimates only while none is exact).
    const bool exact = anyExact(cands);
    if (gain_model->isBaseline()) {  // MODEL 9: gain normalised over the candidates, no cost
      double best_gain = 0;
      for (const auto& c : cands)
        if (c.valid && (c.gain_exact || !exact)) best_gain = std::max(best_gain, c.gain);
      for (auto& c : cands) {
        if (!c.valid) continue;
        c.cost = CostBreakdown{};
        c.utility = best_gain > 0 ? c.gain / best_gain : 0.0;
      }
      return;
    }
    if (config.gain.balance == "gain_scale") {
      for (auto& c : cands)
        if (c.valid) c.utility = utility(c.gain, config.gain.gain_scale, c.cost.total);
      return;
    }
    // per_decision (docs/model.md 20): every term in shares of this decision's own range, the
    // gain of the best candidate, the longest path, half a turn, so that neither the building's
    // size nor the gain's units set the balance. The time terms (docs/model.md 24): with
    // time_terms "shares" each is its share of the largest among the candidates (the obstacle
    // term is 0 or 1) times w(t) / w_max, all times the ramp's progress (0 at t_critical, 1 at
    // the latest landing), so that they grow from 0 with the elapsed time; with
    // "distance_units" in units of w_d times the longest path, from w_min on.
    double best_gain = 0, longest_m = config.gain.frame_spacing_m, farthest_m = 0, highest_m = 0;
    for (const auto& c : cands) {
      if (!c.valid) continue;
      if (c.gain_exact || !exact) best_gain = std::max(best_gain, c.gain);
      longest_m = std::max(longest_m, c.path_length_m);
      farthest_m = std::max(farthest_m, c.distance_to_start_m);
      highest_m = std::max(highest_m, c.altitude_m);
    }
    const CostOptions& co = config.cost;
    auto share = [](double term, double weight_max, double largest) {
      return weight_max > 0 && largest > 0 ? term / (weight_max * largest) : 0.0;
    };
    const double time_unit = co.distance_weight_per_m * longest_m;
    for (auto& c : cands) {
      if (!c.valid) continue;
      const double gain = best_gain > 0 ? c.gain / best_gain : 0.0;
      const CostBreakdown& k = c.cost;
      double time_terms = 0;
      if (co.time_terms == "shares")
        time_terms = k.ramp_progress * (share(k.obstacle_below, co.obstacle_below_weight_max, 1.0) +
                                        share(k.start_distance, co.start_distance_weight_max_per_m, farthest_m) +
                                        share(k.altitude, co.altitude_weight_max_per_m, highest_m));
      else if (time_unit > 0)
        time_terms = (k.obstacle_below + k.start_distance + k.altitude) / time_unit;
      c.utility =
          gain - c.path_length_m / longest_m - co.turn_share * c.max_turn_rad / kPi - time_terms;
    }
  }

  // One decision from the current state: hull, candidates, paths, scores (nothing is flown).
  struct Decide {
    DecisionStatus status = DecisionStatus::Ok;
    std::string message;
    std::unique_ptr<MapRouter> routes;
    Router::Return back;
    double t_critical = 0;
    bool time_cost_active = false;
    std::vector<Scored> cands;
    int sampled = 0, best = -1, reachable = 0, out_of_time = 0, no_path = 0, no_return = 0, frames = 0;
    DecisionTiming timing;
    int worthy = 0;        // valid candidates other than the start worth flying to (countWorthy)
    int others_valid = 0;  // valid candidates other than the start
    double best_gain = 0;
  };
  Decide decide() {
    const MissionOptions& mo = config.mission;
    Decide d;
    auto t0 = std::chrono::steady_clock::now();
    // The hull reads the map only: with more than one thread it is wrapped on a second one while
    // this one builds the clearance field and plans the return (which read the map only too).
    // The gain's free-space fields (read only too) are computed once, by whichever of the two
    // is done first, for the scoring threads to share. Declared before the hull's job, so that
    // they outlive it on every return.
    std::vector<Worker> workers(static_cast<std::size_t>(std::max(1, threads)));
    std::once_flag prepared;
    auto prepare = [&] {
      std::call_once(prepared, [&] { gain_model->prepare(grid, workers[0].scratch); });
    };
    struct Wrapped {
      const geometry::Hull* hull = nullptr;  // in hull_cache
      bool reused = false;
      double wall_s = 0;
    };
    auto wrap = [this, &prepare] {
      const auto start = std::chrono::steady_clock::now();
      Wrapped w{&hull_cache.build(grid, config.hull), hull_cache.lastReused(), 0.0};
      w.wall_s = wallSince(start);
      prepare();
      return w;
    };
    std::future<Wrapped> hull_job;
    if (threads > 1) {
      try {
        hull_job = std::async(std::launch::async, wrap);
      } catch (const std::system_error&) {  // no thread to be had: wrapped below on this one
      }
    }
    d.routes = routesOnMap();
    const Eigen::Vector3i key = grid.keyOf(position_m);
    if (grid.inside(key) && grid.state(grid.index(key.x(), key.y(), key.z())) == VoxelState::Occupied) {
      d.status = DecisionStatus::InsideStructure;
      d.message = "the vehicle's position " + formatValue(position_m) +
                  " lies in an occupied voxel of the map (inside a structure)";
      return d;
    }
    d.back = d.routes->returnFrom(position_m);
    if (!d.back.planned) {
      d.status = DecisionStatus::NoReturn;
      d.message = "no return home can be planned from the vehicle's position on the current map: " +
                  d.back.reason;
      return d;
    }
    // MODEL 6: T(t) = 1 once t >= t_critical = t_max - t_return - t_reserve - t_lead, latched.
    d.t_critical = criticalTime(mo.time_limit_s, d.back.time_s, mo.reserve_s, mo.leadS());
    if (mo.time_cost && !latched && t_s >= d.t_critical) {
      latched = true;
      t_latched_s = t_s;
    }
    if (latched) d.t_critical = std::min(d.t_critical, t_latched_s);  // the ramp starts there
    d.time_cost_active = mo.time_cost && latched;
    const WeightRamp ramp = weightRamp(config.cost, d.t_critical, mo.time_limit_s, mo.reserve_s);
    prepare();  // here, or already (or now) by the hull's thread
    for (std::size_t k = 1; k < workers.size(); ++k) workers[k].scratch.shareOctantFields(workers[0].scratch);
    d.timing.setup_s = wallSince(t0);
    try {
      const Wrapped wrapped = hull_job.valid() ? hull_job.get() : wrap();
      const geometry::Hull& hull = *wrapped.hull;
      d.timing.hull_s = wrapped.wall_s;
      d.timing.hull_reused = wrapped.reused;
      const auto samples = geometry::sampleCandidates(hull, d.routes->field(), d.routes->area(), mo.box,
                                                      config.candidates, config.camera, rng);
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
    // gain.evaluation checked: the same candidates scored exhaustively first, timed apart (the
    // shadow's time is not the decision's), then screened as the decision.
    std::vector<Scored> shadow;
    const bool screened = config.gain.evaluation != "exhaustive";
    if (config.gain.evaluation == "checked") {
      shadow = d.cands;
      DecisionTiming shadow_timing;
      const auto s0 = std::chrono::steady_clock::now();
      const double c0 = cpuSeconds();
      std::vector<Worker> shadow_workers(workers.size());
      score(shadow, *d.routes, d.back, d.time_cost_active, ramp, false, shadow_workers, shadow_timing);
      rank(shadow);
      d.timing.exhaustive_score_s = wallSince(s0);
      d.timing.exhaustive_cpu_s = cpuSeconds() - c0;
    }
    t0 = std::chrono::steady_clock::now();
    score(d.cands, *d.routes, d.back, d.time_cost_active, ramp, screened, workers, d.timing);
    d.timing.score_s = wallSince(t0);
    t0 = std::chrono::steady_clock::now();
    rank(d.cands);
    d.worthy = countWorthy(d.cands);
    for (int i = 0; i < static_cast<int>(d.cands.size()); ++i) {
      const Scored& c = d.cands[i];
      d.out_of_time += c.out_of_time ? 1 : 0;
      d.no_path += c.no_path ? 1 : 0;
      d.no_return += c.no_return ? 1 : 0;
      d.frames += c.frames;
      if (!c.valid) continue;
      ++d.reachable;
      d.others_valid += c.is_home ? 0 : 1;
    }
    d.best_gain = largestExactGain(d.cands);
    d.best = choose(d.cands);
    d.timing.rank_s = wallSince(t0);
    if (!shadow.empty()) {
      const int best = choose(shadow);
      d.timing.exhaustive_compared = best >= 0 && d.best >= 0;
      d.timing.exhaustive_same_choice = best == d.best;
      if (d.timing.exhaustive_compared)
        d.timing.exhaustive_utility_gap = shadow[best].utility - shadow[d.best].utility;
    }
    return d;
  }

  // The largest exact gain among the valid candidates (only an exact gain can be chosen,
  // GainOptions::evaluation); 0 when there is none.
  static double largestExactGain(const std::vector<Scored>& cands) {
    double largest = 0;
    for (const Scored& c : cands)
      if (c.valid && c.gain_exact) largest = std::max(largest, c.gain);
    return largest;
  }

  // The gain floor (GainOptions::min_gain_share, docs/model.md 32): the gain below which a
  // candidate other than the start is not chosen, the share of the largest exact gain, while any
  // such candidate reaches it; -1 when there is none (off, a baseline, or none reaches it).
  double gainFloor(const std::vector<Scored>& cands) const {
    if (!gainFloorApplies()) return -1;
    const double floor = config.gain.min_gain_share * largestExactGain(cands);
    for (const Scored& c : cands)
      if (c.valid && c.gain_exact && !c.is_home && c.gain >= floor) return floor;
    return -1;
  }
  bool gainFloorApplies() const {
    return config.gain.min_gain_share > 0 && !gain_model->isBaseline();
  }
  static bool belowGainFloor(const Scored& c, double floor) {
    return floor >= 0 && !c.is_home && c.gain < floor;
  }

  // The chosen candidate: the largest utility among the valid ones with an exact gain that are
  // not below the gain floor; -1 when none is valid.
  int choose(const std::vector<Scored>& cands) const {
    const double floor = gainFloor(cands);
    int best = -1;
    for (int i = 0; i < static_cast<int>(cands.size()); ++i) {
      const Scored& c = cands[static_cast<std::size_t>(i)];
      if (!c.valid || !c.gain_exact || belowGainFloor(c, floor)) continue;
      if (best < 0 || c.utility > cands[static_cast<std::size_t>(best)].utility) best = i;
    }
    return best;
  }

  // MissionOptions::stop_when_explored: candidates remain but none is worth flying to.
  bool exploredNow(const Decide& d) const {
    return config.mission.stop_when_explored && !gain_model->isBaseline() && d.others_valid > 0 && d.worthy == 0;
  }
  static std::string exploredMessage(const Decide& d) {
    return "explored: none of the " + std::to_string(d.others_valid) +
           " reachable candidates is worth flying to (gain per metre below gain.worth_fraction of a "
           "new-surface frame)";
  }

  MissionResult run(const std::function<void(const Progress&)>& progress) {
    if (!sensor) throw PlanningError("this explorer has no sensor: it can only plan the next view");
    const MissionOptions& mo = config.mission;
    result = MissionResult{};
    latched = false;
    t_latched_s = std::numeric_limits<double>::infinity();
    Timeline timeline(config, geofence_m);
    t_s = 0;
    position_m = home_m;
    direction = leg_direction = Eigen::Vector3d::Zero();
    result.trajectory.push_back({0.0, Pose{home_m, yawTowardsAxis(home_m, axis_xy), pitch_rad}});
    integrateAt(result.trajectory.back().pose, 0.0);

    auto straight = [](const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
      geometry::Path p;
      p.points_m = {from, to};
      return p;
    };
    bool has_takeoff_waypoint = false;
    if (mo.takeoff_altitude_m > 0) {  // an explicit climb before the first decision
      const Eigen::Vector3d top = home_m + Eigen::Vector3d(0, 0, mo.takeoff_altitude_m);
      fly(straight(home_m, top), 0.0, [](const Eigen::Vector3d&, const MapRouter&) {
        return geometry::PathResult{};  // the climb is above the start, outside the map's reach
      });
      timeline.takeoffTo(top);
      t_s = timeline.timeS();
      has_takeoff_waypoint = true;
    }

    MissionStatus status = MissionStatus::ViewBudget;
    std::string reason;
    bool landed_by_choice = false;
    bool no_return = false;
    geometry::Path final_return;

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
      const double wall = wallSince(wall0) - d.timing.exhaustive_score_s;  // without a check's shadow
      const double cpu = cpuSeconds() - cpu0 - d.timing.exhaustive_cpu_s;

      if (d.status != DecisionStatus::Ok) {
        status = MissionStatus::NoReturn;
        reason = d.message + "; the vehicle holds its position";
        no_return = true;
        break;
      }
      const int best = d.best;
      if (exploredNow(d)) {  // what is left is not worth the flight
        status = MissionStatus::Explored;
        reason = exploredMessage(d) + "; returned home and landed";
        break;
      }
      if (best < 0) {
        if (d.out_of_time > 0) {
          status = MissionStatus::ReturnedHome;
          result.return_trigger = ReturnTrigger::Guarantee;
          reason = "no candidate could still be flown to and back home within the time limit (" +
                   std::to_string(d.out_of_time) + " dropped by the return guarantee): returned home and landed";
        } else {
          status = MissionStatus::NoCandidates;
          reason = d.sampled == 0 ? "no candidate viewpoint could be sampled on the hull"
                                  : "no candidate is reachable by a clear path with a planned return home (" +
                                        std::to_string(d.no_path) + " without a path, " +
                                        std::to_string(d.no_return) + " without a return)";
        }
        break;
      }
      Scored& c = d.cands[best];
      if (c.is_home) {
        status = MissionStatus::ReturnedHome;
        result.return_trigger = d.others_valid > 0 ? ReturnTrigger::HomeCandidate : ReturnTrigger::Guarantee;
        reason = d.others_valid > 0
                     ? "after t_critical the start was the best candidate: returned home and landed"
                     : "after t_critical no candidate other than the start could still be flown to and back "
                       "within the time limit (" +
                           std::to_string(d.out_of_time) + " dropped by the return guarantee): returned home and landed";
        final_return = c.path;
        landed_by_choice = true;
        break;
      }
      if (!gain_model->isBaseline() && d.best_gain <= 0) {
        status = MissionStatus::Explored;
        reason = "no candidate is expected to gain any information";
        break;
      }
      if (!gain_model->isBaseline() && c.utility <= 0 && mo.stop_on_nonpositive_utility) {
        status = MissionStatus::NoCandidates;
        reason = "no candidate has a positive utility (gain below cost)";
        break;
      }

      // Fly to the chosen view; a leg blocked by what its frames reveal is planned again.
      const Eigen::Vector3d target = c.pose.position_m;
      const Flight f = fly(c.path, t_s, [&](const Eigen::Vector3d& from, const MapRouter& routes) {
        return routes.pathTo(from, target);
      });
      result.leg_replans += f.replans;
      const bool reached = f.completed && (position_m - target).norm() < 1e-6;
      const double view_return_s = c.return_time_s;
      const Timeline::TimeHome own = [&](const Eigen::Vector3d& p) { return d.routes->returnFrom(p).time_s; };
      timeline.fly(f.flown, reached ? Timeline::viaTheView(f.flown, view_return_s, mo, own) : Timeline::eachOwn(own),
                   reached, !has_takeoff_waypoint);
      has_takeoff_waypoint = true;
      t_s = timeline.timeS();
      if (!reached) continue;  // the view was not reached: decide again from here

      ViewRecord v;
      v.view = static_cast<int>(result.views.size()) + 1;
      v.pose = c.pose;
      v.mission_time_s = t_s;
      v.decision_wall_s = wall;
      v.decision_cpu_s = cpu;
      v.path_length_m = timeline.distanceM();
      v.leg_length_m = f.flown.lengthM();
      v.global_uncertainty = globalUncertainty(grid);
      v.explored_voxels = exploredVoxels(grid);
      const double nan = std::numeric_limits<double>::quiet_NaN();
      v.global_uncertainty_outside =
          truth.all.empty() ? nan : v.global_uncertainty - uncertaintyShare(grid, enclosed);
      v.surface_observed_frac = v.surface_good_frac = v.surface_observed_all_frac = nan;
      if (!truth.visible.empty()) {
        const SurfaceCoverage cov = surfaceCoverage(grid, truth.visible);
        v.surface_observed_frac = cov.observed_frac;
        v.surface_good_frac = cov.good_frac;
      }
      if (!truth.all.empty()) v.surface_observed_all_frac = surfaceCoverage(grid, truth.all).observed_frac;
      v.gain = c.gain * gainScale();
      v.cost = c.cost.total;
      v.utility = c.utility;
      v.t_critical_s = d.t_critical;
      v.return_time_s = view_return_s;
      v.margin_s = mo.time_limit_s - (t_s + view_return_s);
      v.time_cost_active = d.time_cost_active;
      v.candidates_sampled = d.sampled;
      v.candidates_reachable = d.reachable;
      v.predicted_frames = d.frames;
      v.timing = d.timing;
      for (const Scored& k : d.cands)
        if (k.valid) v.candidates.push_back({k.pose.position_m, k.gain * gainScale(), k.utility, k.is_home, k.gain_exact});
      v.direction_change_deg = std::numeric_limits<double>::quiet_NaN();
      result.views.push_back(v);
      const std::size_t nv = result.views.size();
      leg_direction = v.pose.position_m - (nv == 1 ? aboveHome(mo, v.pose.position_m) : result.views[nv - 2].pose.position_m);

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

    // Return home and land on a return planned on the map as it is now; the return is planned
    // again whenever its frames block the rest of it. Without a planned return nothing is flown.
    if (!no_return && !landed_by_choice) {
      const Router::Return back = routesOnMap()->returnFrom(position_m);
      if (back.planned) {
        final_return = back.path;
      } else {
        no_return = true;
        reason += "; then no return home could be planned from " + formatValue(position_m) + ": " + back.reason;
        status = MissionStatus::NoReturn;
      }
    }
    if (!no_return) {
      const Flight f = fly(final_return, t_s, [](const Eigen::Vector3d& from, const MapRouter& routes) {
        const Router::Return r = routes.returnFrom(from);
        geometry::PathResult pr;
        pr.reachable = r.planned;
        pr.path = r.path;
        pr.reason = r.reason;
        return pr;
      });
      result.leg_replans += f.replans;
      result.return_replans = f.replans;
      if (f.completed) {
        timeline.land(f.flown);
      } else {
        timeline.fly(f.flown,
                     Timeline::eachOwn([](const Eigen::Vector3d&) { return std::numeric_limits<double>::infinity(); }),
                     false, !has_takeoff_waypoint);
        status = MissionStatus::NoReturn;
        reason += "; on the way home new frames blocked the return and no other could be planned: " + f.reason;
      }
      t_s = timeline.timeS();
    }
    result.landed = !timeline.waypoints().empty() && timeline.waypoints().back().kind == WaypointKind::Land &&
                    (position_m - home_m).norm() <= mo.landing_tolerance_m;
    result.landing_time_s = result.landed ? t_s : std::numeric_limits<double>::quiet_NaN();
    result.status = status;
    result.reason = reason;
    if (status != MissionStatus::ReturnedHome) result.return_trigger = ReturnTrigger::None;
    result.mission_time_s = t_s;
    result.path_length_m = timeline.distanceM();
    result.t_critical_s = latched ? t_latched_s : mo.time_limit_s;
    result.plan = timeline.finish(result.t_critical_s, result.landed);
    return result;
  }
};

Explorer::Explorer(const Config& config, SensorSource& sensor, SurfaceTruth truth_voxels,
                   int threads)
    : impl_(std::make_unique<Impl>(config, &sensor, std::move(truth_voxels), threads,
                                   VoxelGrid((config.validate(), config.mission.box), config.map))) {}
Explorer::Explorer(const Config& config, VoxelGrid map, int threads)
    : impl_(std::make_unique<Impl>(config, nullptr, SurfaceTruth{}, threads, std::move(map))) {}
Explorer::~Explorer() = default;

MissionResult Explorer::run(const std::function<void(const Progress&)>& progress) {
  return impl_->run(progress);
}

const VoxelGrid& Explorer::map() const { return impl_->grid; }

void Explorer::setGeofence(std::vector<Eigen::Vector2d> polygon_m) { impl_->geofence_m = std::move(polygon_m); }

Decision Explorer::decideNext(const VehicleState& state) {
  Impl& m = *impl_;
  m.position_m = state.position_m;
  m.direction = state.direction_of_motion;
  m.leg_direction = state.direction_of_motion;
  m.t_s = state.elapsed_s;
  m.latched = state.time_cost_latched;
  m.t_latched_s = std::numeric_limits<double>::infinity();
  const auto wall0 = std::chrono::steady_clock::now();
  Decision out;
  // A state no decision can come from (a wrong pose, map or mission file) says so first.
  const Box bounds = planningBounds(m.config);
  FlightArea area;
  area.polygon_m = m.geofence_m;
  const Eigen::Vector3d& p = state.position_m;
  const bool in_bounds = p.x() >= bounds.min_m.x() && p.x() <= bounds.max_m.x() && p.y() >= bounds.min_m.y() &&
                         p.y() <= bounds.max_m.y() && p.z() <= bounds.max_m.z();  // (on the ground below 0: fine)
  if (!in_bounds) {
    out.status = DecisionStatus::OutsideArea;
    out.message = "the vehicle's position " + formatValue(state.position_m) + " lies outside the planning bounds " +
                  formatValue(bounds.min_m) + " .. " + formatValue(bounds.max_m) +
                  " (the box grown by the hull offset, the clearance and 4 voxels, and the start): "
                  "wrong state, map or mission file?";
    return out;
  }
  if (!area.containsXY(state.position_m.head<2>())) {
    out.status = DecisionStatus::OutsideArea;
    out.message = "the vehicle's position " + formatValue(state.position_m) + " lies outside the flight area polygon";
    return out;
  }
  Impl::Decide d = m.decide();
  out.status = d.status;
  out.message = d.message;
  out.sampled = d.sampled;
  out.t_critical_s = d.t_critical;
  out.return_time_s = d.back.time_s;
  out.return_path_m = d.back.path.points_m;
  out.time_cost_active = d.time_cost_active;
  out.dropped_no_path = d.no_path;
  out.dropped_no_return = d.no_return;
  out.dropped_out_of_time = d.out_of_time;
  out.timing = d.timing;
  const MissionOptions& mo = m.config.mission;
  if (out.status == DecisionStatus::Ok && mo.return_guarantee && state.elapsed_s + d.back.time_s > mo.time_limit_s) {
    out.status = DecisionStatus::OutOfTime;
    out.message = "elapsed_s " + formatValue(state.elapsed_s) + " s plus the return home " + formatValue(d.back.time_s) +
                  " s is past mission.time_limit_s " + formatValue(mo.time_limit_s) +
                  " s: fly home now (return_path_m)";
  } else if (out.status == DecisionStatus::Ok && m.exploredNow(d)) {
    out.status = DecisionStatus::Explored;
    out.message = Impl::exploredMessage(d) + "; fly home";
  } else if (out.status == DecisionStatus::Ok && d.best < 0) {
    out.status = DecisionStatus::NoView;
    out.message = d.sampled == 0 ? std::string("no candidate viewpoint could be sampled on the hull")
                                 : "none of the " + std::to_string(d.sampled) + " candidates is valid: " +
                                       std::to_string(d.no_path) + " without a clear path, " +
                                       std::to_string(d.no_return) + " without a planned return home, " +
                                       std::to_string(d.out_of_time) +
                                       " dropped by the return guarantee (home out of time)";
  }
  const double floor = m.gainFloor(d.cands);  // as choose() reads it
  for (const Scored& c : d.cands) {
    if (!c.valid) continue;
    RankedCandidate r;
    r.below_gain_floor = Impl::belowGainFloor(c, floor);
    r.pose = c.pose;
    r.is_home = c.is_home;
    r.path_m = c.path.points_m;
    r.path_length_m = c.path_length_m;
    r.max_turn_rad = c.max_turn_rad;
    r.gain = c.gain * m.gainScale();
    r.cost = c.cost;
    r.utility = c.utility;
    r.return_time_s = c.return_time_s;
    r.gain_exact = c.gain_exact;
    out.ranked.push_back(std::move(r));
  }
  // Exact gains first (only they can be chosen), then those above the gain floor, each part best
  // utility first: the first is the choice.
  std::stable_sort(out.ranked.begin(), out.ranked.end(),
                   [](const RankedCandidate& a, const RankedCandidate& b) {
                     if (a.gain_exact != b.gain_exact) return a.gain_exact;
                     if (a.below_gain_floor != b.below_gain_floor) return !a.below_gain_floor;
                     return a.utility > b.utility;
                   });
  if (out.status == DecisionStatus::OutOfTime) out.ranked.clear();  // home now: no view to fly to
  out.wall_s = wallSince(wall0) - d.timing.exhaustive_score_s;  // without a check's shadow
  return out;
}

}  // namespace vantage::mission
