#pragma once
// What plan, integrate, next and session share: the mission file with its flight area checks,
// maps on disk, frame files, the vehicle state and the JSON of a decision.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/box.h"
#include "core/frame.h"
#include "core/voxel_grid.h"
#include "cli/session_protocol.h"
#include "io/export_common.h"
#include "io/report_html.h"
#include "mission/config.h"
#include "mission/explorer.h"
#include "mission/mission_plan.h"

namespace vantage::cli {

struct MissionSetup {
  mission::Config config;
  std::vector<Eigen::Vector2d> polygon_m;  // flight area, world frame (x, y); empty = none
  bool box_given = false;                  // the mission file sets the box
};

// Defaults, then `path` ("" = none), then the structure's box: the file's, else `prior_box`
// when given (and then, when the file sets no start, the default start south of it), else, with
// a flight area polygon (area.polygon_file or area.polygon_latlon, converted to the world frame),
// mission::structureBoxFromArea. Validated, then the operator checks: ConfigError for a
// self-intersecting polygon, a box below ground (box_max_m z <= 0), a time limit shorter than
// take-off and landing (the climb to and descent from min_altitude_m + reserve_s), a home (start)
// outside the flight area, and with `survey` (plan without a prior, config --check) a start under
// the box; each names the file and line of the key when the file sets it. `geo_use` ("for plan")
// names a command whose output is geo-referenced: then the file must give home: (io::requireHome;
// no file: ConfigError), else ("") the example home may stand in. A flight area needs home:
// always. An inline polygon's errors are ConfigErrors (exit 2), a polygon file's InputErrors.
MissionSetup loadMission(const std::string& path, const std::optional<Box>& prior_box = {},
                         const std::string& geo_use = "", bool survey = false);
// The same with the prior's box from `prior`, called once the file is read (before any default
// box or start): it sees the file's home and start (start_given: the file set mission.start_m)
// and may fix the start itself, setting start_given (a georeferenced prior starts at home).
using PriorBox = std::function<std::optional<Box>(mission::Config& config, bool& start_given)>;
MissionSetup loadMission(const std::string& path, const PriorBox& prior,
                         const std::string& geo_use = "", bool survey = false);

// The operator checks of loadMission on an already resolved setup (ConfigError).
void checkMission(const MissionSetup& setup);

// True when the map stem's .vmap or .ot exists, or its previous checkpoint <stem>.prev.vmap (then
// loading fails with a message naming it rather than a new map replacing it).
bool mapExists(const std::string& map_path);

// The map at `map_path` when it exists (loadMap: InputError for a truncated or foreign file),
// else a new empty map over the mission box when `mission_file` was given (`created` set),
// else ConfigError (--mission needed).
VoxelGrid openMap(const std::string& map_path, const MissionSetup& setup, bool have_mission,
                  bool& created);

// A sensor frame read from disk: a depth frame (x.png with x.json beside it, or the .json) or a
// PLY point cloud with "comment origin x y z".
struct FrameInput {
  std::string file;
  bool is_cloud = false;
  DepthFrame depth;
  PointCloudFrame cloud;
  Eigen::Vector3d origin_m() const;
  double max_range_m() const;
};
FrameInput readFrameInput(const std::string& path);
// A depth frame from its JSON and (when not empty) the PNG given beside it, which must have the
// JSON's size (InputError naming the PNG otherwise).
FrameInput readDepthInput(const std::string& json_path, const std::string& png_path);
// InputError naming the file when the sensor origin is more than max range from the box.
void checkFrameNearBox(const FrameInput& frame, const Box& box);

// The configuration `setup` adapted to `map` (box and map options are the map's).
mission::Config configForMap(const MissionSetup& setup, const VoxelGrid& map);

// Decides from `state` and returns the JSON reply of `vantage next` (top `count` views, the
// candidates outside the flight area polygon dropped). `chosen` receives those views;
// `threads`: scoring threads (0 = all cores); `valid` (for the report) every valid candidate
// inside the flight area.
nlohmann::json decideJson(const mission::Config& config,
                          const std::vector<Eigen::Vector2d>& polygon_m, const VoxelGrid& map,
                          const mission::VehicleState& state, int count,
                          std::vector<mission::RankedCandidate>* chosen = nullptr, int threads = 0,
                          std::vector<mission::CandidateSummary>* valid = nullptr);

// The geofence written with a plan: the polygon, else the planning rectangle around the box.
std::vector<Eigen::Vector2d> geofenceFor(const mission::Config& config,
                                         const std::vector<Eigen::Vector2d>& polygon_m);

// What report.html of a plan folder draws beside the plan: the map planned on (none: the page
// says so) and the candidates of the decisions that chose the views (candidates.csv; none for an
// initial survey).
struct PlanReport {
  const VoxelGrid* map = nullptr;
  std::string map_name;
  std::vector<io::DecisionCandidates> candidates;
};

// plan.json, every export format, run.yaml, candidates.csv (when there are candidates) and
// report.html into `dir` (created), as one set.
io::ReportWritten writePlanOutputs(const mission::MissionPlan& plan, const mission::Config& config,
                                   const std::string& dir,
                                   io::Firmware firmware = io::Firmware::Px4,
                                   const PlanReport& report = {});

// The newest decision for the live report: `reply` (decideJson's), the state, the valid
// candidates and, when the decision has a view, the remaining mission through `chosen`
// (mission::remainingPlan; when it cannot be planned, remaining_note says why).
io::LiveDecision liveDecision(const mission::Config& config,
                              const std::vector<Eigen::Vector2d>& polygon_m, const VoxelGrid& map,
                              const mission::VehicleState& state, const nlohmann::json& reply,
                              const std::vector<mission::RankedCandidate>& chosen,
                              std::vector<mission::CandidateSummary> valid);

// The live report (`--report DIR` of session, integrate and next): appends `new_frames` (sensor
// origins) to DIR/frames.csv, writes the newest decision when given, then DIR/report.html and
// report_data.js around `map` (named `map_name` on the page).
io::ReportWritten writeLiveReport(const std::string& dir, const VoxelGrid& map,
                                  const std::string& map_name, const mission::Config& config,
                                  const std::vector<Eigen::Vector3d>& new_frames,
                                  const io::LiveDecision* decision = nullptr);

// "vantage: warning: ..." on stderr when a report has no 3-D view (libjs-three missing).
void warnReport(const io::ReportWritten& report);

}  // namespace vantage::cli
