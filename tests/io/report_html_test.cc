// io/report_html.h: the voxels the page draws and their cap, the page's data read back from
// report.html against the folder's own files, the live folder, and bad folders named with the
// file, field, value and rule. The page in a real browser: tests/browser/.
#include "io/report_html.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/config_io.h"
#include "io/map_io.h"
#include "io/plan_io.h"
#include "tests/io/export_test_plan.h"
#include "tests/io/temp_dir_test.h"

namespace vantage::io {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr float kOccupied = 2.0f, kFree = -2.0f;

// A 10 x 10 x 6 m box at 0.5 m (20 x 20 x 12 voxels) with the ground layer z = 0 at key z 0.
mission::Config smallConfig() {
  mission::Config c;
  c.mission.box.min_m = Eigen::Vector3d(-5, -5, 0);
  c.mission.box.max_m = Eigen::Vector3d(5, 5, 6);
  c.mission.start_m = Eigen::Vector3d(0, -12, 0);
  return c;
}

// Occupied voxels in the key block [lo, hi] (inclusive), free everywhere else below z key 10.
VoxelGrid blockMap(const mission::Config& c, const Eigen::Vector3i& lo, const Eigen::Vector3i& hi) {
  VoxelGrid g(c.mission.box, c.map);
  for (int z = 0; z < 10; ++z)
    for (int y = 0; y < g.ny(); ++y)
      for (int x = 0; x < g.nx(); ++x) {
        const bool in =
            x >= lo.x() && x <= hi.x() && y >= lo.y() && y <= hi.y() && z >= lo.z() && z <= hi.z();
        g.setLogOdds(g.index(x, y, z), in ? kOccupied : kFree);
      }
  return g;
}

// The page's data as it is inlined in report.html.
json pageData(const std::string& html_path) {
  const std::string html = readFile(html_path);
  const std::string open = "<script id=\"vantage-data\" type=\"application/json\">";
  const std::size_t a = html.find(open);
  EXPECT_NE(a, std::string::npos);
  const std::size_t b = html.find("</script>", a);
  return json::parse(html.substr(a + open.size(), b - a - open.size()));
}

int occurrences(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

class ReportHtmlTest : public test_support::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    three_ = (dir_ / "three").string();
    fs::create_directories(three_ + "/build");
    fs::create_directories(three_ + "/examples/js/controls");
    write("three/build/three.min.js", "var THREE = {}; THREE.REVISION=\"999\";");
    write("three/examples/js/controls/OrbitControls.js", "THREE.OrbitControls = function () {};");
  }

  // A simulate folder with a 4 x 4 x 4 block above the ground, a plan, two decisions'
  // candidates and a trajectory of 3 frames.
  std::string simulateFolder() {
    const std::string run = (dir_ / "sim").string();
    fs::create_directories(run + "/mission");
    const mission::Config c = smallConfig();
    writeConfig(c, run + "/run.yaml");
    saveMap(blockMap(c, {8, 8, 1}, {11, 11, 4}), run + "/map");
    savePlan(test::squarePlan(), run + "/mission");
    writeFileAtomic(
        run + "/summary.json",
        R"({"status": "view_budget", "reason": "the viewpoint budget of 3 views was reached",)"
        R"( "views": 3, "mission_time_s": 80.5, "path_length_m": 70.25, "final_global_uncertainty": null})");
    writeFileAtomic(
        run + "/trajectory.csv",
        "t_s,x_m,y_m,z_m,yaw_deg,pitch_deg\n0,0,-12,0,90,45\n1,0,-12,1,90,45\n2,1,-11,2,80,45\n");
    mission::CandidateSummary a, b, home;
    a.position_m = Eigen::Vector3d(1, 2, 3);
    a.gain = 10;
    a.utility = 0.5;
    b.position_m = Eigen::Vector3d(-1, 2, 3);
    b.gain = 4;
    b.utility = -0.25;
    home.position_m = c.mission.start_m;
    home.is_home = true;
    writeFileAtomic(run + "/candidates.csv", candidatesCsv({{1, {a, b}}, {2, {b, a, home}}}));
    writeFileAtomic(run + "/uncertainty.svg",
                    "<svg xmlns=\"http://www.w3.org/2000/svg\"><text>u</text></svg>");
    return run;
  }

  ReportOptions options() const {
    ReportOptions o;
    o.three_dir = three_;
    return o;
  }

