#include "io/report.h"

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/svg_plot.h"

namespace vantage::io {
namespace {

namespace fs = std::filesystem;
using mission::MissionResult;
using mission::ViewRecord;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(fs::temp_directory_path() / ("vantage_report_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string str() const { return path_.string(); }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, sep)) out.push_back(field);
  if (!line.empty() && line.back() == sep) out.push_back("");
  return out;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string l;
  while (std::getline(in, l)) out.push_back(l);
  return out;
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + what.size())) ++n;
  return n;
}

bool wellFormed(const std::string& path) {
  return std::system(("xmllint --noout '" + path + "' 2>/dev/null").c_str()) == 0;
}

ViewRecord record(int view, double u, std::int64_t explored, double path_m, double wall_s, double turn_deg) {
  ViewRecord v;
  v.view = view;
  v.pose.position_m = Eigen::Vector3d(1.5 * view, -2.25, 7.0 + view);
  v.pose.yaw_rad = 0.5 * view;
  v.pose.pitch_rad = degToRad(45.0);
  v.mission_time_s = 12.5 * view;
  v.decision_wall_s = wall_s;
  v.decision_cpu_s = 2 * wall_s;
  v.path_length_m = path_m;
  v.global_uncertainty = u;
  v.global_uncertainty_outside = 0.25 * u;
  v.explored_voxels = explored;
  v.surface_observed_frac = kNaN;
  v.surface_good_frac = 0.125 * view;
  v.surface_observed_all_frac = 0.0625 * view;
  v.direction_change_deg = turn_deg;
  v.gain = 1000.0 * view;
  v.cost = 10.0 * view;
  v.utility = 990.0 * view;
  v.t_critical_s = 480.0;
  v.return_time_s = 30.0 + view;
  v.margin_s = 600.0 - 12.5 * view - (30.0 + view);
  v.time_cost_active = view == 2;
  v.candidates_sampled = 100;
  v.candidates_reachable = 90 + view;
  v.predicted_frames = 2500 + view;
  return v;
}

MissionResult threeViewMission() {
  MissionResult r;
  r.reason = "the view budget of 3 is reached";
  r.views = {record(1, 0.9, 100, 10.0, 0.1, 90.0), record(2, 0.8, 150, 20.0, 0.3, 120.0),
             record(3, 0.75, 180, 35.0, 0.2, kNaN)};
  for (int k = 0; k < 5; ++k) {
    mission::TimedPose tp;
    tp.t_s = 0.05 * k;
    tp.pose.position_m = Eigen::Vector3d(0.5 * k, 1.0, 2.0);
    tp.pose.yaw_rad = degToRad(90.0);
    tp.pose.pitch_rad = degToRad(45.0);
    r.trajectory.push_back(tp);
  }
  r.mission_time_s = 80.25;
  r.path_length_m = 50.5;
  r.landed = true;
  r.landing_time_s = 80.25;
  r.t_critical_s = 480.0;
  return r;
}

// 4 x 4 x 2 voxels of 1 m: one free voxel, one occupied voxel with sigma^2 = 0.01 m^2 on top of
// column (1, 2), everything else unknown.
VoxelGrid smallMap() {
  Box box;
  box.min_m = Eigen::Vector3d(0, 0, 0);
  box.max_m = Eigen::Vector3d(4, 4, 2);
  MapOptions options;
  options.voxel_size_m = 1.0;
  VoxelGrid grid(box, options);
  grid.setLogOdds(grid.index(0, 0, 1), -2.0f);
  const std::int64_t occ = grid.index(1, 2, 1);
  grid.setLogOdds(occ, 2.0f);
  const std::int32_t s = grid.ensureSlot(occ);
  grid.setCovariance(s, Eigen::Vector3d(0.01, 0.005, 0.002).asDiagonal());
  return grid;
}

TEST(Percentile, InterpolatesLinearlyBetweenOrderStatistics) {
  // Sorted 1, 2, 3, 4: rank p/100 * 3.
  EXPECT_DOUBLE_EQ(percentile({3, 1, 4, 2}, 50), 2.5);   // rank 1.5
  EXPECT_DOUBLE_EQ(percentile({3, 1, 4, 2}, 90), 3.7);   // rank 2.7
  EXPECT_DOUBLE_EQ(percentile({3, 1, 4, 2}, 0), 1.0);
  EXPECT_DOUBLE_EQ(percentile({3, 1, 4, 2}, 100), 4.0);
  EXPECT_DOUBLE_EQ(percentile({7}, 90), 7.0);
  EXPECT_DOUBLE_EQ(percentile({kNaN, 5, 1}, 50), 3.0);  // NaN ignored
  EXPECT_TRUE(std::isnan(percentile({}, 50)));
}

TEST(Percentile, RejectsPOutsideZeroToHundred) {
  try {
    percentile({1, 2}, 101);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "percentile: p = 101: must be in [0, 100]");
  }
  EXPECT_THROW(percentile({1, 2}, -1), InputError);
  EXPECT_THROW(percentile({1, 2}, kNaN), InputError);
}

