#pragma once
// report.html (issue 20, docs/report.md): one self-contained page of an output folder that opens
// offline in a browser. A 3-D view (three.js from Debian's libjs-three, read and inlined at run
// time) of the map's surface voxels coloured by sigma, the unknown frontier, the hull, a
// decision's candidates coloured by utility, the flown or planned path with its waypoints, home,
// the box and the geofence; the summary, the plots and, for `compare`, the per-method tables.
// The page is built from the folder's own files (what `vantage report DIR` reads), so a run and a
// rebuild write the same page. Files are written atomically; nothing is printed.
//
// A live folder (`--report DIR` of session, integrate and next) holds frames.csv (the integrated
// frames' sensor origins), the newest decision (decision.json, candidates.csv, plan.json and
// timeline.csv of the remaining mission) and run.yaml; its page reloads report_data.js, rewritten
// with report.html, every refresh_s seconds.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/voxel_grid.h"
#include "mission/config.h"
#include "mission/explorer.h"
#include "mission/mission_plan.h"

namespace vantage::io {

// candidates.csv: one row per valid candidate of each decision (rows grouped by decision, in the
// order the planner lists them; the page ranks them by utility).
extern const char* const kCandidatesCsvHeader;  // "decision,x_m,y_m,z_m,gain,utility,is_home"
struct DecisionCandidates {
  int decision = 0;  // 1-based: the view the decision chose (simulate), 1 for `next`
  std::vector<mission::CandidateSummary> candidates;
};
std::string candidatesCsv(const std::vector<DecisionCandidates>& decisions);
// One entry per view of the mission, with the candidates of the decision that chose it.
std::vector<DecisionCandidates> missionCandidates(const mission::MissionResult& result);
// The valid candidates of one decision.
std::vector<mission::CandidateSummary> candidateSummaries(
    const std::vector<mission::RankedCandidate>& ranked);

// The voxels the page draws, as grid keys (the page puts a cube at origin + (key + 1/2) s).
// Surface: occupied voxels outside the ground layer with a 6-neighbour that is not occupied
// (outside the grid counts as not occupied); frontier: unknown voxels with a free 6-neighbour.
// When there are more than `max_drawn`, every k-th in index order is kept, k = ceil(total /
// max_drawn), so at most max_drawn are drawn.
struct DrawnVoxels {
  std::vector<Eigen::Vector3i> keys;
  std::vector<int> classes;  // surface: uncertaintyClass (io/report.h) of each; frontier: empty
  std::int64_t total = 0;    // before the cap
  std::int64_t stride = 1;   // k
};
DrawnVoxels surfaceVoxels(const VoxelGrid& grid, std::int64_t max_drawn);
DrawnVoxels frontierVoxels(const VoxelGrid& grid, std::int64_t max_drawn);

struct ReportOptions {
  // The map drawn: this one when given (in memory: plan, next, live), else DIR/map.vmap when the
  // folder holds one (simulate), else none (the page says so).
  const VoxelGrid* map = nullptr;
  std::string map_name;  // where `map` is, shown on the page
  std::int64_t max_surface_voxels = 200000;
  std::int64_t max_frontier_voxels = 100000;
  double refresh_s = 2.0;  // live folders: the page reloads report_data.js this often
  // Where libjs-three is installed; "" = $VANTAGE_THREE_DIR when set, else
  // /usr/share/javascript/three.
  std::string three_dir;
  // The folder's name shown on the page ("" = DIR): a run writes into a temporary folder.
  std::string shown_dir;
};

struct ReportWritten {
  std::string kind;  // "simulate", "plan", "live" or "compare"
  std::string html_path;
  std::int64_t html_bytes = 0;
  // Why the page has no 3-D view ("" when it has one): three.js was not found.
  std::string warning;
  std::int64_t surface_voxels_drawn = 0, frontier_voxels_drawn = 0;
  int waypoints = 0;
  int candidates = 0;  // of the newest decision
};

// Builds DIR/report.html from the folder's files (and, for a live folder, DIR/report_data.js):
//   simulate: summary.json, run.yaml, trajectory.csv; map.vmap, mission/plan.json, candidates.csv
//     and the plots (*.svg) when present;
//   plan (plan, next --out): plan.json, run.yaml; candidates.csv when present;
//   live: frames.csv, run.yaml; decision.json, plan.json, candidates.csv when present;
//   compare: summary.md, <method>_per_view.csv, the figures, runs/<method>/start_<k>/.
// InputError naming the file, the line or field, the value and the rule when one is missing or
// malformed, or when DIR is none of these; also when the page's template (share/report/) is
// missing. three.js missing is not an error: the page says so and `warning` tells why.
ReportWritten writeReport(const std::string& dir, const ReportOptions& options = {});

// Live folders. Appends the sensor origins (world metres) to DIR/frames.csv (created with its
// header when missing; `frame,x_m,y_m,z_m`) and writes DIR/run.yaml.
void appendLiveFrames(const std::string& dir, const std::vector<Eigen::Vector3d>& origins_m,
                      const mission::Config& config);

struct LiveDecision {
  std::string reply_json;  // the decision's reply as `vantage next` prints it
  Eigen::Vector3d vehicle_m = Eigen::Vector3d::Zero();
  double elapsed_s = 0;
  std::vector<mission::CandidateSummary> candidates;  // the valid candidates
  bool has_remaining = false;      // false: no view, or the remaining mission could not be planned
  mission::MissionPlan remaining;  // the chosen views, the return and the landing
  std::string remaining_note;      // why there is none (shown on the page)
};
// Writes the newest decision into DIR (decision.json, candidates.csv, plan.json and timeline.csv,
// run.yaml; a previous decision's plan.json and timeline.csv removed when there is no remaining
// mission) and creates DIR/frames.csv when missing.
void writeLiveDecision(const std::string& dir, const LiveDecision& decision,
                       const mission::Config& config);

}  // namespace vantage::io