  std::string three_;
};

TEST_F(ReportHtmlTest, SurfaceVoxelsAreTheBlocksShellAboveTheGround) {
  const mission::Config c = smallConfig();
  // A 4 x 4 x 4 block from the ground layer up (z keys 0..3): the ground layer's 16 voxels are
  // left out, and of the 48 above it the 2 x 2 x 2 core (z keys 1, 2) touches only occupied ones.
  const VoxelGrid g = blockMap(c, {8, 8, 0}, {11, 11, 3});
  ASSERT_EQ(g.groundLayer(), 0);
  const DrawnVoxels s = surfaceVoxels(g, 1000);
  EXPECT_EQ(s.total, 48 - 8);
  EXPECT_EQ(s.stride, 1);
  EXPECT_EQ(s.keys.size(), 40u);
  EXPECT_EQ(s.classes, std::vector<int>(40, 6));  // no surface estimate yet: sigma_max
  for (const Eigen::Vector3i& k : s.keys) EXPECT_GE(k.z(), 1);
  // Frontier: the unknown voxels from z key 10 up whose face neighbour below (z key 9) is free.
  const DrawnVoxels f = frontierVoxels(g, 1000000);
  EXPECT_EQ(f.total, 20 * 20);
  EXPECT_TRUE(f.classes.empty());
  for (const Eigen::Vector3i& k : f.keys) EXPECT_EQ(k.z(), 10);
}

TEST_F(ReportHtmlTest, BeyondTheCapEveryKthVoxelInIndexOrderIsDrawn) {
  const VoxelGrid g = blockMap(smallConfig(), {8, 8, 0}, {11, 11, 3});
  const DrawnVoxels all = surfaceVoxels(g, 1000);
  const DrawnVoxels capped = surfaceVoxels(g, 7);  // 40 voxels, at most 7: k = ceil(40 / 7) = 6
  EXPECT_EQ(capped.total, 40);
  EXPECT_EQ(capped.stride, 6);
  ASSERT_EQ(capped.keys.size(), 7u);  // ranks 0, 6, ..., 36
  for (std::size_t r = 0; r < capped.keys.size(); ++r) EXPECT_EQ(capped.keys[r], all.keys[6 * r]);
  EXPECT_EQ(surfaceVoxels(g, 40).stride, 1);
  EXPECT_EQ(surfaceVoxels(g, 39).keys.size(), 20u);  // k = 2
}