TEST(DirectionHistogram, CumulativeFractionsOverTenBinsFrom40To180) {
  const std::vector<double> edges = directionHistogramEdgesDeg();
  ASSERT_EQ(edges.size(), 10u);
  EXPECT_DOUBLE_EQ(edges.front(), 54.0);
  EXPECT_DOUBLE_EQ(edges[4], 110.0);
  EXPECT_DOUBLE_EQ(edges.back(), 180.0);
  // 10 deg (below 40: first bin), 54 (on the first edge), 60, 100, 179, 180; NaN ignored.
  const std::vector<double> h = cumulativeDirectionHistogram({10, 54, 60, 100, 179, 180, kNaN});
  const std::vector<double> expected = {2 / 6.0, 3 / 6.0, 3 / 6.0, 3 / 6.0, 4 / 6.0,
                                        4 / 6.0, 4 / 6.0, 4 / 6.0, 4 / 6.0, 1.0};
  ASSERT_EQ(h.size(), 10u);
  for (int k = 0; k < 10; ++k) EXPECT_DOUBLE_EQ(h[k], expected[k]) << "bin " << k;
  for (double f : cumulativeDirectionHistogram({kNaN})) EXPECT_EQ(f, 0.0);
  EXPECT_DOUBLE_EQ(shareBelow({10, 54, 60, 100, 179, 180, kNaN}, 100.0), 0.5);  // 100 is not below
  EXPECT_TRUE(std::isnan(shareBelow({}, 100.0)));
}

TEST(UncertaintyClass, BinsBySigma) {
  EXPECT_EQ(uncertaintyClass(0.0, 1e7), 0);
  EXPECT_EQ(uncertaintyClass(0.0025, 1e7), 0);  // sigma 0.05 m
  EXPECT_EQ(uncertaintyClass(0.01, 1e7), 1);    // sigma 0.1 m
  EXPECT_EQ(uncertaintyClass(0.0101, 1e7), 2);
  EXPECT_EQ(uncertaintyClass(1.0, 1e7), 4);
  EXPECT_EQ(uncertaintyClass(2.0, 1e7), 5);
  EXPECT_EQ(uncertaintyClass(1e7, 1e7), 6);
  EXPECT_EQ(uncertaintyClass(kNaN, 1e7), 6);
}

TEST(NiceTicks, RoundsToOneTwoFiveSteps) {
  const AxisTicks a = niceTicks(0.0, 0.93, 5);
  EXPECT_DOUBLE_EQ(a.step, 0.2);
  EXPECT_DOUBLE_EQ(a.lo, 0.0);
  EXPECT_DOUBLE_EQ(a.hi, 1.0);
  EXPECT_EQ(a.values.size(), 6u);
  const AxisTicks b = niceTicks(13, 87, 5);
  EXPECT_DOUBLE_EQ(b.step, 20);
  EXPECT_DOUBLE_EQ(b.lo, 0);
  EXPECT_DOUBLE_EQ(b.hi, 100);
  const AxisTicks c = niceTicks(5, 5, 5);  // degenerate: widened
  EXPECT_LT(c.lo, 5);
  EXPECT_GT(c.hi, 5);
  EXPECT_EQ(tickLabel(0.4, 0.2), "0.4");
  EXPECT_EQ(tickLabel(-1e-17, 0.2), "0.0");
  EXPECT_EQ(tickLabel(60, 20), "60");
  EXPECT_EQ(tickLabel(0.95, 0.05), "0.95");
}

