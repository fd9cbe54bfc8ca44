#pragma once
// Mission and comparison reports (issue 6, MODEL.md sections 8 and 10): CSV/JSON tables, a
// summary, and SVG plots of one mission (`vantage simulate`) or of several methods over several
// runs (`vantage compare`, the paper's Figures 7-10 and Table 2). docs/outputs.md describes every
// file. Every file is written atomically; non-finite numbers are empty CSV fields / JSON null.

#include <string>
#include <vector>

#include "core/voxel_grid.h"
#include "mission/explorer.h"

namespace vantage::io {

// The p-th percentile (p in [0, 100]) of the finite values, by linear interpolation between
// order statistics: sorted v_0..v_{n-1}, rank r = p/100 * (n - 1), result v_floor(r) +
// (r - floor(r)) * (v_ceil(r) - v_floor(r)) (numpy's default "linear"). p = 50 is the median.
// NaN when there is no finite value; InputError when p is outside [0, 100] or not finite.
double percentile(std::vector<double> values, double p);

// Cumulative histogram of direction changes as in paper Fig. 8: 10 bins of 14 deg over 40..180
// deg; element k is the fraction of the angles <= 40 + 14 (k + 1) deg, so the last is 1. Angles
// below 40 deg are counted in the first bin (they are <= 54 deg); angles above 180 deg (not a
// direction change) count only in the last bin; non-finite angles (no leg out) are ignored.
// All zeros when there is no finite angle.
std::vector<double> cumulativeDirectionHistogram(const std::vector<double>& angles_deg);
// Upper edges of those bins: 54, 68, ..., 180 deg.
std::vector<double> directionHistogramEdgesDeg();
// Fraction of the finite angles strictly below `limit_deg` (NaN when there is none).
double shareBelow(const std::vector<double>& angles_deg, double limit_deg);

// Colour classes of the path-over-map views by sigma_v = sqrt(sigma_v^2) of an occupied voxel:
// 0: <= 0.05 m, 1: <= 0.1 m (MODEL 8 "good"), 2: <= 0.2 m, 3: <= 0.5 m, 4: <= 1 m, 5: > 1 m,
// 6: no estimate yet (sigma_v^2 >= sigma_max^2, or not finite).
constexpr int kUncertaintyClasses = 7;
int uncertaintyClass(double sigma_sq_m2, double sigma_max_sq_m2);
const char* uncertaintyClassColour(int cls);  // "#rrggbb"
const char* uncertaintyClassLabel(int cls);   // e.g. "sigma <= 0.1 m"

// metrics.csv of a mission: the exact header line below, then one row per ViewRecord.
extern const char* const kMetricsCsvHeader;
std::string metricsCsv(const mission::MissionResult& result);
// trajectory.csv (every flown frame) / viewpoints.csv (one row per chosen view):
// t_s,x_m,y_m,z_m,yaw_deg,pitch_deg.
std::string trajectoryCsv(const mission::MissionResult& result);
std::string viewpointsCsv(const mission::MissionResult& result);

// Writes into `dir` (created when missing): metrics.csv, metrics.json, trajectory.csv,
// viewpoints.csv, summary.json, uncertainty.svg, explored.svg, path_length.svg,
// direction_histogram.svg, path_top.svg, path_side.svg. `status_name` is statusName(status);
// `min_clearance_to_mesh_m` the smallest distance of the flown path to the scene mesh (NaN when
// unknown). InputError when a file cannot be written.
void writeMissionReport(const mission::MissionResult& result, const std::string& status_name,
                        const VoxelGrid& final_map, double min_clearance_to_mesh_m, const std::string& dir);

struct MethodRuns {
  std::string method;                      // [A-Za-z0-9_-]+, unique; used in file names
  std::vector<mission::MissionResult> runs;
};

// Mean and sample standard deviation (n - 1) of one quantity per view index over the runs that
// reached that view.
struct ViewStats {
  int view = 0;  // 1-based
  int runs = 0;
  double global_uncertainty_mean = 0, global_uncertainty_std = 0;
  double explored_voxels_mean = 0, explored_voxels_std = 0;
  double path_length_m_mean = 0, path_length_m_std = 0;
  double mission_time_s_mean = 0, mission_time_s_std = 0;
  double decision_wall_s_mean = 0, decision_wall_s_std = 0;
  double cumulative_decision_wall_s_mean = 0, cumulative_decision_wall_s_std = 0;
};
// One entry per view index 1..max over the runs of views; std NaN when fewer than 2 runs.
std::vector<ViewStats> perViewStats(const std::vector<mission::MissionResult>& runs);

// Writes into `dir`: <method>_per_view.csv for each method, fig7a_uncertainty.svg,
// fig7b_explored.svg, fig8_direction_histogram.svg, fig9a_path_length.svg,
// fig9b_uncertainty_vs_distance.svg, fig10_uncertainty_vs_time.svg and summary.md.
// InputError for an empty, duplicate or unsafe method name, or when a file cannot be written.
void writeComparisonReport(const std::vector<MethodRuns>& methods, const std::string& dir);

}  // namespace vantage::io
