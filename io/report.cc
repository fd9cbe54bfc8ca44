#include "io/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <set>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/metrics.h"
#include "io/atomic_file.h"
#include "io/svg_plot.h"

namespace vantage::io {

const char* const kMetricsCsvHeader =
    "view,mission_time_s,decision_wall_s,decision_cpu_s,path_length_m,global_uncertainty,global_uncertainty_outside,"
    "explored_voxels,"
    "surface_observed_frac,surface_good_frac,surface_observed_all_frac,direction_change_deg,gain,cost,utility,"
    "t_critical_s,"
    "return_time_s,margin_s,x_m,y_m,z_m,yaw_deg,pitch_deg,candidates_sampled,candidates_reachable,"
    "predicted_frames,time_cost_active";

namespace {

using nlohmann::ordered_json;
using mission::MissionResult;
using mission::ViewRecord;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kHistogramLowDeg = 40.0, kHistogramHighDeg = 180.0;
constexpr int kHistogramBins = 10;
constexpr double kTurnShareLimitDeg = 100.0;  // paper 4.3: "80 % below 100 deg"

// CSV field: 10 significant digits, empty when not finite.
std::string g(double v) {
  if (!std::isfinite(v)) return "";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}
// CSV field with fixed decimals (times), empty when not finite, "-0" printed as "0".
std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s(buf);
  if (s[0] == '-' && s.find_first_of("123456789") == std::string::npos) s.erase(0, 1);
  return s;
}
// JSON number, null when not finite.
ordered_json jnum(double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr); }

std::string join(const std::string& dir, const std::string& name) {
  return (std::filesystem::path(dir) / name).string();
}

std::vector<double> finiteOnly(const std::vector<double>& v) {
  std::vector<double> out;
  for (double x : v)
    if (std::isfinite(x)) out.push_back(x);
  return out;
}

double mean(const std::vector<double>& v) {
  const std::vector<double> f = finiteOnly(v);
  if (f.empty()) return kNaN;
  double s = 0;
  for (double x : f) s += x;
  return s / static_cast<double>(f.size());
}
// Sample standard deviation (n - 1); NaN for fewer than 2 finite values.
double sampleStd(const std::vector<double>& v) {
  const std::vector<double> f = finiteOnly(v);
  if (f.size() < 2) return kNaN;
  const double m = mean(f);
  double s = 0;
  for (double x : f) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(f.size() - 1));
}

std::vector<double> directionChanges(const MissionResult& r) {
  std::vector<double> out;
  for (const ViewRecord& v : r.views) out.push_back(v.direction_change_deg);
  return out;
}

std::string poseRow(double t_s, const Pose& p) {
  return fixed(t_s, 4) + "," + g(p.position_m.x()) + "," + g(p.position_m.y()) + "," + g(p.position_m.z()) + "," +
         g(radToDeg(p.yaw_rad)) + "," + g(radToDeg(p.pitch_rad)) + "\n";
}

constexpr const char* kPoseHeader = "t_s,x_m,y_m,z_m,yaw_deg,pitch_deg\n";

ordered_json viewJson(const ViewRecord& v) {
  ordered_json o;
  o["view"] = v.view;
  o["mission_time_s"] = jnum(v.mission_time_s);
  o["decision_wall_s"] = jnum(v.decision_wall_s);
  o["decision_cpu_s"] = jnum(v.decision_cpu_s);
  o["path_length_m"] = jnum(v.path_length_m);
  o["global_uncertainty"] = jnum(v.global_uncertainty);
  o["global_uncertainty_outside"] = jnum(v.global_uncertainty_outside);
  o["explored_voxels"] = v.explored_voxels;
  o["surface_observed_frac"] = jnum(v.surface_observed_frac);
  o["surface_good_frac"] = jnum(v.surface_good_frac);
  o["surface_observed_all_frac"] = jnum(v.surface_observed_all_frac);
  o["direction_change_deg"] = jnum(v.direction_change_deg);
  o["gain"] = jnum(v.gain);
  o["cost"] = jnum(v.cost);
  o["utility"] = jnum(v.utility);
  o["t_critical_s"] = jnum(v.t_critical_s);
  o["return_time_s"] = jnum(v.return_time_s);
  o["margin_s"] = jnum(v.margin_s);
  o["x_m"] = jnum(v.pose.position_m.x());
  o["y_m"] = jnum(v.pose.position_m.y());
  o["z_m"] = jnum(v.pose.position_m.z());
  o["yaw_deg"] = jnum(radToDeg(v.pose.yaw_rad));
  o["pitch_deg"] = jnum(radToDeg(v.pose.pitch_rad));
  o["candidates_sampled"] = v.candidates_sampled;
  o["candidates_reachable"] = v.candidates_reachable;
  o["predicted_frames"] = v.predicted_frames;
  o["time_cost_active"] = v.time_cost_active;
  return o;
}