TEST(SvgPlot, LineChartBreaksAtNaNAndChecksLengths) {
  LineChart c;
  c.title = "t <&>";
  c.series.push_back({"a", {1, 2, 3, 4}, {1, kNaN, 3, 4}, {}});
  c.series.push_back({"b", {1, 2}, {2, 2}, {0.1, 0.1}});
  const std::string svg = lineChartSvg(c);
  EXPECT_EQ(count(svg, "class=\"series\""), 2);
  EXPECT_EQ(count(svg, "<polyline"), 3);  // a: two runs, b: one
  EXPECT_EQ(count(svg, "class=\"band\""), 1);
  EXPECT_EQ(count(svg, "class=\"legend-entry\""), 2);
  EXPECT_NE(svg.find("t &lt;&amp;&gt;"), std::string::npos);
  c.series.push_back({"bad", {1, 2}, {1}, {}});
  EXPECT_THROW(lineChartSvg(c), InputError);
}

TEST(SvgPlot, MapPlotHasEqualAspect) {
  MapPlot p;
  p.region_min_m = Eigen::Vector2d(0, 0);
  p.region_max_m = Eigen::Vector2d(20, 10);
  const std::string svg = mapPlotSvg(p);
  const std::size_t at = svg.find("class=\"region\"");
  ASSERT_NE(at, std::string::npos);
  auto attr = [&](const std::string& name) {
    const std::size_t q = svg.find(name + "=\"", at) + name.size() + 2;
    return std::stod(svg.substr(q, svg.find('"', q) - q));
  };
  EXPECT_NEAR(attr("width") / attr("height"), 2.0, 0.01);
  p.squares.push_back({Eigen::Vector2d(1, 1), 3});
  EXPECT_THROW(mapPlotSvg(p), InputError);  // no colour classes
}

TEST(MissionReport, MetricsCsvHeaderIsExactAndRowsParseBack) {
  const MissionResult r = threeViewMission();
  const std::vector<std::string> l = lines(metricsCsv(r));
  ASSERT_EQ(l.size(), 4u);
  EXPECT_EQ(l[0],
            "view,mission_time_s,decision_wall_s,decision_cpu_s,path_length_m,global_uncertainty,"
            "global_uncertainty_outside,explored_voxels,"
            "surface_observed_frac,surface_good_frac,surface_observed_all_frac,direction_change_deg,gain,cost,utility,"
            "t_critical_s,"
            "return_time_s,margin_s,x_m,y_m,z_m,yaw_deg,pitch_deg,candidates_sampled,candidates_reachable,"
            "predicted_frames,time_cost_active");
  const std::vector<std::string> header = split(l[0], ',');
  ASSERT_EQ(header.size(), 27u);
  for (int k = 0; k < 3; ++k) {
    const ViewRecord& v = r.views[k];
    const std::vector<std::string> f = split(l[k + 1], ',');
    ASSERT_EQ(f.size(), 27u) << l[k + 1];
    auto col = [&](const std::string& name) -> const std::string& {
      return f[std::find(header.begin(), header.end(), name) - header.begin()];
    };
    EXPECT_EQ(std::stoi(col("view")), v.view);
    EXPECT_DOUBLE_EQ(std::stod(col("mission_time_s")), v.mission_time_s);
    EXPECT_NEAR(std::stod(col("decision_wall_s")), v.decision_wall_s, 1e-6);
    EXPECT_NEAR(std::stod(col("decision_cpu_s")), v.decision_cpu_s, 1e-6);
    EXPECT_DOUBLE_EQ(std::stod(col("path_length_m")), v.path_length_m);
    EXPECT_DOUBLE_EQ(std::stod(col("global_uncertainty")), v.global_uncertainty);
    EXPECT_DOUBLE_EQ(std::stod(col("global_uncertainty_outside")), v.global_uncertainty_outside);
    EXPECT_EQ(std::stoll(col("explored_voxels")), v.explored_voxels);
    EXPECT_EQ(col("surface_observed_frac"), "");  // NaN
    EXPECT_DOUBLE_EQ(std::stod(col("surface_good_frac")), v.surface_good_frac);
    EXPECT_DOUBLE_EQ(std::stod(col("surface_observed_all_frac")), v.surface_observed_all_frac);
    if (k < 2)
      EXPECT_DOUBLE_EQ(std::stod(col("direction_change_deg")), v.direction_change_deg);
    else
      EXPECT_EQ(col("direction_change_deg"), "");
    EXPECT_DOUBLE_EQ(std::stod(col("gain")), v.gain);
    EXPECT_DOUBLE_EQ(std::stod(col("cost")), v.cost);
    EXPECT_DOUBLE_EQ(std::stod(col("utility")), v.utility);
    EXPECT_DOUBLE_EQ(std::stod(col("t_critical_s")), 480.0);
    EXPECT_DOUBLE_EQ(std::stod(col("return_time_s")), v.return_time_s);
    EXPECT_DOUBLE_EQ(std::stod(col("margin_s")), v.margin_s);
    EXPECT_DOUBLE_EQ(std::stod(col("x_m")), v.pose.position_m.x());
    EXPECT_DOUBLE_EQ(std::stod(col("y_m")), -2.25);
    EXPECT_DOUBLE_EQ(std::stod(col("z_m")), v.pose.position_m.z());
    EXPECT_NEAR(std::stod(col("yaw_deg")), radToDeg(v.pose.yaw_rad), 1e-7);
    EXPECT_NEAR(std::stod(col("pitch_deg")), 45.0, 1e-9);
    EXPECT_EQ(std::stoi(col("candidates_sampled")), 100);
    EXPECT_EQ(std::stoi(col("candidates_reachable")), v.candidates_reachable);
    EXPECT_EQ(std::stoi(col("predicted_frames")), v.predicted_frames);
    EXPECT_EQ(col("time_cost_active"), k == 1 ? "1" : "0");
  }
}