TEST_F(ReportHtmlTest, TheSimulatePageHoldsWhatTheFolderHolds) {
  const std::string run = simulateFolder();
  const ReportWritten w = writeReport(run, options());
  EXPECT_EQ(w.kind, "simulate");
  EXPECT_EQ(w.html_path, run + "/report.html");
  EXPECT_EQ(w.warning, "");
  EXPECT_EQ(w.html_bytes, static_cast<std::int64_t>(fs::file_size(w.html_path)));
  const json d = pageData(w.html_path);
  EXPECT_EQ(d["kind"], "simulate");
  EXPECT_FALSE(d["live"].get<bool>());
  EXPECT_EQ(d["three"]["revision"], "999");
  // The block from z key 1 to 4: 64 voxels, none in the ground layer, a 2 x 2 x 2 core.
  EXPECT_EQ(d["voxels"]["total"], 56);
  EXPECT_EQ(d["voxels"]["keys"].size(), 3u * 56u);
  EXPECT_EQ(w.surface_voxels_drawn, 56);
  EXPECT_GT(d["hull"]["triangles"].size(), 0u);
  // Waypoints and their timing from mission/plan.json.
  const mission::MissionPlan plan = test::squarePlan();
  ASSERT_EQ(d["waypoints"].size(), plan.waypoints.size());
  EXPECT_EQ(w.waypoints, static_cast<int>(plan.waypoints.size()));
  for (std::size_t i = 0; i < plan.waypoints.size(); ++i) {
    EXPECT_NEAR(d["waypoints"][i]["eta_s"].get<double>(), plan.waypoints[i].eta_s, 5e-4);
    EXPECT_NEAR(d["waypoints"][i]["margin_s"].get<double>(), plan.waypoints[i].margin_s, 5e-4);
  }
  // Two decisions, the newest with 3 candidates (the last one home).
  ASSERT_EQ(d["decisions"].size(), 2u);
  EXPECT_EQ(d["decisions"][1]["label"], "view 2");
  ASSERT_EQ(d["decisions"][1]["candidates"].size(), 3u);  // ranked by utility: a, home, b
  EXPECT_EQ(d["decisions"][1]["candidates"][0], json::parse("[1.0, 2.0, 3.0, 10.0, 0.5, 0]"));
  EXPECT_EQ(d["decisions"][1]["candidates"][1][5], 1);
  EXPECT_EQ(d["decisions"][1]["candidates"][2][4], -0.25);
  EXPECT_EQ(w.candidates, 3);
  // The flown path: the trajectory's 3 frames.
  ASSERT_EQ(d["paths"].size(), 1u);
  EXPECT_EQ(d["paths"][0]["points_m"], json::parse("[0, -12, 0, 0, -12, 1, 1, -11, 2]"));
  // The summary rows and the plot.
  EXPECT_EQ(d["summary"][0],
            json::parse(
                R"js(["status", "view_budget (the viewpoint budget of 3 views was reached)"])js"));
  EXPECT_EQ(d["summary"][2], json::parse(R"(["mission time", "80.5 s of 1200 s"])"));
  ASSERT_EQ(d["plots"].size(), 1u);
  EXPECT_EQ(d["plots"][0]["name"], "uncertainty.svg");
  // The five other plots are said to be missing; the voxel cap is stated.
  const std::string notes = d["notes"].dump();
  EXPECT_NE(notes.find("explored.svg is not in the folder."), std::string::npos);
  EXPECT_NE(notes.find("all 56 surface voxels are drawn (at most 200 000; beyond that every k-th "
                       "in index order)"),
            std::string::npos);
  // Atomic: no temporary is left.
  for (const auto& e : fs::directory_iterator(run))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

TEST_F(ReportHtmlTest, APageWrittenIntoAnOutputSetJoinsItsList) {
  const std::string run = simulateFolder();
  writeFileAtomic(run + "/.vantage_outputs", "summary.json\nrun.yaml\n");
  writeReport(run, options());
  writeReport(run, options());
  EXPECT_EQ(readFile(run + "/.vantage_outputs"), "summary.json\nrun.yaml\nreport.html\n");
}

TEST_F(ReportHtmlTest, TheCapIsStatedOnThePage) {
  const std::string run = simulateFolder();
  ReportOptions o = options();
  o.max_surface_voxels = 10;  // 56 voxels: k = 6, 10 drawn
  const ReportWritten w = writeReport(run, o);
  const json d = pageData(w.html_path);
  EXPECT_EQ(d["voxels"]["stride"], 6);
  EXPECT_EQ(d["voxels"]["keys"].size(), 3u * 10u);
  EXPECT_NE(
      d["notes"].dump().find(
          "10 of the 56 surface voxels are drawn: every 6-th in index order, k = ceil(56 / 10), "
          "to draw at most 10"),
      std::string::npos);
}

TEST_F(ReportHtmlTest, NothingInTheDataEndsAScriptEarly) {
  const std::string run = simulateFolder();
  const std::string svg = "<svg><!--<script><text></script><script>alert(1)</script></text></svg>";
  writeFileAtomic(run + "/uncertainty.svg", svg);
  const ReportWritten w = writeReport(run, options());
  const std::string html = readFile(w.html_path);
  EXPECT_EQ(occurrences(html, "<script"), 4);  // the error trap, the data, three.js, the page
  EXPECT_EQ(occurrences(html, "</script>"), 4);
  EXPECT_EQ(html.find("<!--<script>"), std::string::npos);
  EXPECT_EQ(pageData(w.html_path)["plots"][0]["svg"], svg);
}

TEST_F(ReportHtmlTest, WithoutThreeJsThePageSaysSoAndKeepsTheRest) {
  const std::string run = simulateFolder();
  ReportOptions o = options();
  o.three_dir = (dir_ / "no_three").string();
  o.shown_dir = "out/sim";
  const ReportWritten w = writeReport(run, o);
  const std::string expected =
      "report.html has no 3-D view: " + o.three_dir +
      "/build/three.min.js is missing (Debian's libjs-three: apt-get install "
      "libjs-three, or make deps; then vantage report out/sim)";
  EXPECT_EQ(w.warning, expected);
  const json d = pageData(w.html_path);
  EXPECT_FALSE(d["three"]["available"].get<bool>());
  EXPECT_EQ(d["three"]["message"], expected);
  EXPECT_EQ(d["voxels"]["total"], 56);  // the data is all there
  EXPECT_EQ(readFile(w.html_path).find("THREE.REVISION"), std::string::npos);
}

TEST_F(ReportHtmlTest, BadFoldersAreNamedWithTheFileFieldValueAndRule) {
  const std::string empty = (dir_ / "empty").string();
  fs::create_directories(empty);
  EXPECT_EQ(errorOf([&] { writeReport(empty, options()); }),
            empty +
                ": not a Vantage output folder: it holds none of summary.json (simulate), "
                "plan.json (plan, next "
                "--out), frames.csv (a live --report folder) or summary.md with runs/ (compare)");
  EXPECT_EQ(errorOf([&] { writeReport((dir_ / "nowhere").string(), options()); }),
            (dir_ / "nowhere").string() + ": no such folder");

  const std::string run = simulateFolder();
  fs::remove(run + "/run.yaml");
  EXPECT_EQ(errorOf([&] { writeReport(run, options()); }),
            run +
                "/run.yaml: missing: the effective configuration of the run (box, start, hull "
                "options) is needed");
  writeConfig(smallConfig(), run + "/run.yaml");

  writeFileAtomic(run + "/candidates.csv",
                  std::string(kCandidatesCsvHeader) + "\n1,1,2,3,10,0.5,0\n1,1,2,3,x4,0.5,0\n");
  EXPECT_EQ(errorOf([&] { writeReport(run, options()); }),
            run + "/candidates.csv:3: gain = 'x4': must be a finite number");
  writeFileAtomic(run + "/candidates.csv",
                  std::string(kCandidatesCsvHeader) + "\n2,1,2,3,10,0.5,0\n1,1,2,3,4,0.5,0\n");
  EXPECT_EQ(
      errorOf([&] { writeReport(run, options()); }),
      run + "/candidates.csv:3: decision = '1': must not decrease (rows are grouped by decision)");
  writeFileAtomic(run + "/candidates.csv",
                  std::string(kCandidatesCsvHeader) + "\n1,1,2,3,10,0.5,yes\n");
  EXPECT_EQ(errorOf([&] { writeReport(run, options()); }),
            run + "/candidates.csv:2: is_home = 'yes': must be 0 or 1");
  writeFileAtomic(run + "/candidates.csv", "decision,x,y,z\n");
  EXPECT_EQ(errorOf([&] { writeReport(run, options()); }),
            run +
                "/candidates.csv:1: header 'decision,x,y,z': must be "
                "'decision,x_m,y_m,z_m,gain,utility,is_home'");
  fs::remove(run + "/candidates.csv");

  writeFileAtomic(run + "/trajectory.csv", "t_s,x_m,y_m,z_m,yaw_deg,pitch_deg\n0,0,-12\n");
  EXPECT_EQ(errorOf([&] { writeReport(run, options()); }),
            run + "/trajectory.csv:2: 3 fields: must be 6, as in the header");
  fs::remove(run + "/trajectory.csv");
  EXPECT_EQ(errorOf([&] { writeReport(run, options()); }),
            run + "/trajectory.csv: missing: the flown path of the run");

  writeFileAtomic(run + "/summary.json",
                  R"({"status": "view_budget", "reason": "", "views": "three"})");
  EXPECT_EQ(errorOf([&] { writeReport(run, options()); }),
            run + "/summary.json: field views = \"three\": must be an integer");
  writeFileAtomic(run + "/summary.json", R"({"status": "view_budget", "views": 3})");
  EXPECT_EQ(errorOf([&] { writeReport(run, options()); }),
            run + "/summary.json: field reason is missing");
  writeFileAtomic(run + "/summary.json", "{");
  EXPECT_EQ(errorOf([&] {
              writeReport(run, options());
            }).rfind(run + "/summary.json: not valid JSON: ", 0),
            0u);
}

TEST_F(ReportHtmlTest, APlanFolderWithoutAMapSaysHowToDrawOne) {
  const std::string plan_dir = (dir_ / "plan").string();
  savePlan(test::squarePlan(), plan_dir);
  writeConfig(smallConfig(), plan_dir + "/run.yaml");
  const ReportWritten w = writeReport(plan_dir, options());
  EXPECT_EQ(w.kind, "plan");
  const json d = pageData(w.html_path);
  EXPECT_TRUE(d["voxels"].is_null());
  EXPECT_TRUE(d["hull"].is_null());
  EXPECT_EQ(d["waypoints"].size(), test::squarePlan().waypoints.size());
  EXPECT_EQ(d["geofence"]["polygon_m"].size(), test::squarePlan().geofence_m.size());
  EXPECT_NE(
      d["notes"].dump().find(
          "No map is drawn: the folder holds no map (vantage report DIR --map MAP draws one)."),
      std::string::npos);
  // With the map given, it is drawn.
  const VoxelGrid map = blockMap(smallConfig(), {8, 8, 1}, {11, 11, 4});
  ReportOptions o = options();
  o.map = &map;
  o.map_name = "flight/map";
  EXPECT_EQ(pageData(writeReport(plan_dir, o).html_path)["voxels"]["total"], 56);
}

TEST_F(ReportHtmlTest, TheLiveFolderKeepsTheFramesAndTheNewestDecision) {
  const std::string live = (dir_ / "live").string();
  const mission::Config c = smallConfig();
  const VoxelGrid map = blockMap(c, {8, 8, 1}, {11, 11, 4});
  appendLiveFrames(live, {{0, -12, 3}, {1, -11, 3}}, c);
  appendLiveFrames(live, {{2, -10, 3}}, c);
  EXPECT_EQ(readFile(live + "/frames.csv"),
            "frame,x_m,y_m,z_m\n1,0.0000,-12.0000,3.0000\n2,1.0000,-11.0000,3.0000\n"
            "3,2.0000,-10.0000,3.0000\n");
  LiveDecision decision;
  decision.reply_json =
      R"({"status": "ok", "reason": "", "candidates_valid": 2, "candidates_sampled": 30,)"
      R"( "t_critical_s": 900, "time_cost_active": false, "decision_wall_s": 0.5,)"
      R"( "return_path_m": [[2, -10, 3], [0, -12, 3], [0, -12, 0]], "views": []})";
  decision.vehicle_m = Eigen::Vector3d(2, -10, 3);
  decision.elapsed_s = 60;
  decision.candidates.resize(2);
  decision.has_remaining = true;
  decision.remaining = test::squarePlan();
  writeLiveDecision(live, decision, c);
  ReportOptions o = options();
  o.map = &map;
  o.refresh_s = 1.5;
  const ReportWritten w = writeReport(live, o);
  EXPECT_EQ(w.kind, "live");
  const json d = pageData(w.html_path);
  EXPECT_TRUE(d["live"].get<bool>());
  EXPECT_EQ(d["refresh_s"], 1.5);
  ASSERT_EQ(d["paths"].size(), 2u);  // the return from the vehicle, the frames' origins
  EXPECT_EQ(d["paths"][0]["name"], "planned return from the vehicle");
  EXPECT_EQ(d["paths"][1]["points_m"].size(), 9u);
  EXPECT_EQ(d["vehicle_m"], json::parse("[2, -10, 3]"));
  EXPECT_EQ(d["waypoints"].size(), test::squarePlan().waypoints.size());
  EXPECT_EQ(d["decisions"][0]["candidates"].size(), 2u);
  // report_data.js carries the same data for the open page to reload.
  const std::string js = readFile(live + "/report_data.js");
  const std::string head = "vantageReportUpdate(";
  ASSERT_EQ(js.rfind(head, 0), 0u);
  EXPECT_EQ(json::parse(js.substr(head.size(), js.rfind(");") - head.size())), d);
  // A decision without a remaining mission removes the previous one's plan.
  decision.has_remaining = false;
  decision.remaining_note = "none: no return";
  writeLiveDecision(live, decision, c);
  EXPECT_FALSE(fs::exists(live + "/plan.json"));
  EXPECT_FALSE(fs::exists(live + "/timeline.csv"));
  const json e = pageData(writeReport(live, o).html_path);
  EXPECT_TRUE(e["waypoints"].empty());
  EXPECT_NE(e["summary"].dump().find("[\"remaining mission\",\"none: no return\"]"),
            std::string::npos);
  EXPECT_GT(e["generated_ms"].get<std::int64_t>() + 1, d["generated_ms"].get<std::int64_t>());
}

}  // namespace
}  // namespace vantage::io