LineSeries perViewSeries(const std::string& name, const std::vector<ViewRecord>& views,
                         double (*get)(const ViewRecord&)) {
  LineSeries s;
  s.name = name;
  for (const ViewRecord& v : views) {
    s.x.push_back(v.view);
    s.y.push_back(get(v));
  }
  return s;
}

std::vector<std::string> histogramCategories() {
  std::vector<std::string> out;
  for (double e : directionHistogramEdgesDeg()) out.push_back(tickLabel(e, 1.0));
  return out;
}

constexpr const char* kHistogramXLabel = "direction change up to the bin's upper edge [deg] (40..180 deg, 10 bins)";

// Path over the map: occupied voxels seen from above (the topmost occupied voxel of each
// column) or from the south, looking north (the occupied voxel with the smallest y of each
// x-z column); the trajectory, the chosen views (numbered) and the take-off point.
MapPlot pathPlot(const MissionResult& r, const VoxelGrid& map, bool top) {
  MapPlot p;
  p.title = top ? "Flown path over the map, top view (x-y)" : "Flown path over the map, side view (x-z, looking north)";
  p.x_label = "x (east) [m]";
  p.y_label = top ? "y (north) [m]" : "z (up) [m]";
  p.square_size_m = map.voxelSize();
  for (int c = 0; c < kUncertaintyClasses; ++c)
    p.classes.push_back({std::string("occupied, ") + uncertaintyClassLabel(c), uncertaintyClassColour(c)});
  const double sigma_max_sq = map.options().sigma_max_sq_m2;
  const int nx = map.nx(), ny = map.ny(), nz = map.nz();
  auto add = [&](std::int64_t i) {
    const Eigen::Vector3d c = map.center(i);
    MapSquare q;
    q.center_m = top ? Eigen::Vector2d(c.x(), c.y()) : Eigen::Vector2d(c.x(), c.z());
    q.colour_class = uncertaintyClass(voxelUncertainty(map, i), sigma_max_sq);
    p.squares.push_back(q);
  };
  if (top) {
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < nx; ++ix)
        for (int iz = nz - 1; iz >= 0; --iz) {
          const std::int64_t i = map.index(ix, iy, iz);
          if (map.state(i) == VoxelState::Occupied) {
            add(i);
            break;
          }
        }
  } else {
    for (int iz = 0; iz < nz; ++iz)
      for (int ix = 0; ix < nx; ++ix)
        for (int iy = 0; iy < ny; ++iy) {
          const std::int64_t i = map.index(ix, iy, iz);
          if (map.state(i) == VoxelState::Occupied) {
            add(i);
            break;
          }
        }
  }
  auto proj = [top](const Eigen::Vector3d& v) {
    return top ? Eigen::Vector2d(v.x(), v.y()) : Eigen::Vector2d(v.x(), v.z());
  };
  const Box& box = map.box();
  p.region_min_m = proj(box.min_m);
  p.region_max_m = proj(box.max_m);
  MapTrack track;
  track.name = "flown path";
  for (const mission::TimedPose& tp : r.trajectory) track.points_m.push_back(proj(tp.pose.position_m));
  p.tracks.push_back(track);
  MapMarkers views;
  views.name = "chosen views";
  views.colour = "#000000";
  views.radius_px = 3.0;
  for (const ViewRecord& v : r.views) {
    views.points_m.push_back(proj(v.pose.position_m));
    views.labels.push_back(std::to_string(v.view));
  }
  p.markers.push_back(views);
  if (!r.trajectory.empty()) {
    MapMarkers start;
    start.name = "take-off";
    start.colour = "#2ca02c";
    start.radius_px = 5.0;
    start.points_m.push_back(proj(r.trajectory.front().pose.position_m));
    p.markers.push_back(start);
  }
  return p;
}