TEST(MissionReport, WritesEveryFileWithTheDocumentedContent) {
  const TempDir dir("mission");
  const MissionResult r = threeViewMission();
  const VoxelGrid map = smallMap();
  writeMissionReport(r, "view_budget", map, 1.25, dir.str());

  const nlohmann::json s = nlohmann::json::parse(readFile(dir.file("summary.json")));
  EXPECT_EQ(s["status"], "view_budget");
  EXPECT_EQ(s["reason"], r.reason);
  EXPECT_EQ(s["views"], 3);
  EXPECT_DOUBLE_EQ(s["mission_time_s"].get<double>(), 80.25);
  EXPECT_DOUBLE_EQ(s["path_length_m"].get<double>(), 50.5);
  EXPECT_EQ(s["landed"], true);
  EXPECT_DOUBLE_EQ(s["landing_time_s"].get<double>(), 80.25);
  EXPECT_DOUBLE_EQ(s["t_critical_s"].get<double>(), 480.0);
  EXPECT_DOUBLE_EQ(s["final_global_uncertainty"].get<double>(), 0.75);
  EXPECT_DOUBLE_EQ(s["final_global_uncertainty_outside"].get<double>(), 0.1875);
  EXPECT_EQ(s["final_explored_voxels"], 180);
  EXPECT_TRUE(s["final_surface_observed_frac"].is_null());
  EXPECT_DOUBLE_EQ(s["final_surface_good_frac"].get<double>(), 0.375);
  // 32 voxels: 30 unknown (sigma_max^2), one free (0), one occupied (lambda_max 0.01 m^2).
  EXPECT_NEAR(s["map_global_uncertainty"].get<double>(), (30 * 1e7 + 0.01) / (32 * 1e7), 1e-12);
  EXPECT_EQ(s["map_explored_voxels"], 2);
  // Decision walls 0.1, 0.3, 0.2: median 0.2; p90 at rank 1.8 = 0.2 + 0.8 * 0.1.
  EXPECT_NEAR(s["decision_wall_median_s"].get<double>(), 0.2, 1e-12);
  EXPECT_NEAR(s["decision_wall_p90_s"].get<double>(), 0.28, 1e-12);
  EXPECT_DOUBLE_EQ(s["min_clearance_to_mesh_m"].get<double>(), 1.25);
  EXPECT_EQ(s["direction_changes"], 2);                                   // 90, 120 (last: none)
  EXPECT_DOUBLE_EQ(s["direction_change_below_100deg_frac"].get<double>(), 0.5);

  const nlohmann::ordered_json m = nlohmann::ordered_json::parse(readFile(dir.file("metrics.json")));
  ASSERT_TRUE(m.is_array());
  ASSERT_EQ(m.size(), 3u);
  const std::vector<std::string> header = split(kMetricsCsvHeader, ',');
  std::vector<std::string> keys;
  for (auto it = m[1].begin(); it != m[1].end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(keys, header);  // same keys, same order
  EXPECT_DOUBLE_EQ(m[1]["global_uncertainty"].get<double>(), 0.8);
  EXPECT_TRUE(m[1]["surface_observed_frac"].is_null());
  EXPECT_TRUE(m[2]["direction_change_deg"].is_null());
  EXPECT_EQ(m[1]["time_cost_active"], true);
  EXPECT_EQ(readFile(dir.file("metrics.csv")), metricsCsv(r));

  const std::vector<std::string> t = lines(readFile(dir.file("trajectory.csv")));
  ASSERT_EQ(t.size(), 6u);
  EXPECT_EQ(t[0], "t_s,x_m,y_m,z_m,yaw_deg,pitch_deg");
  EXPECT_EQ(t[3], "0.1000,1,1,2,90,45");
  const std::vector<std::string> vp = lines(readFile(dir.file("viewpoints.csv")));
  ASSERT_EQ(vp.size(), 4u);
  EXPECT_EQ(vp[0], t[0]);
  const std::vector<std::string> f = split(vp[2], ',');
  ASSERT_EQ(f.size(), 6u);
  EXPECT_DOUBLE_EQ(std::stod(f[0]), 25.0);
  EXPECT_DOUBLE_EQ(std::stod(f[1]), 3.0);
  EXPECT_NEAR(std::stod(f[4]), radToDeg(1.0), 1e-7);

  for (const char* name : {"uncertainty.svg", "explored.svg", "path_length.svg", "direction_histogram.svg",
                           "path_top.svg", "path_side.svg"})
    EXPECT_TRUE(wellFormed(dir.file(name))) << name;
  EXPECT_EQ(count(readFile(dir.file("uncertainty.svg")), "class=\"series\""), 1);
  EXPECT_EQ(count(readFile(dir.file("uncertainty.svg")), "<circle"), 3);
  EXPECT_EQ(count(readFile(dir.file("explored.svg")), "class=\"series\""), 1);
  EXPECT_EQ(count(readFile(dir.file("path_length.svg")), "class=\"series\""), 1);
  EXPECT_EQ(count(readFile(dir.file("direction_histogram.svg")), "class=\"bar\""), 10);
  for (const char* name : {"path_top.svg", "path_side.svg"}) {
    const std::string svg = readFile(dir.file(name));
    EXPECT_EQ(count(svg, "class=\"voxel\""), 1) << name;  // the one occupied voxel
    EXPECT_NE(svg.find("data-name=\"occupied, sigma &lt;= 0.1 m\""), std::string::npos) << name;
    EXPECT_EQ(count(svg, "class=\"track\""), 1) << name;
    EXPECT_EQ(count(svg, "class=\"markers\""), 2) << name;  // views, take-off
    EXPECT_EQ(count(svg, "class=\"legend-entry\""), 1 + 2 + kUncertaintyClasses) << name;
  }
}

MissionResult run(const std::vector<double>& u, const std::vector<double>& wall) {
  MissionResult r;
  for (std::size_t k = 0; k < u.size(); ++k)
    r.views.push_back(record(static_cast<int>(k + 1), u[k], static_cast<std::int64_t>(100 * (k + 1) + 10 * u.size()),
                             10.0 * static_cast<double>(k + 1) * static_cast<double>(u.size()), wall[k],
                             k == 0 ? 50.0 : 150.0));
  return r;
}

TEST(ComparisonReport, MeanAndStdPerViewOverTwoRuns) {
  // Run 1: u 0.9, 0.8; walls 0.5, 1.0 (cumulative 0.5, 1.5). Run 2: u 0.7; wall 1.5.
  const std::vector<ViewStats> s = perViewStats({run({0.9, 0.8}, {0.5, 1.0}), run({0.7}, {1.5})});
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].view, 1);
  EXPECT_EQ(s[0].runs, 2);
  EXPECT_NEAR(s[0].global_uncertainty_mean, 0.8, 1e-12);
  EXPECT_NEAR(s[0].global_uncertainty_std, std::sqrt(0.02), 1e-12);  // (0.1^2 + 0.1^2) / (2 - 1)
  EXPECT_NEAR(s[0].explored_voxels_mean, (120 + 110) / 2.0, 1e-12);
  EXPECT_NEAR(s[0].explored_voxels_std, std::sqrt(50.0), 1e-12);
  EXPECT_NEAR(s[0].path_length_m_mean, 15.0, 1e-12);                 // 20 and 10
  EXPECT_NEAR(s[0].decision_wall_s_mean, 1.0, 1e-12);
  EXPECT_NEAR(s[0].cumulative_decision_wall_s_std, std::sqrt(0.5), 1e-12);
  EXPECT_EQ(s[1].runs, 1);
  EXPECT_NEAR(s[1].global_uncertainty_mean, 0.8, 1e-12);
  EXPECT_TRUE(std::isnan(s[1].global_uncertainty_std));
  EXPECT_NEAR(s[1].cumulative_decision_wall_s_mean, 1.5, 1e-12);
}

