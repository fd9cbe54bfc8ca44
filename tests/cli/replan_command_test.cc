// vantage plan, integrate, next and session run as an operator would: outputs, exit codes and
// the exact messages of the bad-input cases.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/voxel_grid.h"
#include "io/frame_io.h"
#include "io/geodetic.h"
#include "io/map_io.h"
#include "io/pcd_io.h"
#include "tests/cli/replan_test_support.h"
#include "tests/cli/run_vantage.h"

namespace fs = std::filesystem;

namespace {

using namespace replan_test;

// The example home near Bonn, written out: plan and next --out need the file's own home:.
const char* kExampleHome = "home:\n  latitude_deg: 50.7260\n  longitude_deg: 7.0863\n  altitude_amsl_m: 60.0\n";

nlohmann::json loadJson(const std::string& path) { return nlohmann::json::parse(readBytes(path)); }

TEST(PlanCommand, DefaultsPlanAsTheyAreWithEveryExport) {
  const std::string dir = tempDir("plan_defaults");
  const Outcome defaults = runVantage("config --print-defaults", false);
  ASSERT_EQ(defaults.code, 0);
  const std::string mission = writeFile(dir + "/mission.yaml", defaults.out);
  const Outcome r = runVantage("plan --mission " + mission + " --out " + dir + "/out");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("waypoints: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("t_critical: "), std::string::npos) << r.out;
  for (const char* f : {"mission.plan", "mission.waypoints", "mission_litchi.csv", "mission.kml",
                        "mission.geojson", "mission.kmz", "timeline.csv", "plan.json", "run.yaml", "geo.txt",
                        "colmap_images.txt", "colmap_positions.txt", "camera_poses.csv"})
    EXPECT_TRUE(fs::exists(dir + "/out/" + f)) << f;
  // One photo per view (40): geo.txt has the projection line first, then a comment, then a line
  // per image.
  const std::string geo = readBytes(dir + "/out/geo.txt");
  EXPECT_EQ(geo.rfind("EPSG:4326\n#", 0), 0u);
  std::size_t images = 0;
  for (std::size_t p = geo.find("\nIMG_"); p != std::string::npos; p = geo.find("\nIMG_", p + 1)) ++images;
  EXPECT_EQ(images, 40u);
  const nlohmann::json plan = loadJson(dir + "/out/plan.json");
  const auto& wps = plan.at("waypoints");
  ASSERT_GE(wps.size(), 3u);
  EXPECT_EQ(wps.front().at("kind"), "takeoff");
  EXPECT_EQ(wps.back().at("kind"), "land");
  int views = 0;
  double last_eta = -1;
  for (const auto& w : wps) {
    views += w.at("kind") == "view" ? 1 : 0;
    EXPECT_GE(w.at("eta_s").get<double>(), last_eta);
    last_eta = w.at("eta_s").get<double>();
  }
  EXPECT_EQ(views, 40);  // the default budget fits into 1200 s
  // Lands at the start (0, -23, 0) within the time limit minus the reserve.
  const auto& land = wps.back().at("position_m");
  EXPECT_NEAR(land[0].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(land[1].get<double>(), -23.0, 1e-9);
  EXPECT_NEAR(land[2].get<double>(), 0.0, 1e-9);
  EXPECT_LE(last_eta, 1200.0 - 30.0);
  // `vantage export --plan DIR` reads it back.
  const Outcome e =
      runVantage("export --plan " + dir + "/out --format wpl --out " + dir + "/again.waypoints");
  EXPECT_EQ(e.code, 0) << e.out;
}

TEST(PlanCommand, TheSurveyIsCutForTheReturnHome) {
  const std::string dir = tempDir("plan_short");
  // 300 s at MODEL's 1 m/s: too short for the whole survey and its return.
  writeFile(dir + "/m.yaml", std::string(kExampleHome) + "mission:\n  time_limit_s: 300.0\n  cruise_speed_mps: 1.0\n");
  const Outcome r = runVantage("plan --mission " + dir + "/m.yaml --out " + dir + "/out");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json plan = loadJson(dir + "/out/plan.json");
  const auto& wps = plan.at("waypoints");
  int views = 0;
  for (const auto& w : wps) views += w.at("kind") == "view" ? 1 : 0;
  EXPECT_GT(views, 0);
  EXPECT_LT(views, 40);
  EXPECT_LE(wps.back().at("eta_s").get<double>(), 300.0 - 30.0);
  // Each waypoint's margin is the limit minus its eta and its time home.
  for (const auto& w : wps)
    EXPECT_NEAR(w.at("margin_s").get<double>(),
                300.0 - w.at("eta_s").get<double>() - w.at("time_home_s").get<double>(), 1e-6);
}

TEST(PlanCommand, WithAMeshPriorAndNoBoxTheBoxIsThePriorPlusTwoMetres) {
  const std::string dir = tempDir("plan_prior");
  // A 4 m cube on the ground at the origin (ASCII PLY).
  std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float "
      "z\n"
      "element face 12\nproperty list uchar int vertex_indices\nend_header\n";
  for (int k = 0; k < 8; ++k)
    ply += std::to_string((k & 1) ? 2 : -2) + " " + std::to_string((k & 2) ? 2 : -2) + " " +
           std::to_string((k & 4) ? 4 : 0) + "\n";
  const int faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                            {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& f : faces)
    ply += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) +
           "\n";
  writeFile(dir + "/cube.ply", ply);
  writeFile(dir + "/m.yaml", std::string(kExampleHome) +
            "mission:\n  max_views: 3\ncamera:\n  render_image_size_px: 32\n  frame_rate_hz: 0.5\n"
            "candidates:\n  count: 10\ngain:\n  rays_per_axis: 16\n");
  const Outcome r = runVantage("plan --mission " + dir + "/m.yaml --prior " + dir +
                               "/cube.ply --out " + dir + "/out");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("exploration simulated on the prior"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("view   1/3  uncertainty "), std::string::npos) << r.out;  // progress, one line per view
  EXPECT_TRUE(fs::exists(dir + "/out/mission.plan"));
  const nlohmann::json plan = loadJson(dir + "/out/plan.json");
  int views = 0;
  for (const auto& w : plan.at("waypoints")) views += w.at("kind") == "view" ? 1 : 0;
  EXPECT_GE(views, 1);
  EXPECT_LE(views, 3);
  // run.yaml holds the box: the cube's extents + 2 m on every side and above, z from 0.
  const std::string run = readBytes(dir + "/out/run.yaml");
  EXPECT_NE(run.find("box_min_m: [-4.0, -4.0, 0.0]"), std::string::npos) << run.substr(0, 400);
  EXPECT_NE(run.find("box_max_m: [4.0, 4.0, 6.0]"), std::string::npos);

  // The same cube exported y up in centimetres: (x, y, z) = 0.01 (x_f, -z_f, y_f).
  std::string obj;
  for (int k = 0; k < 8; ++k)
    obj += "v " + std::to_string((k & 1) ? 200 : -200) + " " + std::to_string((k & 4) ? 400 : 0) + " " +
           std::to_string((k & 2) ? -200 : 200) + "\n";
  for (const auto& f : faces)
    obj += "f " + std::to_string(f[0] + 1) + " " + std::to_string(f[1] + 1) + " " + std::to_string(f[2] + 1) + "\n";
  writeFile(dir + "/cube_yup_cm.obj", obj);
  const Outcome turned = runVantage("plan --mission " + dir + "/m.yaml --prior " + dir +
                                    "/cube_yup_cm.obj --mesh-up y --mesh-scale 0.01 --quiet --out " + dir + "/out2");
  ASSERT_EQ(turned.code, 0) << turned.out;
  EXPECT_EQ(turned.out.find("uncertainty "), std::string::npos) << turned.out;  // --quiet
  const std::string run2 = readBytes(dir + "/out2/run.yaml");
  EXPECT_NE(run2.find("box_min_m: [-4.0, -4.0, 0.0]"), std::string::npos) << run2.substr(0, 400);
  EXPECT_NE(run2.find("box_max_m: [4.0, 4.0, 6.0]"), std::string::npos);
}

// The three numbers of "key: [a, b, c]" in run.yaml.
Eigen::Vector3d yamlVector(const std::string& yaml, const std::string& key) {
  const auto at = yaml.find(key + ": [");
  Eigen::Vector3d v = Eigen::Vector3d::Constant(NAN);
  if (at != std::string::npos) std::sscanf(yaml.c_str() + at + key.size() + 3, "%lf, %lf, %lf", &v.x(), &v.y(), &v.z());
  return v;
}

TEST(PlanCommand, AUtmPriorIsPlacedAroundTheHomePoint) {
  const std::string dir = tempDir("plan_utm");
  // A 10 x 10 x 8 m box in UTM 32N a few tens of metres north-east of the default home (50.7260,
  // 7.0863, 60 m AMSL), heights AMSL; its corners' WGS84 coordinates are proj4js's (an
  // independent UTM implementation).
  const double utm[4][2] = {{364950, 5621120}, {364960, 5621120}, {364950, 5621130}, {364960, 5621130}};
  const double wgs84[4][2] = {{50.7261638515, 7.0865476436}, {50.7261661759, 7.0866892441},
                              {50.7262537306, 7.0865439815}, {50.7262560550, 7.0866855822}};
  std::string obj;
  for (int k = 0; k < 8; ++k)
    obj += "v " + std::to_string(utm[k & 3][0]) + " " + std::to_string(utm[k & 3][1]) + " " +
           std::to_string(k & 4 ? 68 : 60) + "\n";
  const int faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                            {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& f : faces)
    obj += "f " + std::to_string(f[0] + 1) + " " + std::to_string(f[1] + 1) + " " + std::to_string(f[2] + 1) + "\n";
  writeFile(dir + "/utm.obj", obj);
  writeFile(dir + "/m.yaml", std::string(kExampleHome) +
            "mission:\n  max_views: 2\ncamera:\n  render_image_size_px: 32\n  frame_rate_hz: 0.5\n"
            "candidates:\n  count: 10\ngain:\n  rays_per_axis: 16\n");
  const Outcome r = runVantage("plan --mission " + dir + "/m.yaml --prior " + dir + "/utm.obj --prior-utm 32N --out " +
                               dir + "/out");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("/utm.obj (from UTM 32N): "), std::string::npos) << r.out;
  // The vehicle starts at the home point, the world frame's origin (the mission sets no start),
  // and the box is the corners' ENU bounds + 2 m (z from the ground).
  const vantage::io::GeodeticFrame frame(50.7260, 7.0863, 60.0);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d c = frame.toLocal(wgs84[k & 3][0], wgs84[k & 3][1], k & 4 ? 68.0 : 60.0);
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  const std::string run = readBytes(dir + "/out/run.yaml");
  EXPECT_LT(yamlVector(run, "start_m").norm(), 1e-9) << run.substr(0, 600);
  const Eigen::Vector3d box_lo(lo.x() - 2, lo.y() - 2, std::min(0.0, lo.z())), box_hi = hi + Eigen::Vector3d(2, 2, 2);
  EXPECT_LT((yamlVector(run, "box_min_m") - box_lo).cwiseAbs().maxCoeff(), 1e-3) << yamlVector(run, "box_min_m");
  EXPECT_LT((yamlVector(run, "box_max_m") - box_hi).cwiseAbs().maxCoeff(), 1e-3) << yamlVector(run, "box_max_m");
  EXPECT_GT(box_lo.x(), 10.0);  // the box is where the building is, not at the origin
  EXPECT_GT(box_lo.y(), 10.0);

  // The same model shifted by an offset, as photogrammetry exports store it.
  std::string shifted;
  for (int k = 0; k < 8; ++k)
    shifted += "v " + std::to_string(utm[k & 3][0] - 364900) + " " + std::to_string(utm[k & 3][1] - 5621100) + " " +
               std::to_string(k & 4 ? 8 : 0) + "\n";
  shifted += obj.substr(obj.find("f "));
  writeFile(dir + "/shifted.obj", shifted);
  const Outcome o = runVantage("plan --mission " + dir + "/m.yaml --prior " + dir +
                               "/shifted.obj --prior-utm EPSG:32632 --prior-offset 364900,5621100,60 --out " + dir +
                               "/out2");
  ASSERT_EQ(o.code, 0) << o.out;
  const std::string run2 = readBytes(dir + "/out2/run.yaml");
  EXPECT_LT((yamlVector(run2, "box_min_m") - box_lo).cwiseAbs().maxCoeff(), 1e-3);

  // The wrong zone puts the model 6 deg of longitude, 423 km, away: refused, naming the reach
  // (5 m/s for 1200 s by default).
  const Outcome far = runVantage("plan --mission " + dir + "/m.yaml --prior " + dir + "/utm.obj --prior-utm 31N --out " +
                                 dir + "/out3");
  EXPECT_EQ(far.code, 3) << far.out;
  EXPECT_NE(errorLine(far.out).find("/utm.obj: the georeferenced prior lies "), std::string::npos) << far.out;
  EXPECT_NE(errorLine(far.out).find(" m from home, beyond the mission's reach (mission.cruise_speed_mps * "
                                    "mission.time_limit_s / 2 = 3000 m): check --prior-utm, --prior-offset and "
                                    "the home point"),
            std::string::npos)
      << far.out;
  const Outcome zone = runVantage("plan --mission " + dir + "/m.yaml --prior " + dir + "/utm.obj --prior-utm 32Q --out " +
                                  dir + "/out4");
  EXPECT_EQ(zone.code, 2);
  EXPECT_EQ(errorLine(zone.out), "--prior-utm = \"32Q\": must be a UTM zone of WGS84, 1-60 with N or S (\"32N\"), "
                                 "or EPSG:326zz (north) / EPSG:327zz (south)");
  const Outcome lone = runVantage("plan --prior " + dir + "/utm.obj --prior-offset 1,2,3 --out " + dir + "/out5");
  EXPECT_EQ(lone.code, 2);
  EXPECT_EQ(errorLine(lone.out), "--prior-offset applies with --prior-utm only");
  EXPECT_FALSE(fs::exists(dir + "/out3") || fs::exists(dir + "/out4") || fs::exists(dir + "/out5"));
}

// Mission validation: each case has its own message and exit code 2.
struct BadMission {
  const char* name;
  const char* yaml;
  int line;  // of the key the message is about, 0 when the file does not set it
  const char* message;
};

class PlanRejects : public testing::TestWithParam<BadMission> {};

TEST_P(PlanRejects, WithItsOwnMessage) {
  const BadMission& c = GetParam();
  const std::string dir = tempDir(std::string("bad_") + c.name);
  writeFile(dir + "/m.yaml", std::string(kExampleHome) + c.yaml);
  const Outcome r = runVantage("plan --mission " + dir + "/m.yaml --out " + dir + "/out");
  EXPECT_EQ(r.code, 2) << r.out;
  // The line of the offending key, counted in the file: the example home's 4 lines, then c.yaml
  // (0: the file does not set it, the message names the field).
  const std::string where = c.line > 0 ? dir + "/m.yaml:" + std::to_string(c.line) + ": " : "";
  EXPECT_EQ(errorLine(r.out), where + c.message) << r.out;
  EXPECT_FALSE(fs::exists(dir + "/out/plan.json"));
  // config --check runs the same checks with the same message.
  const Outcome check = runVantage("config --check " + dir + "/m.yaml");
  EXPECT_EQ(check.code, 2) << check.out;
  EXPECT_EQ(errorLine(check.out), errorLine(r.out));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, PlanRejects,
    testing::Values(
        BadMission{
            "box_below_ground",
            "mission:\n  box_min_m: [-5.0, -5.0, -10.0]\n  box_max_m: [5.0, 5.0, 0.0]\n", 7,
            "mission.box_max_m = [5, 5, 0]: the box is below ground (its top must be above z = 0, "
            "the home's height)"},
        BadMission{"short_time_limit", "mission:\n  time_limit_s: 20.0\n", 6,
                   "mission.time_limit_s = 20: shorter than take-off and landing (the climb to and "
                   "descent from mission.min_altitude_m + mission.reserve_s = 32.1333 s)"},  // 2 m at 2.5 and 1.5 m/s, 30 s
        BadMission{
            "home_outside_area",
            // A 0.002 degree square about 1 km north of home.
            "area:\n  polygon_latlon: \"50.735,7.085; 50.735,7.087; 50.737,7.087; 50.737,7.085\"\n"
            "mission:\n  box_min_m: [-5.0, -5.0, 0.0]\n  box_max_m: [5.0, 5.0, 10.0]\n", 0,
            "mission.start_m = [0, -23, 0]: the home (start) point is outside the flight area "
            "polygon"},
        BadMission{
            "self_intersecting_polygon",
            // A bow tie around home: edges 0-1 and 2-3 cross.
            "area:\n  polygon_latlon: \"50.725,7.085; 50.727,7.087; 50.725,7.087; 50.727,7.085\"\n", 6,
            "flight area area.polygon_latlon: edge 0-1 crosses edge 2-3: the polygon must not "
            "intersect itself"}),
    [](const testing::TestParamInfo<BadMission>& i) { return std::string(i.param.name); });

// Waypoints in WGS84 from the example home near Bonn would be wrong silently: plan (and config
// --check, which reads as plan) need the file's own home, a flight area needs it for every command.
TEST(PlanCommand, AMissionMustGiveItsHome) {
  const std::string dir = tempDir("plan_home");
  const std::string rule =
      "a mission for plan must give home: {latitude_deg, longitude_deg, altitude_amsl_m} (the start point's "
      "WGS84 position); the example home near Bonn is not used";
  const std::string none = writeFile(dir + "/none.yaml", "mission:\n  time_limit_s: 300.0\n");
  Outcome r = runVantage("plan --mission " + none + " --out " + dir + "/out");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(errorLine(r.out), none + ": no home: " + rule);
  EXPECT_FALSE(fs::exists(dir + "/out"));
  r = runVantage("config --check " + none);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(errorLine(r.out), none + ": no home: " + rule);
  // The printed defaults cut right after "home:" (a truncated copy): still no home.
  const std::string defaults = runVantage("config --print-defaults", false).out;
  const auto home_at = defaults.find("\nhome:\n");
  ASSERT_NE(home_at, std::string::npos);
  const std::string cut = writeFile(dir + "/cut.yaml", defaults.substr(0, home_at + 7));
  r = runVantage("plan --mission " + cut + " --out " + dir + "/out");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(errorLine(r.out), cut + ": no home: " + rule);
  // Part of a home.
  const std::string part = writeFile(dir + "/part.yaml", "mission:\n  seed: 2\nhome:\n  latitude_deg: 47.1\n");
  r = runVantage("plan --mission " + part + " --out " + dir + "/out");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(errorLine(r.out), part + ":3: home: lacks longitude_deg, altitude_amsl_m: " + rule);
  // No mission file at all.
  r = runVantage("plan --out " + dir + "/out");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(errorLine(r.out), "no mission file: " + rule);
  EXPECT_FALSE(fs::exists(dir + "/out"));
  // A flight area in lat/lon needs the home for every command, integrate included.
  renderHouse(dir + "/f", "0,-14,5,90");
  const std::string area = writeFile(
      dir + "/area.yaml", "area:\n  polygon_latlon: \"50.725955,7.085945; 50.725955,7.086655; 50.726495,7.086655\"\n");
  r = runVantage("integrate --map " + dir + "/map --mission " + area + " " + dir + "/f/depth.json");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(errorLine(r.out), area +
                                  ": no home: a mission with a flight area (area.polygon_latlon) must give home: "
                                  "{latitude_deg, longitude_deg, altitude_amsl_m} (the start point's WGS84 position); "
                                  "the example home near Bonn is not used");
}

TEST(PlanCommand, APolygonGivesTheBoxAndTheGeofence) {
  const std::string dir = tempDir("plan_polygon");
  // About 50 m east-west by 60 m north-south around home (5 m south of it to 55 m north).
  writeFile(
      dir + "/m.yaml",
      std::string(kExampleHome) + "area:\n  polygon_latlon: \"50.725955,7.085945; 50.725955,7.086655; 50.726495,7.086655; "
      "50.726495,7.085945\"\n  max_height_m: 20.0\nmission:\n  max_views: 12\n");
  const Outcome r = runVantage("plan --mission " + dir + "/m.yaml --out " + dir + "/out");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json plan = loadJson(dir + "/out/plan.json");
  double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
  for (const auto& p : plan.at("geofence_m")) {
    xmin = std::min(xmin, p[0].get<double>()), xmax = std::max(xmax, p[0].get<double>());
    ymin = std::min(ymin, p[1].get<double>()), ymax = std::max(ymax, p[1].get<double>());
  }
  EXPECT_EQ(plan.at("geofence_m").size(), 4u);
  // World frame: home (the start) is at (0, -23).
  EXPECT_NEAR(xmin, -25.0, 0.2);
  EXPECT_NEAR(xmax, 25.0, 0.2);
  EXPECT_NEAR(ymin, -23.0 - 5.0, 0.2);
  EXPECT_NEAR(ymax, -23.0 + 55.0, 0.2);
  for (const auto& w : plan.at("waypoints")) {
    const auto& p = w.at("position_m");
    EXPECT_GE(p[0].get<double>(), xmin);
    EXPECT_LE(p[0].get<double>(), xmax);
    EXPECT_GE(p[1].get<double>(), ymin);
    EXPECT_LE(p[1].get<double>(), ymax);
  }
  // The box is the rectangle inset by offset 5 + clearance 1 + 1 m, 0 to 20 m high.
  const std::string run = readBytes(dir + "/out/run.yaml");
  EXPECT_NE(run.find("box_max_m: [18."), std::string::npos) << run.substr(0, 300);

  // The same rectangle as a Mission Planner .poly beside the mission file, named relative to it
  // (vantage runs from elsewhere): the same geofence. config --check reads it too.
  fs::create_directories(dir + "/site");
  writeFile(dir + "/site/area.poly",
            "#saved by Mission Planner 1.3.80\n50.725955 7.085945\n50.725955 7.086655\n50.726495 7.086655\n"
            "50.726495 7.085945\n50.725955 7.085945\n");
  writeFile(dir + "/site/m.yaml", std::string(kExampleHome) +
            "area:\n  polygon_file: area.poly\n  max_height_m: 20.0\nmission:\n  max_views: 12\n");
  const Outcome check = runVantage("config --check " + dir + "/site/m.yaml");
  EXPECT_EQ(check.code, 0) << check.out;
  const Outcome beside = runVantage("plan --mission " + dir + "/site/m.yaml --out " + dir + "/out_poly");
  ASSERT_EQ(beside.code, 0) << beside.out;
  EXPECT_EQ(loadJson(dir + "/out_poly/plan.json").at("geofence_m"), plan.at("geofence_m"));
  writeFile(dir + "/site/area.poly", "#saved by Mission Planner 1.3.80\n50.725955 east\n");
  const Outcome broken = runVantage("config --check " + dir + "/site/m.yaml");
  EXPECT_EQ(broken.code, 3) << broken.out;
  EXPECT_EQ(errorLine(broken.out),
            dir + "/site/area.poly: line 2 \"50.725955 east\" is not \"latitude longitude\" in degrees");
}

TEST(IntegrateCommand, NeedsAMissionToCreateAMap) {
  const std::string dir = tempDir("integrate_nomission");
  renderHouse(dir + "/f", "0,-14,5,90");
  const Outcome r = runVantage("integrate --map " + dir + "/map " + dir + "/f/depth.png");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(errorLine(r.out), "--map " + dir +
                                  "/map: no such map (no .ot or .vmap); give --mission to create "
                                  "a new empty map over the mission box");
}

// One replanning step: render, integrate into a new map, ask for the next view.
TEST(Replanning, RenderIntegrateNextEndToEnd) {
  const std::string dir = tempDir("e2e");
  const std::string mission = writeFile(dir + "/m.yaml", std::string(kHouseMission) + kExampleHome);
  renderHouse(dir + "/f1", "0,-14,5,90");
  renderHouse(dir + "/f2", "6,-13,5,110");
  Outcome r = runVantage("integrate --map " + dir + "/map --mission " + mission + " " + dir +
                         "/f1/depth.png " + dir + "/f2/depth.json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(dir + "/map.ot"));
  EXPECT_TRUE(fs::exists(dir + "/map.vmap"));
  // The frames' top rows look over the house into the air beyond the range: their no-returns
  // count unknown voxels (docs/model.md 27), and integrate says how many.
  const std::string crossed = " unknown voxels crossed by no-return rays";
  const std::size_t at = r.out.find(crossed);
  ASSERT_NE(at, std::string::npos) << r.out;
  const std::size_t from = r.out.rfind(' ', at - 1) + 1;
  EXPECT_GT(std::stol(r.out.substr(from, at - from)), 1000) << r.out;
  writeFile(dir + "/state.json",
            R"({"position_m": [0, -14, 5], "elapsed_s": 30, "direction_of_motion": [0, 1, 0]})");
  r = runVantage("next --map " + dir + "/map --mission " + mission + " --state " + dir +
                     "/state.json --count 2 --out " + dir + "/rest",
                 false);
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.at("views").size(), 2u);
  const auto& v = j.at("views")[0];
  const auto& p = v.at("pose").at("position_m");
  // On the hull (offset 5 m) around the known structure: outside the house, inside the bounds.
  EXPECT_GE(p[2].get<double>(), 2.0);
  EXPECT_FALSE(std::abs(p[0].get<double>()) < 8.0 && std::abs(p[1].get<double>()) < 6.0);
  const auto& path = v.at("path_m");
  ASSERT_GE(path.size(), 2u);
  EXPECT_NEAR(path[0][0].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(path[0][1].get<double>(), -14.0, 1e-9);
  // The utility is the scaled gain minus the total cost; the first beats the second.
  EXPECT_GE(v.at("utility").get<double>(), j.at("views")[1].at("utility").get<double>());
  const auto& cost = v.at("cost");
  EXPECT_GT(cost.at("total").get<double>(), 0.0);
  EXPECT_GT(v.at("return_time_s").get<double>(), 0.0);
  EXPECT_GT(j.at("t_critical_s").get<double>(), 30.0);
  EXPECT_FALSE(j.at("time_cost_active").get<bool>());
  EXPECT_LT(j.at("decision_wall_s").get<double>(), 5.0);
  EXPECT_TRUE(v.at("gain_exact").get<bool>());
  EXPECT_FALSE(v.at("below_gain_floor").get<bool>());  // gain.min_gain_share 0: off
  // Every valid view: the exact gains first (gain.evaluation screened re-checks the 12 best
  // screened utilities and the 3 largest screened gains), then the screen's estimates.
  const Outcome all = runVantage("next --map " + dir + "/map --mission " + mission + " --state " + dir +
                                     "/state.json --count 1000",
                                 false);
  ASSERT_EQ(all.code, 0) << all.out;
  const nlohmann::json every = nlohmann::json::parse(all.out).at("views");
  ASSERT_GT(every.size(), 15u);
  std::size_t exact = 0;
  while (exact < every.size() && every[exact].at("gain_exact").get<bool>()) ++exact;
  EXPECT_GE(exact, 12u);
  EXPECT_LE(exact, 15u);
  for (std::size_t i = exact; i < every.size(); ++i) EXPECT_FALSE(every[i].at("gain_exact").get<bool>()) << i;
  EXPECT_EQ(every[0].at("pose"), v.at("pose"));
  // The remaining mission: from the vehicle, the two views, then home and land.
  const nlohmann::json rest = loadJson(dir + "/rest/plan.json");
  const auto& wps = rest.at("waypoints");
  EXPECT_EQ(wps.back().at("kind"), "land");
  EXPECT_NEAR(wps.front().at("eta_s").get<double>(), 30.0, 1e-9);
  int views = 0;
  for (const auto& w : wps) views += w.at("kind") == "view" ? 1 : 0;
  EXPECT_EQ(views, 2);
  EXPECT_TRUE(fs::exists(dir + "/rest/mission.plan"));
  EXPECT_TRUE(fs::exists(dir + "/rest/geo.txt"));  // the poses of the two views
  EXPECT_TRUE(fs::exists(dir + "/rest/camera_poses.csv"));

  // Without home: the reply (local frame) is given, the waypoint files (WGS84) are refused.
  const std::string local = writeFile(dir + "/local.yaml", kHouseMission);
  r = runVantage("next --map " + dir + "/map --mission " + local + " --state " + dir + "/state.json", false);
  EXPECT_EQ(r.code, 0) << r.out;
  r = runVantage("next --map " + dir + "/map --mission " + local + " --state " + dir + "/state.json --out " + dir +
                 "/rest2");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(errorLine(r.out), local +
                                  ": no home: a mission for next --out must give home: {latitude_deg, longitude_deg, "
                                  "altitude_amsl_m} (the start point's WGS84 position); the example home near Bonn is "
                                  "not used");
  EXPECT_FALSE(fs::exists(dir + "/rest2"));
}

// A state no view can come from gets none: the reply says why (status, reason), the reason goes
// to stderr and next exits 4. The cases: beyond the planning bounds (a wrong pose, map or
// mission), past the time limit, without a planned return, inside the structure.
TEST(NextCommand, AStateWithoutAViewSaysWhyAndExitsFour) {
  const std::string dir = tempDir("noreturn");
  const std::string mission = writeFile(dir + "/m.yaml", kHouseMission);
  renderHouse(dir + "/f1", "0,-14,5,90");
  Outcome r = runVantage("integrate --map " + dir + "/map --mission " + mission + " " + dir + "/f1/depth.png");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto next = [&](const std::string& name, const std::string& state) {
    writeFile(dir + "/" + name + ".json", state);
    const Outcome o = runVantage("next --map " + dir + "/map --mission " + mission + " --state " + dir + "/" + name + ".json", false);
    EXPECT_EQ(o.code, 4) << o.out;
    const Outcome err = runVantage("next --map " + dir + "/map --mission " + mission + " --state " + dir + "/" + name + ".json");
    nlohmann::json j = nlohmann::json::parse(o.out);
    EXPECT_TRUE(j.at("views").empty());
    EXPECT_EQ(errorLine(err.out), j.at("reason").get<std::string>()) << err.out;
    return j;
  };
  // 9 km east: far outside the planning bounds.
  nlohmann::json j = next("far", R"({"position_m": [9000, -14, 5], "elapsed_s": 30})");
  EXPECT_EQ(j.at("status"), "outside_area");
  EXPECT_NE(j.at("reason").get<std::string>().find("[9000, -14, 5] lies outside the planning bounds"), std::string::npos);
  // At 1500 s of a 1200 s mission (kHouseMission's limit): fly home now, the return is in the reply.
  j = next("late", R"({"position_m": [0, -14, 5], "elapsed_s": 1500})");
  EXPECT_EQ(j.at("status"), "out_of_time");
  EXPECT_NE(j.at("reason").get<std::string>().find("elapsed_s 1500 s plus the return home"), std::string::npos);
  EXPECT_FALSE(j.at("return_path_m").empty());
  // The centre of an occupied (non-ground) voxel of the map: inside the house's wall; a free or
  // unknown voxel beside it lies within the 1 m clearance, so no path home starts there.
  const vantage::VoxelGrid map = vantage::io::loadMap(dir + "/map");
  std::int64_t wall_voxel = -1;
  Eigen::Vector3d beside(NAN, NAN, NAN);
  for (std::int64_t i = 0; i < map.size() && wall_voxel < 0; ++i) {
    if (map.state(i) != vantage::VoxelState::Occupied || map.isGround(i) || map.center(i).z() <= 2.0) continue;
    for (const Eigen::Vector3i& step : {Eigen::Vector3i(1, 0, 0), Eigen::Vector3i(-1, 0, 0), Eigen::Vector3i(0, 1, 0),
                                       Eigen::Vector3i(0, -1, 0)}) {
      const Eigen::Vector3i k = map.key(i) + step;
      if (map.inside(k) && map.state(map.index(k.x(), k.y(), k.z())) != vantage::VoxelState::Occupied) {
        wall_voxel = i;
        beside = map.center(k);
        break;
      }
    }
  }
  ASSERT_GE(wall_voxel, 0);
  const auto at = [](const Eigen::Vector3d& p) {
    return "{\"position_m\": [" + std::to_string(p.x()) + ", " + std::to_string(p.y()) + ", " + std::to_string(p.z()) +
           "], \"elapsed_s\": 30}";
  };
  j = next("beside", at(beside));
  EXPECT_EQ(j.at("status"), "no_return");
  EXPECT_NE(j.at("reason").get<std::string>().find("no return home can be planned"), std::string::npos) << j.dump();
  j = next("inside", at(map.center(wall_voxel)));
  EXPECT_EQ(j.at("status"), "inside_structure");
}

// The same returns as a PLY of world points and as a PCD in the sensor frame with its VIEWPOINT
// give the same map. The ground returns are left out of both: they lie at z = 0 within float
// noise, and re-expressing them relative to the sensor flips that noise's sign for some of them,
// which moves them across the ground plane (real clouds do the same).
TEST(IntegrateCommand, APcdCloudGivesTheMapOfTheSamePly) {
  const std::string dir = tempDir("pcd");
  const std::string mission = writeFile(dir + "/m.yaml", kHouseMission);
  renderHouse(dir + "/f1", "0,-14,5,90");
  vantage::PointCloudFrame cloud = vantage::io::readPointCloudPly(dir + "/f1/cloud.ply");
  std::vector<Eigen::Vector3f> above;
  for (const auto& p : cloud.points_m)
    if (p.z() > 0.25f) above.push_back(p);
  cloud.points_m = above;
  ASSERT_GT(cloud.points_m.size(), 500u);
  vantage::io::writePointCloudPly(dir + "/f1/above.ply", cloud);
  vantage::io::writePointCloudPcd(dir + "/f1/above.pcd", cloud);
  Outcome r = runVantage("integrate --map " + dir + "/a --mission " + mission + " " + dir + "/f1/above.ply");
  ASSERT_EQ(r.code, 0) << r.out;
  r = runVantage("integrate --map " + dir + "/b --mission " + mission + " " + dir + "/f1/above.pcd");
  ASSERT_EQ(r.code, 0) << r.out;
  const vantage::VoxelGrid a = vantage::io::loadMap(dir + "/a"), b = vantage::io::loadMap(dir + "/b");
  ASSERT_EQ(a.size(), b.size());
  std::int64_t occupied = 0, differ = 0;
  for (std::int64_t i = 0; i < a.size(); ++i) {
    occupied += a.state(i) == vantage::VoxelState::Occupied ? 1 : 0;
    differ += a.state(i) != b.state(i) ? 1 : 0;
  }
  EXPECT_GT(occupied, 100);
  EXPECT_LE(differ, 2) << differ << " voxels differ; " << occupied << " occupied";
}

// Frames that must be rejected, each with the map on disk left byte for byte as it was.
TEST(IntegrateCommand, BadFramesLeaveTheMapUntouched) {
  const std::string dir = tempDir("badframes");
  const std::string mission = writeFile(dir + "/m.yaml", kHouseMission);
  renderHouse(dir + "/ok", "0,-14,5,90");
  ASSERT_EQ(runVantage("integrate --map " + dir + "/map --mission " + mission + " " + dir +
                       "/ok/depth.json")
                .code,
            0);
  const std::string ot = readBytes(dir + "/map.ot"), vmap = readBytes(dir + "/map.vmap");

  // Far outside the box: 200 m east.
  renderHouse(dir + "/far", "200,0,5,180");
  Outcome r = runVantage("integrate --map " + dir + "/map " + dir + "/ok/depth.json " + dir +
                         "/far/depth.png");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(errorLine(r.out).find(
                dir + "/far/depth.png: the sensor origin [200, 0, 5] is 189.76 m from the box, "
                      "beyond the max range 20 m"),
            std::string::npos)
      << r.out;

  // A depth PNG whose size disagrees with its JSON.
  renderHouse(dir + "/small", "0,-14,5,90", 24);
  fs::create_directories(dir + "/mixed");
  fs::copy_file(dir + "/ok/depth.json", dir + "/mixed/depth.json");
  fs::copy_file(dir + "/small/depth.png", dir + "/mixed/depth.png");
  r = runVantage("integrate --map " + dir + "/map " + dir + "/mixed/depth.png");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(errorLine(r.out).find("24x24"), std::string::npos) << r.out;

  // A pose with NaN (written as null).
  nlohmann::json j = loadJson(dir + "/ok/depth.json");
  j["pose"]["position_m"][0] = nullptr;
  fs::create_directories(dir + "/nan");
  fs::copy_file(dir + "/ok/depth.png", dir + "/nan/depth.png");
  writeFile(dir + "/nan/depth.json", j.dump());
  r = runVantage("integrate --map " + dir + "/map " + dir + "/nan/depth.json");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(errorLine(r.out).find(
                dir + "/nan/depth.json: field \"pose.position_m[0]\" is not a finite number"),
            std::string::npos)
      << r.out;

  // A truncated PCD cloud.
  vantage::io::writePointCloudPcd(dir + "/ok/cloud.pcd", vantage::io::readPointCloudPly(dir + "/ok/cloud.ply"));
  const std::string pcd = readBytes(dir + "/ok/cloud.pcd");
  writeFile(dir + "/cut.pcd", pcd.substr(0, pcd.size() - 5));
  r = runVantage("integrate --map " + dir + "/map " + dir + "/cut.pcd");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(errorLine(r.out).find("cut.pcd: DATA binary: file ends after"), std::string::npos) << r.out;

  EXPECT_EQ(readBytes(dir + "/map.ot"), ot);
  EXPECT_EQ(readBytes(dir + "/map.vmap"), vmap);
}

TEST(PlanCommand, ASavedMapIsAPrior) {
  const std::string dir = tempDir("plan_map_prior");
  const std::string mission = writeFile(dir + "/m.yaml", kHouseMission);
  renderHouse(dir + "/f", "0,-14,5,90");
  ASSERT_EQ(runVantage("integrate --map " + dir + "/map --mission " + mission + " " + dir +
                       "/f/depth.json")
                .code,
            0);
  writeFile(dir + "/small.yaml", std::string(kExampleHome) +
            "mission:\n  max_views: 2\ncamera:\n  render_image_size_px: 32\n  frame_rate_hz: 0.5\n"
            "candidates:\n  count: 10\ngain:\n  rays_per_axis: 16\n");
  const Outcome r = runVantage("plan --mission " + dir + "/small.yaml --prior " + dir +
                               "/map.ot --out " + dir + "/out");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("exploration simulated on the prior"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir + "/out/plan.json"));
  // A map file that is not one: exit 3.
  writeFile(dir + "/bad.vmap", "junk");
  writeFile(dir + "/bad.ot", "junk");
  const Outcome bad = runVantage("plan --mission " + dir + "/small.yaml --prior " + dir + "/bad.ot --out " + dir + "/out2");
  EXPECT_EQ(bad.code, 3) << bad.out;
  EXPECT_NE(errorLine(bad.out).find(dir + "/bad."), std::string::npos) << bad.out;
}

TEST(NextCommand, RejectsBadStatesAndBadMaps) {
  const std::string dir = tempDir("badnext");
  const std::string mission = writeFile(dir + "/m.yaml", kHouseMission);
  renderHouse(dir + "/ok", "0,-14,5,90");
  ASSERT_EQ(runVantage("integrate --map " + dir + "/map --mission " + mission + " " + dir +
                       "/ok/depth.json")
                .code,
            0);
  writeFile(dir + "/nofield.json", R"({"position_m": [0, -14, 5]})");
  Outcome r = runVantage("next --map " + dir + "/map --state " + dir + "/nofield.json");
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(errorLine(r.out), dir + "/nofield.json: field \"elapsed_s\" is missing");
  writeFile(dir + "/nan.json", R"({"position_m": [0, null, 5], "elapsed_s": 3})");
  r = runVantage("next --map " + dir + "/map --state " + dir + "/nan.json");
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(
      errorLine(r.out),
      dir + "/nan.json: field \"position_m\" must hold three finite numbers (got [0,null,5])");

  // A truncated map file and a foreign one: exit 3, named.
  const std::string vmap = readBytes(dir + "/map.vmap");
  writeFile(dir + "/trunc.ot", readBytes(dir + "/map.ot"));
  writeFile(dir + "/trunc.vmap", vmap.substr(0, vmap.size() / 2));
  writeFile(dir + "/good.json", R"({"position_m": [0, -14, 5], "elapsed_s": 3})");
  r = runVantage("next --map " + dir + "/trunc --state " + dir + "/good.json");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(errorLine(r.out).find(dir + "/trunc."), std::string::npos) << r.out;
  writeFile(dir + "/foreign.ot", "# not an octree\n");
  writeFile(dir + "/foreign.vmap", "hello");
  r = runVantage("next --map " + dir + "/foreign --state " + dir + "/good.json");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(errorLine(r.out).find(dir + "/foreign."), std::string::npos) << r.out;
}

TEST(SessionCommand, ResumesAfterBeingKilled) {
  const std::string dir = tempDir("session");
  const std::string mission = writeFile(dir + "/m.yaml", kHouseMission);
  renderHouse(dir + "/f1", "0,-14,5,90");
  renderHouse(dir + "/f2", "6,-13,5,110");
  const std::string f1 = R"({"type":"frame","depth_png":")" + dir +
                         R"(/f1/depth.png","depth_json":")" + dir + R"(/f1/depth.json"})";
  const std::string f2 = R"({"type":"cloud","ply":")" + dir + R"(/f2/cloud.ply"})";
  {
    Session s({"session", "--map", dir + "/map", "--mission", mission});
    ASSERT_GT(s.pid, 0);
    EXPECT_EQ(nlohmann::json::parse(s.readLine()).at("resumed"), false);
    s.send(f1);
    EXPECT_EQ(s.readLine(), R"({"frames":1,"type":"ack"})");
    s.send("this is not json");
    EXPECT_EQ(nlohmann::json::parse(s.readLine()).at("type"), "error");
    s.send(R"({"type":"frame","depth_json":")" + dir + R"(/missing.json"})");
    EXPECT_EQ(nlohmann::json::parse(s.readLine()).at("type"), "error");
    s.send(f2);
    EXPECT_EQ(s.readLine(), R"({"frames":2,"type":"ack"})");
    kill(s.pid, SIGKILL);
    const int status = s.finish();
    EXPECT_TRUE(WIFSIGNALED(status));
  }
  // The same two frames through `vantage integrate` give the same map bytes.
  ASSERT_EQ(runVantage("integrate --map " + dir + "/ref --mission " + mission + " " + dir +
                       "/f1/depth.png " + dir + "/f2/cloud.ply")
                .code,
            0);
  EXPECT_EQ(readBytes(dir + "/map.vmap"), readBytes(dir + "/ref.vmap"));
  EXPECT_EQ(readBytes(dir + "/map.ot"), readBytes(dir + "/ref.ot"));
  EXPECT_TRUE(fs::exists(dir + "/map.prev.vmap"));  // the previous checkpoint
  {
    Session s({"session", "--map", dir + "/map", "--mission", mission});
    const nlohmann::json ready = nlohmann::json::parse(s.readLine());
    EXPECT_EQ(ready.at("resumed"), true);
    s.send(R"({"type":"next","state":{"position_m":[0,-14,5],"elapsed_s":40},"count":1})");
    const nlohmann::json next = nlohmann::json::parse(s.readLine());
    EXPECT_EQ(next.at("type"), "next");
    EXPECT_EQ(next.at("views").size(), 1u);
    s.send(R"({"type":"quit"})");
    EXPECT_EQ(nlohmann::json::parse(s.readLine()).at("type"), "bye");
    const int status = s.finish();
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
}

}  // namespace
