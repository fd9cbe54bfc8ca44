// vantage simulate and compare end to end on a bundled scene, at low resolution so they run fast.
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include "tests/cli/replan_test_support.h"
#include "tests/cli/run_vantage.h"

namespace {


std::vector<std::vector<std::string>> csv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string c; std::getline(s, c, ',');) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    rows.push_back(cells);
  }
  return rows;
}

double num(const std::string& cell) { return cell.empty() ? NAN : std::stod(cell); }

// Small but complete: 3 views, 32 px frames at 2 Hz, 30 candidates, 16 x 16 rays (the default
// balance does not depend on the ray count).
const std::string kSmall =
    "--scene gz_house_1 --size 32 --frame-rate 2 --candidates 30 --rays 16 --seed 7 -q --config " + std::string(VANTAGE_TEST_DATA_DIR) + "/small_sim.yaml";

TEST(SimulateCommand, WritesEveryOutputWithTheDocumentedColumns) {
  const std::string dir = testing::TempDir() + "/sim_a";
  const Outcome r = runVantage("simulate " + kSmall + " --views 3 --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto m = csv(dir + "/metrics.csv");
  ASSERT_GE(m.size(), 3u) << r.out;  // header + at least 2 views
  const std::vector<std::string> required = {
      "view", "mission_time_s", "decision_wall_s", "decision_cpu_s", "path_length_m",
      "global_uncertainty", "explored_voxels", "surface_observed_frac", "surface_good_frac",
      "direction_change_deg", "gain", "cost", "utility", "t_critical_s", "return_time_s", "margin_s",
      "global_uncertainty_outside"};
  std::vector<int> col;
  for (const auto& name : required) {
    int c = -1;
    for (std::size_t i = 0; i < m[0].size(); ++i)
      if (m[0][i] == name) c = static_cast<int>(i);
    ASSERT_GE(c, 0) << name;
    col.push_back(c);
  }
  for (std::size_t i = 2; i < m.size(); ++i) {
    ASSERT_EQ(m[i].size(), m[0].size());
    // Explored voxels never decrease; the uncertainty may rise only where voxels believed free
    // turn out occupied (each at most sigma_max^2, i.e. 1/N of the measure): bound it by 1 %.
    EXPECT_GE(num(m[i][col[6]]), num(m[i - 1][col[6]]));
    EXPECT_LE(num(m[i][col[5]]), num(m[i - 1][col[5]]) + 0.01);
    EXPECT_GE(num(m[i][col[4]]), num(m[i - 1][col[4]]));  // path length accumulates
  }
  // The house's inside (the voxels its surface encloses, 4 435 of the box's 28 560) stays mostly
  // unknown after 3 views from outside: the uncertainty outside it is well below the whole.
  for (std::size_t i = 1; i < m.size(); ++i) {
    EXPECT_GT(num(m[i][col[16]]), 0.0);
    EXPECT_LT(num(m[i][col[16]]), num(m[i][col[5]]) - 0.05);
  }
  EXPECT_LT(num(m.back()[col[5]]), 1.0);
  EXPECT_GT(num(m.back()[col[7]]), 0.05);  // some of the house's surface was observed

  for (const std::string f : {"trajectory.csv", "viewpoints.csv"}) {
    const auto t = csv(dir + "/" + f);
    ASSERT_GE(t.size(), 2u) << f;
    EXPECT_EQ(t[0], (std::vector<std::string>{"t_s", "x_m", "y_m", "z_m", "yaw_deg", "pitch_deg"}));
  }
  std::ifstream sj(dir + "/summary.json");
  const nlohmann::json summary = nlohmann::json::parse(sj);
  EXPECT_EQ(summary.at("views").get<int>(), static_cast<int>(m.size()) - 1);
  EXPECT_TRUE(summary.at("landed").get<bool>());
  // Safety: the flown path never came closer to the mesh itself than the 1 m clearance.
  EXPECT_GE(summary.at("min_clearance_to_mesh_m").get<double>(), 1.0);
  std::ifstream mj(dir + "/metrics.json");
  EXPECT_EQ(nlohmann::json::parse(mj).size(), m.size() - 1);
  for (const std::string f : {"run.yaml", "scene.json", "map.ot", "map.vmap", "map.bt", "uncertainty.svg",
                              "explored.svg", "path_length.svg", "direction_histogram.svg",
                              "path_top.svg", "path_side.svg", "mission/mission.plan",
                              "mission/mission.waypoints", "mission/mission.kml", "mission/geo.txt",
                              "mission/colmap_images.txt", "mission/camera_poses.csv"}) {
    std::ifstream in(dir + "/" + f);
    EXPECT_TRUE(in.good()) << f;
  }
  // run.yaml replays: it is a valid mission file.
  EXPECT_EQ(runVantage("config --check " + dir + "/run.yaml").code, 0);
}

// The surface rule (docs/model.md 19): seen surface is not carved free by later grazing rays, so
// the observed share of the surface never falls more than 1 % below its peak during a run
// (before the rule it fell from 59.2 % to 57.0 % at the third view of a 128 px gz_house_1 run,
// and ended 2 % below its peak).
TEST(SimulateCommand, TheObservedSurfaceNeverFallsBelowItsPeak) {
  const std::string dir = testing::TempDir() + "/sim_peak";
  const Outcome r = runVantage("simulate --scene gz_house_1 --size 96 --frame-rate 4 --candidates 30 --rays 16 "
                               "--seed 3 -q --config " + std::string(VANTAGE_TEST_DATA_DIR) +
                               "/small_sim.yaml --views 12 --time-limit 3000 --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto m = csv(dir + "/metrics.csv");
  int col = -1;
  for (std::size_t i = 0; i < m[0].size(); ++i)
    if (m[0][i] == "surface_observed_frac") col = static_cast<int>(i);
  ASSERT_GE(col, 0);
  ASSERT_GE(m.size(), 9u) << r.out;
  double peak = 0;
  for (std::size_t i = 1; i < m.size(); ++i) {
    const double observed = num(m[i][col]);
    peak = std::max(peak, observed);
    EXPECT_GE(observed, 0.99 * peak) << "view " << m[i][0];
  }
  EXPECT_GT(peak, 0.3);
}

// Two threads score the candidates and render the flight's frames ahead
// (SimulatedSensor::setRenderAhead); one does neither: the same mission and the same map.
TEST(SimulateCommand, SameSeedSameMetricsApartFromTiming) {
  const std::string a = testing::TempDir() + "/sim_s1", b = testing::TempDir() + "/sim_s2";
  ASSERT_EQ(runVantage("simulate " + kSmall + " --views 3 --threads 2 --out " + a).code, 0);
  ASSERT_EQ(runVantage("simulate " + kSmall + " --views 3 --threads 1 --out " + b).code, 0);
  const auto ma = csv(a + "/metrics.csv"), mb = csv(b + "/metrics.csv");
  ASSERT_EQ(ma.size(), mb.size());
  for (std::size_t i = 0; i < ma.size(); ++i) {
    ASSERT_EQ(ma[i].size(), mb[i].size());
    for (std::size_t c = 0; c < ma[i].size(); ++c) {
      if (ma[0][c] == "decision_wall_s" || ma[0][c] == "decision_cpu_s") continue;
      EXPECT_EQ(ma[i][c], mb[i][c]) << ma[0][c] << " row " << i;
    }
  }
  const std::string map_a = replan_test::readBytes(a + "/map.vmap");
  EXPECT_GT(map_a.size(), 1000u);
  EXPECT_TRUE(map_a == replan_test::readBytes(b + "/map.vmap"));
}

TEST(SimulateCommand, ShortTimeLimitReturnsHomeBeforeTheLimit) {
  const std::string dir = testing::TempDir() + "/sim_t";
  const Outcome r = runVantage("simulate " + kSmall + " --views 40 --time-limit 90 --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream sj(dir + "/summary.json");
  const nlohmann::json s = nlohmann::json::parse(sj);
  EXPECT_EQ(s.at("status").get<std::string>(), "returned_home") << s.dump();
  EXPECT_TRUE(s.at("landed").get<bool>());
  EXPECT_LE(s.at("landing_time_s").get<double>(), 90.0);
}

// The time-shaped return (MODEL 6): T(t) latches at t_critical = t_max - t_return - t_reserve -
// t_lead while candidates remain, the start is then chosen as a candidate, and the vehicle lands
// before the limit. Without the time cost the same run never latches: the guarantee ends it.
// (300 s leaves three views after t_critical for the slopes below; at 240 s, since the no-return
// rule of docs/model.md 27, the run explored in fewer views and only two came after it.)
TEST(SimulateCommand, TheTimeCostEngagesAndTheStartIsChosen) {
  const double limit_s = 300, reserve_s = 30, lead_s = 0.2 * limit_s;
  const std::string on = testing::TempDir() + "/sim_tc_on", off = testing::TempDir() + "/sim_tc_off";
  Outcome r = runVantage("simulate " + kSmall + " --views 40 --time-limit 300 --out " + on);
  ASSERT_EQ(r.code, 0) << r.out;
  r = runVantage("simulate " + kSmall + " --views 40 --time-limit 300 --no-time-cost --out " + off);
  ASSERT_EQ(r.code, 0) << r.out;
  auto summary = [](const std::string& dir) {
    std::ifstream in(dir + "/summary.json");
    return nlohmann::json::parse(in);
  };
  const nlohmann::json a = summary(on), b = summary(off);
  EXPECT_EQ(a.at("status"), "returned_home") << a.dump();
  EXPECT_EQ(a.at("return_trigger"), "home_candidate") << a.dump();
  EXPECT_TRUE(a.at("landed").get<bool>());
  EXPECT_LE(a.at("landing_time_s").get<double>(), limit_s);
  const double t_critical = a.at("t_critical_s").get<double>();
  EXPECT_LE(t_critical, limit_s - reserve_s - lead_s);  // t_return > 0
  // t_critical is a decision time: the time of a view, or the start of the mission.
  const auto m = csv(on + "/metrics.csv");
  bool at_a_view = false;
  for (std::size_t i = 1; i < m.size(); ++i) at_a_view = at_a_view || std::abs(num(m[i][1]) - t_critical) < 1e-3;
  EXPECT_TRUE(at_a_view) << t_critical;
  // The landing comes after the return from there: at least the distance to the start at 1 m/s.
  EXPECT_GT(a.at("landing_time_s").get<double>(), t_critical);
  // From t_critical on the views come nearer the start and lower (MODEL 6, docs/model.md 24). The
  // measure: the least-squares slope over mission time of the distance to the start (the first
  // row of trajectory.csv) and of the altitude, over the view at t_critical and the views after
  // it, is negative; and the last view is nearer and lower than the one at t_critical.
  const auto header = m[0];
  auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::size_t ct = column("mission_time_s"), cx = column("x_m"), cy = column("y_m"), cz = column("z_m");
  ASSERT_LT(cz, header.size());
  const auto traj = csv(on + "/trajectory.csv");
  const std::array<double, 3> start{num(traj[1][1]), num(traj[1][2]), num(traj[1][3])};
  std::vector<double> t, from_start, altitude;
  for (std::size_t i = 1; i < m.size(); ++i) {
    if (num(m[i][ct]) < t_critical - 1e-3) continue;
    t.push_back(num(m[i][ct]));
    from_start.push_back(std::hypot(num(m[i][cx]) - start[0], num(m[i][cy]) - start[1], num(m[i][cz]) - start[2]));
    altitude.push_back(num(m[i][cz]));
  }
  ASSERT_GE(t.size(), 3u) << "views from t_critical on";
  auto slope = [&](const std::vector<double>& y) {
    double mt = 0, my = 0;
    for (std::size_t i = 0; i < t.size(); ++i) mt += t[i] / t.size(), my += y[i] / t.size();
    double num_ = 0, den = 0;
    for (std::size_t i = 0; i < t.size(); ++i) num_ += (t[i] - mt) * (y[i] - my), den += (t[i] - mt) * (t[i] - mt);
    return num_ / den;
  };
  EXPECT_LT(slope(from_start), 0.0);
  EXPECT_LT(slope(altitude), 0.0);
  EXPECT_LT(from_start.back(), from_start.front());
  EXPECT_LT(altitude.back(), altitude.front());

  EXPECT_EQ(b.at("return_trigger"), "guarantee") << b.dump();
  EXPECT_DOUBLE_EQ(b.at("t_critical_s").get<double>(), limit_s);
  EXPECT_EQ(b.at("time_cost_views").get<int>(), 0);
  EXPECT_TRUE(b.at("landed").get<bool>());
  EXPECT_NE(a.at("views").get<int>(), b.at("views").get<int>());
}

// A start inside a closed structure (a 10 m cube, start at its centre) is a configuration
// error, found before anything is written.
TEST(SimulateCommand, AStartInsideAClosedStructureIsRefused) {
  const std::string dir = testing::TempDir() + "/sim_inside";
  const Outcome r = runVantage("simulate --scene " + std::string(VANTAGE_TEST_DATA_DIR) +
                               "/unit_cube.ply --mesh-scale 10 --start 0,0 -q --out " + dir);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("inside (or under) a closed structure"), std::string::npos) << r.out;
  std::ifstream probe(dir + "/run.yaml");
  EXPECT_FALSE(probe.good());
}

// A box that cuts through the house: simulate warns, naming the faces crossed, and still runs.
// One quick view of gz_house_1 (`box` empty: the default box) into TempDir()/name.
Outcome oneQuickView(const std::string& box, const std::string& name) {
  return runVantage("simulate --scene gz_house_1" + (box.empty() ? std::string() : " --box " + box) +
                    " --views 1 --size 32 --frame-rate 2 --candidates 20 --rays 16 -q --out " + testing::TempDir() +
                    "/" + name);
}

TEST(SimulateCommand, WarnsWhenTheSceneReachesBeyondTheBox) {
  const Outcome r = oneQuickView("-4,-4,0,4,4,12", "sim_beyond");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("warning: the structure reaches beyond the box: west (x min) by "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("grow the box"), std::string::npos) << r.out;
  const Outcome inside = oneQuickView("", "sim_beyond_default");
  EXPECT_EQ(inside.code, 0) << inside.out;
  EXPECT_EQ(inside.out.find("reaches beyond the box"), std::string::npos) << inside.out;
  EXPECT_EQ(inside.out.find("above the structure's"), std::string::npos) << inside.out;  // extents + 2 m
}

// A box far taller than the house (the paper's 25 m over a 7.7 m roof): the operator is told that
// the hull's top sees nothing within the camera's range, and which top avoids it.
TEST(SimulateCommand, WarnsWhenTheBoxTopIsOutOfTheCamerasReach) {
  const Outcome r = oneQuickView("-14.5,-16,0,14.5,16,25", "sim_tall");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("warning: the box's top (z = 25.00 m) is "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("a box top of at most "), std::string::npos) << r.out;
}

// docs/model.md 27, end to end, in that tall box: with MODEL 5's gain (gain.no_return_frames: 0)
// the second view goes back up into the empty air and adds nothing to the map; with the default
// rule the sky the first view saw through is expected empty, the second view adds to the map and
// after six views more of the visible surface is observed.
TEST(SimulateCommand, ATallBoxIsExploredDownToTheStructure) {
  const std::string on = testing::TempDir() + "/sim_nr_on", off = testing::TempDir() + "/sim_nr_off";
  const std::string model5 = testing::TempDir() + "/model5.yaml";
  {
    std::ifstream in(std::string(VANTAGE_TEST_DATA_DIR) + "/small_sim.yaml");
    std::stringstream yaml;
    yaml << in.rdbuf();
    std::string text = yaml.str();
    const std::string key = "  balance: per_decision\n";
    ASSERT_NE(text.find(key), std::string::npos);
    text.insert(text.find(key) + key.size(), "  no_return_frames: 0\n");
    std::ofstream(model5) << text;
  }
  const std::string tall = " --views 6 --box -14.5,-16,0,14.5,16,25";
  ASSERT_EQ(runVantage("simulate " + kSmall + tall + " --out " + on).code, 0);
  const std::string small_model5 = kSmall.substr(0, kSmall.rfind("--config ")) + "--config " + model5;
  const Outcome r = runVantage("simulate " + small_model5 + tall + " --out " + off);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto a = csv(on + "/metrics.csv"), b = csv(off + "/metrics.csv");
  ASSERT_EQ(a.size(), 7u);
  ASSERT_EQ(b.size(), 7u);
  const auto& header = a[0];
  const std::size_t explored = std::find(header.begin(), header.end(), "explored_voxels") - header.begin(),
                    observed = std::find(header.begin(), header.end(), "surface_observed_frac") - header.begin();
  ASSERT_LT(observed, header.size());
  EXPECT_EQ(num(b[2][explored]), num(b[1][explored])) << "MODEL 5: the second view adds nothing";
  EXPECT_GT(num(a[2][explored]), num(a[1][explored]));
  EXPECT_GT(num(a[6][observed]), num(b[6][observed]) + 0.1);
}

TEST(SimulateCommand, BadSceneAndBadFlags) {
  EXPECT_EQ(runVantage("simulate --scene no_such_scene --out /tmp/x").code, 3);
  EXPECT_EQ(runVantage("simulate --scene gz_house_1 --time-limit -5 --out /tmp/x").code, 2);
  EXPECT_EQ(runVantage("simulate --scene gz_house_1 --method nope --out /tmp/x").code, 2);
  EXPECT_EQ(runVantage("simulate --scene gz_house_1 --mesh-up x --out /tmp/x").code, 2);
  EXPECT_EQ(runVantage("simulate --scene gz_house_1 --mesh-up y --out /tmp/x").code, 2);  // bundled
  EXPECT_EQ(runVantage("simulate --scene gz_house_1 --box 1e5,0,0,1.0001e5,10,10 --out /tmp/x").code, 2);
}

TEST(CompareCommand, TwoMethodsOneStartWritesTablesAndFigures) {
  const std::string dir = testing::TempDir() + "/cmp";
  const Outcome r = runVantage(
      "compare --scene gz_house_1 --methods expected_uncertainty,proximity_count --starts 1 "
      "--views 2 --size 32 --frame-rate 2 --candidates 20 --rays 16 --config " +
      std::string(VANTAGE_TEST_DATA_DIR) + "/small_sim.yaml --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  for (const std::string f : {"expected_uncertainty_per_view.csv", "proximity_count_per_view.csv",
                              "fig7a_uncertainty.svg", "fig8_direction_histogram.svg",
                              "fig10_uncertainty_vs_time.svg", "summary.md"}) {
    std::ifstream in(dir + "/" + f);
    EXPECT_TRUE(in.good()) << f;
  }
}

// README: "a failure or a kill leaves the previous set". A simulate killed mid-mission, with two
// threads (the flight's frames rendered ahead on the second), leaves the folder's previous run
// as it was, and the next run into it completes.
TEST(SimulateCommand, AKillMidFlightLeavesThePreviousSet) {
  const std::string dir = testing::TempDir() + "/sim_kill";
  ASSERT_EQ(runVantage("simulate " + kSmall + " --views 2 --out " + dir).code, 0);
  const std::string summary = replan_test::readBytes(dir + "/summary.json");
  const std::string metrics = replan_test::readBytes(dir + "/metrics.csv");
  ASSERT_FALSE(summary.empty());
  // 128 px at 20 Hz and 40 views: far longer than the 3 s it is given.
  const Outcome killed = runProgram(
      "timeout",
      "-s KILL 3 " + std::string(VANTAGE_BINARY) +
          " simulate --scene gz_house_1 --size 128 --views 40 --threads 2 -q --out " + dir,
      "");
  EXPECT_EQ(killed.code, 137) << killed.out;  // timeout's code for a child it killed
  EXPECT_EQ(replan_test::readBytes(dir + "/summary.json"), summary);
  EXPECT_EQ(replan_test::readBytes(dir + "/metrics.csv"), metrics);
  EXPECT_EQ(runVantage("simulate " + kSmall + " --views 2 --threads 2 --out " + dir).code, 0);
  EXPECT_EQ(replan_test::readBytes(dir + "/summary.json").empty(), false);
}

// compare runs each run on one thread (--jobs of them at once): it has no --threads to ignore.
TEST(CompareCommand, HasNoThreadsOptionOnlyJobs) {
  const Outcome r =
      runVantage("compare --scene gz_house_1 --threads 2 --out " + testing::TempDir() + "/cmp_t");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--threads"), std::string::npos) << r.out;
  const Outcome help = runVantage("compare --help");
  EXPECT_EQ(help.code, 0);
  EXPECT_EQ(help.out.find("--threads"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("--jobs"), std::string::npos) << help.out;
}

// compare flies MODEL's 1 m/s (the paper's protocol) unless told otherwise; simulate flies the
// operator default, 5 m/s (docs/model.md 25). Each run's run.yaml says which.
TEST(CompareCommand, FliesModelsSpeedUnlessTold) {
  const std::string dir = testing::TempDir() + "/cmp_speed";
  const std::string small = "--scene gz_house_1 --methods expected_uncertainty --starts 1 --views 1 --size 32 "
                            "--frame-rate 2 --candidates 20 --rays 16";
  auto speedIn = [](const std::string& yaml) {
    std::ifstream in(yaml);
    for (std::string line; std::getline(in, line);)
      if (const auto at = line.find("cruise_speed_mps: "); at != std::string::npos)
        return std::stod(line.substr(at + 18));
    return std::nan("");
  };
  Outcome r = runVantage("compare " + small + " --out " + dir + "/a");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("compare: 1/1 runs done"), std::string::npos) << r.out;  // progress
  EXPECT_EQ(speedIn(dir + "/a/runs/expected_uncertainty/start_1/run.yaml"), 1.0);
  r = runVantage("compare " + small + " --cruise-speed 3 -q --out " + dir + "/b");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.find("compare: 1/1 runs done"), std::string::npos) << r.out;  // --quiet
  EXPECT_EQ(r.out.find(" done."), std::string::npos) << r.out;
  EXPECT_EQ(speedIn(dir + "/b/runs/expected_uncertainty/start_1/run.yaml"), 3.0);
  r = runVantage("simulate --scene gz_house_1 --views 1 --size 32 --frame-rate 2 --candidates 20 --rays 16 -q --out " +
                 dir + "/s");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(speedIn(dir + "/s/run.yaml"), 5.0);
  // --quiet: nothing but the result lines, no library's debug line either (OctoMap's writeBinary
  // printed " done." on stderr).
  EXPECT_EQ(r.out.find("done"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.rfind("status: ", 0), 0u) << r.out;
}

}  // namespace