TEST(ComparisonReport, WritesTablesFiguresAndSummary) {
  const TempDir dir("compare");
  std::vector<MethodRuns> methods = {
      {"expected_uncertainty", {run({0.9, 0.8}, {0.5, 1.0}), run({0.7}, {1.5})}},
      {"proximity_count", {run({0.95, 0.9, 0.85}, {2.0, 2.0, 2.0})}}};
  writeComparisonReport(methods, dir.str());

  const std::vector<std::string> l = lines(readFile(dir.file("expected_uncertainty_per_view.csv")));
  ASSERT_EQ(l.size(), 3u);
  const std::vector<std::string> h = split(l[0], ',');
  ASSERT_EQ(h.size(), 14u);
  EXPECT_EQ(h[0], "view");
  EXPECT_EQ(h[1], "runs");
  EXPECT_EQ(h[2], "global_uncertainty_mean");
  EXPECT_EQ(h[3], "global_uncertainty_std");
  const std::vector<std::string> r1 = split(l[1], ','), r2 = split(l[2], ',');
  ASSERT_EQ(r1.size(), 14u);
  ASSERT_EQ(r2.size(), 14u);
  EXPECT_EQ(r1[1], "2");
  EXPECT_NEAR(std::stod(r1[2]), 0.8, 1e-9);
  EXPECT_NEAR(std::stod(r1[3]), std::sqrt(0.02), 1e-9);
  EXPECT_EQ(r2[1], "1");
  EXPECT_EQ(r2[3], "");  // std of one run
  EXPECT_EQ(lines(readFile(dir.file("proximity_count_per_view.csv"))).size(), 4u);

  for (const char* name : {"fig7a_uncertainty.svg", "fig7b_explored.svg", "fig9a_path_length.svg",
                           "fig9b_uncertainty_vs_distance.svg", "fig10_uncertainty_vs_time.svg"}) {
    EXPECT_TRUE(wellFormed(dir.file(name))) << name;
    EXPECT_EQ(count(readFile(dir.file(name)), "class=\"series\""), 2) << name;
  }
  EXPECT_TRUE(wellFormed(dir.file("fig8_direction_histogram.svg")));
  EXPECT_EQ(count(readFile(dir.file("fig8_direction_histogram.svg")), "class=\"bar\""), 20);

  const std::string md = readFile(dir.file("summary.md"));
  // Walls 0.5, 1.0, 1.5: mean 1, sample std 0.5; final u 0.8 and 0.7, explored 220 and 110,
  // outside the building a quarter of u (0.2 and 0.175); path 40 and 10 m; direction changes 50,
  // 150, 50: two thirds below 100 deg.
  EXPECT_NE(md.find("| expected_uncertainty | 2 | 1.0000 | 0.5000 | 0.75000 | 0.18750 | 165 | 25.0 | 67 % |"),
            std::string::npos)
      << md;
  // One run: walls 2, 2, 2 (std 0); direction changes 50, 150, 150.
  EXPECT_NE(md.find("| proximity_count | 1 | 2.0000 | 0.0000 | 0.85000 | 0.21250 | 330 | 90.0 | 33 % |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("1.31 +/- 0.41 s"), std::string::npos);
  EXPECT_NE(md.find("80 %"), std::string::npos);
}

TEST(ComparisonReport, RejectsUnsafeOrDuplicateMethodNames) {
  const TempDir dir("compare_bad");
  try {
    writeComparisonReport({{"a/b", {}}}, dir.str());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "comparison report: method name 'a/b' must be non-empty and use only letters, digits, '_' and '-' "
                 "(it names files)");
  }
  EXPECT_THROW(writeComparisonReport({{"a", {}}, {"a", {}}}, dir.str()), InputError);
  EXPECT_FALSE(fs::exists(dir.str()));
}

}  // namespace
}  // namespace vantage::io