void checkMethodNames(const std::vector<MethodRuns>& methods) {
  std::set<std::string> seen;
  for (const MethodRuns& m : methods) {
    const bool safe = !m.method.empty() &&
                      std::all_of(m.method.begin(), m.method.end(), [](char c) {
                        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                               c == '_' || c == '-';
                      });
    if (!safe)
      throw InputError("comparison report: method name '" + m.method +
                       "' must be non-empty and use only letters, digits, '_' and '-' (it names files)");
    if (!seen.insert(m.method).second)
      throw InputError("comparison report: method '" + m.method + "' appears twice: method names must be unique");
  }
}

std::string md(double v, int decimals) { return std::isfinite(v) ? fixed(v, decimals) : "n/a"; }

}  // namespace

double percentile(std::vector<double> values, double p) {
  if (!std::isfinite(p) || p < 0.0 || p > 100.0)
    throw InputError("percentile: p = " + g(p) + ": must be in [0, 100]");
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }),
               values.end());
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  const double rank = p / 100.0 * static_cast<double>(values.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(rank));
  const std::size_t hi = std::min(values.size() - 1, lo + 1);
  return values[lo] + (rank - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

std::vector<double> directionHistogramEdgesDeg() {
  std::vector<double> edges;
  const double width = (kHistogramHighDeg - kHistogramLowDeg) / kHistogramBins;
  for (int k = 1; k <= kHistogramBins; ++k) edges.push_back(kHistogramLowDeg + width * k);
  return edges;
}

std::vector<double> cumulativeDirectionHistogram(const std::vector<double>& angles_deg) {
  const std::vector<double> edges = directionHistogramEdgesDeg();
  std::vector<double> out(edges.size(), 0.0);
  const std::vector<double> a = finiteOnly(angles_deg);
  if (a.empty()) return out;
  for (std::size_t k = 0; k < edges.size(); ++k) {
    std::size_t count = 0;
    for (double x : a)
      if (x <= edges[k] + 1e-9 || k + 1 == edges.size()) ++count;
    out[k] = static_cast<double>(count) / static_cast<double>(a.size());
  }
  return out;
}

double shareBelow(const std::vector<double>& angles_deg, double limit_deg) {
  const std::vector<double> a = finiteOnly(angles_deg);
  if (a.empty()) return kNaN;
  const auto below = std::count_if(a.begin(), a.end(), [&](double x) { return x < limit_deg; });
  return static_cast<double>(below) / static_cast<double>(a.size());
}

int uncertaintyClass(double sigma_sq_m2, double sigma_max_sq_m2) {
  if (!std::isfinite(sigma_sq_m2) || sigma_sq_m2 >= sigma_max_sq_m2) return 6;
  const double sigma_m = std::sqrt(std::max(0.0, sigma_sq_m2));
  if (sigma_m <= 0.05) return 0;
  if (sigma_m <= 0.1) return 1;
  if (sigma_m <= 0.2) return 2;
  if (sigma_m <= 0.5) return 3;
  if (sigma_m <= 1.0) return 4;
  return 5;
}

const char* uncertaintyClassColour(int cls) {
  // Dark blue (certain) through green and yellow to red (uncertain); grey: no estimate.
  static const char* const kColours[kUncertaintyClasses] = {"#253494", "#2c7fb8", "#41b6c4", "#a1dab4",
                                                            "#fecc5c", "#e31a1c", "#999999"};
  return kColours[std::clamp(cls, 0, kUncertaintyClasses - 1)];
}

const char* uncertaintyClassLabel(int cls) {
  static const char* const kLabels[kUncertaintyClasses] = {
      "sigma <= 0.05 m", "sigma <= 0.1 m", "sigma <= 0.2 m", "sigma <= 0.5 m",
      "sigma <= 1 m",    "sigma > 1 m",    "no estimate (sigma_max)"};
  return kLabels[std::clamp(cls, 0, kUncertaintyClasses - 1)];
}

std::string metricsCsv(const MissionResult& result) {
  std::string out = std::string(kMetricsCsvHeader) + "\n";
  for (const ViewRecord& v : result.views) {
    out += std::to_string(v.view) + "," + fixed(v.mission_time_s, 4) + "," + fixed(v.decision_wall_s, 6) + "," +
           fixed(v.decision_cpu_s, 6) + "," + g(v.path_length_m) + "," + g(v.global_uncertainty) + "," +
           g(v.global_uncertainty_outside) + "," + std::to_string(v.explored_voxels) + "," +
           g(v.surface_observed_frac) + "," + g(v.surface_good_frac) +
           "," + g(v.surface_observed_all_frac) + "," + g(v.direction_change_deg) + "," + g(v.gain) + "," + g(v.cost) + "," + g(v.utility) + "," +
           fixed(v.t_critical_s, 4) + "," + fixed(v.return_time_s, 4) + "," + fixed(v.margin_s, 4) + "," +
           g(v.pose.position_m.x()) + "," + g(v.pose.position_m.y()) + "," + g(v.pose.position_m.z()) + "," +
           g(radToDeg(v.pose.yaw_rad)) + "," + g(radToDeg(v.pose.pitch_rad)) + "," +
           std::to_string(v.candidates_sampled) + "," + std::to_string(v.candidates_reachable) + "," +
           std::to_string(v.predicted_frames) + "," + (v.time_cost_active ? "1" : "0") + "\n";
  }
  return out;
}

std::string trajectoryCsv(const MissionResult& result) {
  std::string out = kPoseHeader;
  for (const mission::TimedPose& tp : result.trajectory) out += poseRow(tp.t_s, tp.pose);
  return out;
}

std::string viewpointsCsv(const MissionResult& result) {
  std::string out = kPoseHeader;
  for (const ViewRecord& v : result.views) out += poseRow(v.mission_time_s, v.pose);
  return out;
}

void writeMissionReport(const MissionResult& result, const std::string& status_name, const VoxelGrid& final_map,
                        double min_clearance_to_mesh_m, const std::string& dir) {
  makeDirectories(dir);
  writeFileAtomic(join(dir, "metrics.csv"), metricsCsv(result));
  ordered_json rows = ordered_json::array();
  for (const ViewRecord& v : result.views) rows.push_back(viewJson(v));
  writeFileAtomic(join(dir, "metrics.json"), rows.dump(2) + "\n");
  writeFileAtomic(join(dir, "trajectory.csv"), trajectoryCsv(result));
  writeFileAtomic(join(dir, "viewpoints.csv"), viewpointsCsv(result));

  std::vector<double> wall;
  for (const ViewRecord& v : result.views) wall.push_back(v.decision_wall_s);
  const ViewRecord* last = result.views.empty() ? nullptr : &result.views.back();
  ordered_json s;
  s["status"] = status_name;
  s["reason"] = result.reason;
  s["views"] = result.views.size();
  s["mission_time_s"] = jnum(result.mission_time_s);
  s["path_length_m"] = jnum(result.path_length_m);
  s["landed"] = result.landed;
  s["landing_time_s"] = jnum(result.landing_time_s);
  s["t_critical_s"] = jnum(result.t_critical_s);
  s["return_trigger"] = returnTriggerName(result.return_trigger);
  s["time_cost_views"] = std::count_if(result.views.begin(), result.views.end(),
                                       [](const ViewRecord& v) { return v.time_cost_active; });
  s["leg_replans"] = result.leg_replans;
  s["return_replans"] = result.return_replans;
  s["final_global_uncertainty"] = last ? jnum(last->global_uncertainty) : ordered_json(nullptr);
  s["final_global_uncertainty_outside"] = last ? jnum(last->global_uncertainty_outside) : ordered_json(nullptr);
  s["final_explored_voxels"] = last ? ordered_json(last->explored_voxels) : ordered_json(nullptr);
  s["final_surface_observed_frac"] = last ? jnum(last->surface_observed_frac) : ordered_json(nullptr);
  s["final_surface_good_frac"] = last ? jnum(last->surface_good_frac) : ordered_json(nullptr);
  s["final_surface_observed_all_frac"] = last ? jnum(last->surface_observed_all_frac) : ordered_json(nullptr);
  s["map_global_uncertainty"] = jnum(globalUncertainty(final_map));
  s["map_explored_voxels"] = exploredVoxels(final_map);
  s["decision_wall_median_s"] = jnum(percentile(wall, 50.0));
  s["decision_wall_p90_s"] = jnum(percentile(wall, 90.0));
  s["min_clearance_to_mesh_m"] = jnum(min_clearance_to_mesh_m);
  s["direction_changes"] = finiteOnly(directionChanges(result)).size();
  s["direction_change_below_100deg_frac"] = jnum(shareBelow(directionChanges(result), kTurnShareLimitDeg));
  writeFileAtomic(join(dir, "summary.json"), s.dump(2) + "\n");

  // One line chart of a per-view quantity against the viewpoint number.
  auto perViewChart = [&](const char* file, const char* title, const char* y_label, const char* series,
                          bool y_includes_zero, double (*value)(const ViewRecord&)) {
    LineChart c;
    c.title = title;
    c.x_label = "viewpoint";
    c.y_label = y_label;
    c.y_includes_zero = y_includes_zero;
    c.series.push_back(perViewSeries(series, result.views, value));
    writeFileAtomic(join(dir, file), lineChartSvg(c));
  };
  perViewChart("uncertainty.svg", "Global uncertainty per viewpoint",
               "normalised global uncertainty, Eq. (19) [-]", "global uncertainty", false,
               [](const ViewRecord& v) { return v.global_uncertainty; });
  perViewChart("explored.svg", "Explored voxels per viewpoint", "explored voxels (free or occupied) [count]",
               "explored voxels", true,
               [](const ViewRecord& v) { return static_cast<double>(v.explored_voxels); });
  perViewChart("path_length.svg", "Path length per viewpoint", "distance flown on arrival [m]", "path length",
               true, [](const ViewRecord& v) { return v.path_length_m; });

  BarChart h;
  h.title = "Cumulative histogram of direction changes";
  h.x_label = kHistogramXLabel;
  h.y_label = "cumulative share of direction changes [%]";
  h.categories = histogramCategories();
  h.y_max = 100.0;
  BarSeries hs;
  hs.name = "this mission";
  for (double f : cumulativeDirectionHistogram(directionChanges(result))) hs.values.push_back(100.0 * f);
  h.series.push_back(hs);
  writeFileAtomic(join(dir, "direction_histogram.svg"), barChartSvg(h));

  writeFileAtomic(join(dir, "path_top.svg"), mapPlotSvg(pathPlot(result, final_map, true)));
  writeFileAtomic(join(dir, "path_side.svg"), mapPlotSvg(pathPlot(result, final_map, false)));
}

std::vector<ViewStats> perViewStats(const std::vector<MissionResult>& runs) {
  std::size_t max_views = 0;
  for (const MissionResult& r : runs) max_views = std::max(max_views, r.views.size());
  std::vector<std::vector<double>> cumulative(runs.size());
  for (std::size_t r = 0; r < runs.size(); ++r) {
    double sum = 0;
    for (const ViewRecord& v : runs[r].views) {
      sum += v.decision_wall_s;
      cumulative[r].push_back(sum);
    }
  }
  std::vector<ViewStats> out;
  for (std::size_t k = 0; k < max_views; ++k) {
    std::vector<double> u, e, p, t, d, c;
    for (std::size_t r = 0; r < runs.size(); ++r) {
      if (k >= runs[r].views.size()) continue;
      const ViewRecord& v = runs[r].views[k];
      u.push_back(v.global_uncertainty);
      e.push_back(static_cast<double>(v.explored_voxels));
      p.push_back(v.path_length_m);
      t.push_back(v.mission_time_s);
      d.push_back(v.decision_wall_s);
      c.push_back(cumulative[r][k]);
    }
    ViewStats s;
    s.view = static_cast<int>(k + 1);
    s.runs = static_cast<int>(u.size());
    s.global_uncertainty_mean = mean(u), s.global_uncertainty_std = sampleStd(u);
    s.explored_voxels_mean = mean(e), s.explored_voxels_std = sampleStd(e);
    s.path_length_m_mean = mean(p), s.path_length_m_std = sampleStd(p);
    s.mission_time_s_mean = mean(t), s.mission_time_s_std = sampleStd(t);
    s.decision_wall_s_mean = mean(d), s.decision_wall_s_std = sampleStd(d);
    s.cumulative_decision_wall_s_mean = mean(c), s.cumulative_decision_wall_s_std = sampleStd(c);
    out.push_back(s);
  }
  return out;
}

void writeComparisonReport(const std::vector<MethodRuns>& methods, const std::string& dir) {
  checkMethodNames(methods);
  makeDirectories(dir);
  std::vector<std::vector<ViewStats>> stats;
  for (const MethodRuns& m : methods) {
    stats.push_back(perViewStats(m.runs));
    std::string csv =
        "view,runs,global_uncertainty_mean,global_uncertainty_std,explored_voxels_mean,explored_voxels_std,"
        "path_length_m_mean,path_length_m_std,mission_time_s_mean,mission_time_s_std,decision_wall_s_mean,"
        "decision_wall_s_std,cumulative_decision_wall_s_mean,cumulative_decision_wall_s_std\n";
    for (const ViewStats& s : stats.back())
      csv += std::to_string(s.view) + "," + std::to_string(s.runs) + "," + g(s.global_uncertainty_mean) + "," +
             g(s.global_uncertainty_std) + "," + g(s.explored_voxels_mean) + "," + g(s.explored_voxels_std) + "," +
             g(s.path_length_m_mean) + "," + g(s.path_length_m_std) + "," + fixed(s.mission_time_s_mean, 4) + "," +
             fixed(s.mission_time_s_std, 4) + "," + fixed(s.decision_wall_s_mean, 6) + "," +
             fixed(s.decision_wall_s_std, 6) + "," + fixed(s.cumulative_decision_wall_s_mean, 6) + "," +
             fixed(s.cumulative_decision_wall_s_std, 6) + "\n";
    writeFileAtomic(join(dir, m.method + "_per_view.csv"), csv);
  }

  // One series per method: x and y (mean, with the std of y as a band) from the per-view stats.
  auto chart = [&](const std::string& title, const std::string& x_label, const std::string& y_label,
                   double (*x)(const ViewStats&), double (*y)(const ViewStats&), double (*y_std)(const ViewStats&),
                   bool zero) {
    LineChart c;
    c.title = title;
    c.x_label = x_label;
    c.y_label = y_label;
    c.y_includes_zero = zero;
    for (std::size_t m = 0; m < methods.size(); ++m) {
      LineSeries s;
      s.name = methods[m].method + " (" + std::to_string(methods[m].runs.size()) + " runs)";
      for (const ViewStats& v : stats[m]) {
        s.x.push_back(x(v));
        s.y.push_back(y(v));
        s.y_std.push_back(y_std(v));
      }
      c.series.push_back(s);
    }
    return lineChartSvg(c);
  };
  auto view = [](const ViewStats& v) { return static_cast<double>(v.view); };
  auto u_mean = [](const ViewStats& v) { return v.global_uncertainty_mean; };
  auto u_std = [](const ViewStats& v) { return v.global_uncertainty_std; };
  writeFileAtomic(join(dir, "fig7a_uncertainty.svg"),
                  chart("Fig. 7a: global uncertainty per viewpoint (mean +/- std)", "viewpoint",
                        "normalised global uncertainty, Eq. (19) [-]", view, u_mean, u_std, false));
  writeFileAtomic(join(dir, "fig7b_explored.svg"),
                  chart("Fig. 7b: explored voxels per viewpoint (mean +/- std)", "viewpoint",
                        "explored voxels [count]", view, [](const ViewStats& v) { return v.explored_voxels_mean; },
                        [](const ViewStats& v) { return v.explored_voxels_std; }, true));
  writeFileAtomic(join(dir, "fig9a_path_length.svg"),
                  chart("Fig. 9a: path length per viewpoint (mean +/- std)", "viewpoint",
                        "distance flown on arrival [m]", view, [](const ViewStats& v) { return v.path_length_m_mean; },
                        [](const ViewStats& v) { return v.path_length_m_std; }, true));
  writeFileAtomic(join(dir, "fig9b_uncertainty_vs_distance.svg"),
                  chart("Fig. 9b: global uncertainty against distance flown (means per viewpoint)",
                        "mean distance flown [m]", "normalised global uncertainty, Eq. (19) [-]",
                        [](const ViewStats& v) { return v.path_length_m_mean; }, u_mean, u_std, false));
  writeFileAtomic(join(dir, "fig10_uncertainty_vs_time.svg"),
                  chart("Fig. 10: global uncertainty against decision compute time (means per viewpoint)",
                        "mean cumulative decision time (wall) [s]", "normalised global uncertainty, Eq. (19) [-]",
                        [](const ViewStats& v) { return v.cumulative_decision_wall_s_mean; }, u_mean, u_std, false));

  BarChart h;
  h.title = "Fig. 8: cumulative histogram of direction changes (all runs pooled)";
  h.x_label = kHistogramXLabel;
  h.y_label = "cumulative share of direction changes [%]";
  h.categories = histogramCategories();
  h.y_max = 100.0;
  std::vector<std::vector<double>> turns(methods.size());
  for (std::size_t m = 0; m < methods.size(); ++m) {
    for (const MissionResult& r : methods[m].runs)
      for (double a : directionChanges(r)) turns[m].push_back(a);
    BarSeries s;
    s.name = methods[m].method;
    for (double f : cumulativeDirectionHistogram(turns[m])) s.values.push_back(100.0 * f);
    h.series.push_back(s);
  }
  writeFileAtomic(join(dir, "fig8_direction_histogram.svg"), barChartSvg(h));

  std::string text =
      "# Comparison of exploration methods\n\n"
      "Decision time: wall time to choose one viewpoint, mean and sample std over every decision of every run. "
      "Final values: the last viewpoint of each run, averaged over the runs; \"outside the building\": the global "
      "uncertainty without the share of the voxels the ground-truth surface encloses (metrics.csv's "
      "global_uncertainty_outside). Direction changes: all runs pooled.\n\n"
      "| method | runs | decision time mean [s] | decision time std [s] | final global uncertainty (mean) | "
      "of it outside the building | explored voxels (mean) | path length (mean) [m] | direction changes < 100 deg |\n"
      "|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t m = 0; m < methods.size(); ++m) {
    std::vector<double> wall, fu, fo, fe, fp;
    for (const MissionResult& r : methods[m].runs) {
      for (const ViewRecord& v : r.views) wall.push_back(v.decision_wall_s);
      if (r.views.empty()) continue;
      fu.push_back(r.views.back().global_uncertainty);
      fo.push_back(r.views.back().global_uncertainty_outside);
      fe.push_back(static_cast<double>(r.views.back().explored_voxels));
      fp.push_back(r.views.back().path_length_m);
    }
    const double share = shareBelow(turns[m], kTurnShareLimitDeg);
    text += "| " + methods[m].method + " | " + std::to_string(methods[m].runs.size()) + " | " + md(mean(wall), 4) +
            " | " + md(sampleStd(wall), 4) + " | " + md(mean(fu), 5) + " | " + md(mean(fo), 5) + " | " +
            md(mean(fe), 0) + " | " +
            md(mean(fp), 1) + " | " + (std::isfinite(share) ? md(100.0 * share, 0) + " %" : "n/a") + " |\n";
  }
  text +=
      "\nThe paper (Palazzolo & Stachniss 2018, Table 2 and Fig. 8; one Intel i7 core) reported "
      "1.31 +/- 0.41 s per viewpoint for its method (expected_uncertainty), 6.53 +/- 1.56 s for proximity count "
      "and 6.58 +/- 1.56 s for Vasquez-Gomez, and 80 % of its method's direction changes below 100 deg "
      "(a linear trend for the baselines).\n";
  writeFileAtomic(join(dir, "summary.md"), text);
}

}  // namespace vantage::io
