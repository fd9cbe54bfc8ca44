#pragma once
// The exploration mission (MODEL.md sections 6, 8, 10): vertical take-off, then for each
// decision rebuild the hull, sample candidates, plan their paths, score them in parallel, fly
// to argmax U while integrating the frames, and record. Ends on the view budget, after choosing
// the start (a candidate once T(t) is latched), when the return guarantee leaves nothing else,
// when nothing is left to gain, when no candidate is worth flying to, or at the time limit; the
// vehicle then flies the planned return home and lands. Every flown or exported segment is a
// path checked against the clearance on the map of its time; a leg whose rest is blocked by what
// new frames reveal is replanned in flight.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/cost.h"
#include "core/voxel_grid.h"
#include "mission/config.h"
#include "mission/mission_plan.h"
#include "mission/sampling.h"
#include "mission/sensor_source.h"

namespace vantage::mission {

enum class MissionStatus { Explored, ViewBudget, ReturnedHome, TimeLimit, NoCandidates, NoReturn };
// "explored", "view_budget", "returned_home", "time_limit", "no_candidates", "no_return" (no clear
// return home could be planned from where the vehicle is: it hovers there, nothing more is flown).
const char* statusName(MissionStatus status);

// What sent the vehicle home: the utility chose the start after t_critical (`home_candidate`),
// no other candidate could still be flown to and back within the time limit (`guarantee`), or
// the mission ended otherwise (`none`).
enum class ReturnTrigger { None, HomeCandidate, Guarantee };
const char* returnTriggerName(ReturnTrigger trigger);

// One chosen viewpoint: a row of metrics.csv.
// Where a decision's time went (wall seconds of each stage; the parallel stage's path and gain
// work as CPU seconds summed over the scoring threads).
struct DecisionTiming {
  double setup_s = 0;       // clearance field and planner, the return from the vehicle, the free-space fields
  double hull_s = 0;        // the alpha wrap (on a second thread beside the setup when there is one)
  bool hull_reused =
      false;  // the last decision's hull: its boundary points were the same (geometry::HullCache)
  double score_s = 0;       // the parallel scoring of every candidate (wall)
  double paths_cpu_s = 0;   // of which planning paths and returns (CPU over the threads)
  double gain_cpu_s = 0;    // of which the predicted frames' gains (CPU over the threads)
  double rank_s = 0;        // utilities and the choice
  int rechecked = 0;        // gain.evaluation screened: candidates whose gain was then made exact
  // gain.evaluation checked: the same candidates' exhaustive scoring (wall, not part of
  // this decision's time), whether it chose the same candidate, and by how much the screened
  // choice's exhaustive utility falls short of the exhaustive best (0 when the same).
  double exhaustive_score_s = 0, exhaustive_cpu_s = 0;
  bool exhaustive_compared = false, exhaustive_same_choice = false;
  double exhaustive_utility_gap = 0;
};

// A valid candidate of a decision, as the report shows it.
struct CandidateSummary {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  double gain = 0, utility = 0;  // as in RankedCandidate
  bool is_home = false;
  bool gain_exact = true;        // as in RankedCandidate
};

struct ViewRecord {
  int view = 0;                      // 1-based
  Pose pose;
  double mission_time_s = 0;         // on arrival
  double decision_wall_s = 0;        // time to choose this view
  double decision_cpu_s = 0;
  double path_length_m = 0;          // total distance flown on arrival
  double leg_length_m = 0;           // length of the path to this view
  double global_uncertainty = 0;     // Eq. (19), after the flight to this view
  // Eq. (19) without the share of the voxels SurfaceTruth::all encloses (enclosedVoxels: the
  // building's inside): what is left outside the building, over the same N. NaN without a ground
  // truth.
  double global_uncertainty_outside = 0;
  std::int64_t explored_voxels = 0;
  // Shares of the visible ground-truth surface (SurfaceTruth::visible) that the map holds occupied,
  // and occupied with sigma_v <= 0.1 m; of every surface voxel (SurfaceTruth::all). NaN without
  // a ground truth.
  double surface_observed_frac = 0;
  double surface_good_frac = 0;
  double surface_observed_all_frac = 0;
  double direction_change_deg = 0;   // between the legs in and out (0 = straight on)
  double gain = 0, cost = 0, utility = 0;
  double t_critical_s = 0;
  double return_time_s = 0;          // predicted time home from this view
  double margin_s = 0;               // time_limit - (mission_time + return_time)
  bool time_cost_active = false;
  int candidates_sampled = 0;        // candidates on the hull
  int candidates_reachable = 0;      // with a path and within the return guarantee
  int predicted_frames = 0;          // frames whose gain was computed, over all candidates
  DecisionTiming timing;             // of the decision that chose this view
  std::vector<CandidateSummary> candidates;  // the valid candidates of that decision
};

// The ground truth of the coverage metrics (simulation; empty otherwise).
struct SurfaceTruth {
  std::vector<std::int64_t> visible;  // surface voxels some pose of the flight envelope can see
  std::vector<std::int64_t> all;      // every voxel the mesh passes through, ground excluded
};

struct MissionResult {
  MissionStatus status = MissionStatus::ViewBudget;
  std::string reason;                 // one sentence for the operator
  std::vector<ViewRecord> views;
  std::vector<TimedPose> trajectory;  // every flown frame, take-off to landing
  MissionPlan plan;                   // take-off, views, return, landing with predicted timing
  double mission_time_s = 0;          // until landing
  double path_length_m = 0;           // until landing
  bool landed = false;
  double landing_time_s = 0;
  double t_critical_s = 0;            // first time T(t) became 1 (time_limit when never)
  ReturnTrigger return_trigger = ReturnTrigger::None;
  int leg_replans = 0;                // legs replanned in flight (new frames blocked their rest)
  int return_replans = 0;             // of which on the final return
};

struct Progress {
  int view = 0, max_views = 0;
  double global_uncertainty = 0;
  double decision_wall_s = 0;
  double mission_time_s = 0, time_limit_s = 0;
};

// Where the vehicle is when a decision is asked for (in-flight replanning).
struct VehicleState {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction_of_motion = Eigen::Vector3d::Zero();  // zero: none (hovering)
  double elapsed_s = 0;  // mission time so far
  bool time_cost_latched = false;  // T(t) already engaged (a previous decision's time_cost_active)
};

// Whether a decision could be made from the state.
enum class DecisionStatus {
  Ok,
  NoReturn,         // no clear return home can be planned from the vehicle's position
  InsideStructure,  // the vehicle's position lies in an occupied voxel of the map
  Explored,         // no candidate is worth its motion (MissionOptions::stop_when_explored): go home
  // In flight only (decideNext; a simulated exploration never reaches them):
  OutsideArea,      // the position lies outside the planning bounds or the flight area polygon
  OutOfTime,        // elapsed time plus the return home exceeds the time limit: fly home now
  NoView,           // every candidate was dropped (no path, no return, or out of time)
};
// "ok", "no_return", "inside_structure", "explored", "outside_area", "out_of_time", "no_view":
// the decision's "status" in JSON replies.
const char* decisionStatusName(DecisionStatus status);

// One scored candidate of a decision, with its utility breakdown.
struct RankedCandidate {
  Pose pose;
  bool is_home = false;                  // the start (a candidate after t_critical)
  std::vector<Eigen::Vector3d> path_m;   // from the vehicle to the candidate
  double path_length_m = 0, max_turn_rad = 0;
  double gain = 0;                       // nats (balance gain_scale: times gain.gain_scale; baselines: raw)
  CostBreakdown cost;
  double utility = 0;
  double return_time_s = 0;              // from the candidate
  // The gain over every predicted frame and ray; false: the estimate of gain.evaluation's screen
  // (a candidate that could not win), and so its utility too.
  bool gain_exact = true;
  // Below gain.min_gain_share of the decision's largest gain while another candidate is above it:
  // not chosen (docs/model.md 32).
  bool below_gain_floor = false;
};

struct Decision {
  DecisionStatus status = DecisionStatus::Ok;
  std::string message;                   // why the status is not Ok, for the operator
  std::vector<RankedCandidate> ranked;   // the valid candidates, best utility first (Ok and Explored only)
  int sampled = 0;                       // candidates on the hull
  double t_critical_s = 0, return_time_s = 0;  // from the vehicle's position now
  std::vector<Eigen::Vector3d> return_path_m;  // the planned return from the vehicle (empty: none)
  bool time_cost_active = false;
  int dropped_no_path = 0, dropped_no_return = 0, dropped_out_of_time = 0;
  double wall_s = 0;
  DecisionTiming timing;
};

class Explorer {
 public:
  // For replanning: a map as it stands and no sensor (run() then throws PlanningError).
  Explorer(const Config& config, VoxelGrid map, int threads = 0);
  // `truth`: the ground-truth surface for the coverage metrics (may be empty).
  // `threads`: scoring threads (0 = all cores). ConfigError on an invalid configuration.
  Explorer(const Config& config, SensorSource& sensor, SurfaceTruth truth = {}, int threads = 0);
  ~Explorer();

  // Runs the whole mission. `progress` (optional) is called after every viewpoint.
  MissionResult run(const std::function<void(const Progress&)>& progress = {});

  const VoxelGrid& map() const;

  // Restricts candidates and paths to a horizontal polygon (local ENU metres, the geofence); the
  // exported plan carries it. Call before run() or decideNext().
  void setGeofence(std::vector<Eigen::Vector2d> polygon_m);

  // One decision from `state` on the current map, nothing flown: the candidates ranked by
  // utility. Deterministic for the configuration's seed. A state outside planningBounds() or the
  // geofence is OutsideArea (nothing scored); with the return guarantee, elapsed time plus the
  // return beyond the time limit is OutOfTime (the return path given, no candidate); no valid
  // candidate is NoView.
  Decision decideNext(const VehicleState& state);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

namespace testing {
// Called by the scoring threads before each candidate (its index); tests throw from it to check
// that a worker's exception reaches the caller of decideNext. nullptr (the default) for none.
using ScoreHook = void (*)(int candidate);
extern ScoreHook score_hook;
void setScoreHook(ScoreHook hook);
}  // namespace testing

}  // namespace vantage::mission
