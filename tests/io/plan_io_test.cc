#include "io/plan_io.h"

#include <filesystem>
#include <fstream>
#include <regex>

#include <gtest/gtest.h>

#include "core/error.h"
#include "export_test_plan.h"
#include "input_error_test.h"
#include "io/export_all.h"
#include "io/export_photogrammetry.h"
#include "io/timeline.h"

namespace vantage::io {
namespace {

TEST(PlanIo, SaveLoadIsExact) {
  const mission::MissionPlan plan = test::squarePlan();
  const std::string dir = test::tempDir("plan") + "/out";
  const std::string path = savePlan(plan, dir);
  EXPECT_EQ(path, dir + "/plan.json");
  const mission::MissionPlan back = loadPlan(dir);
  EXPECT_EQ(back.home.latitude_deg, plan.home.latitude_deg);
  EXPECT_EQ(back.home.longitude_deg, plan.home.longitude_deg);
  EXPECT_EQ(back.start_m, plan.start_m);
  EXPECT_EQ(back.time_limit_s, plan.time_limit_s);
  EXPECT_EQ(back.t_critical_s, plan.t_critical_s);
  EXPECT_TRUE(back.return_planned);
  ASSERT_EQ(back.geofence_m.size(), plan.geofence_m.size());
  EXPECT_EQ(back.geofence_m[2], plan.geofence_m[2]);
  ASSERT_EQ(back.waypoints.size(), plan.waypoints.size());
  for (std::size_t i = 0; i < plan.waypoints.size(); ++i) {
    const mission::Waypoint& a = plan.waypoints[i];
    const mission::Waypoint& b = back.waypoints[i];
    EXPECT_EQ(a.kind, b.kind);
    EXPECT_EQ(a.position_m, b.position_m);
    EXPECT_EQ(a.yaw_rad, b.yaw_rad);
    EXPECT_EQ(a.gimbal_pitch_rad, b.gimbal_pitch_rad);
    EXPECT_EQ(a.eta_s, b.eta_s);
    EXPECT_EQ(a.margin_s, b.margin_s);
    EXPECT_EQ(a.after_critical, b.after_critical);
    EXPECT_EQ(a.trigger_camera, b.trigger_camera);
  }
  EXPECT_EQ(planJsonText(back), planJsonText(plan));
  // No temporary file left behind.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
}

TEST(PlanIo, TheCameraAxisAndLegFrameRateSurviveTheRoundTrip) {
  mission::MissionPlan plan = test::squarePlan();
  plan.camera_axis_xy_m = Eigen::Vector2d(0.25, -23.5);
  plan.leg_frame_rate_hz = 20.0;
  const mission::MissionPlan back = parsePlanJson(planJsonText(plan), "plan.json");
  EXPECT_EQ(back.camera_axis_xy_m, plan.camera_axis_xy_m);
  EXPECT_EQ(back.leg_frame_rate_hz, 20.0);
  EXPECT_EQ(planJsonText(back), planJsonText(plan));
  // An unknown axis (NaN) is left out, not written as null.
  EXPECT_EQ(planJsonText(test::squarePlan()).find("camera_axis_xy_m"), std::string::npos);
}

TEST(PlanIo, OlderPlansWithoutAxisOrFrameRateLoad) {
  std::string text = planJsonText(test::squarePlan());
  text = std::regex_replace(text, std::regex("\\s*\"leg_frame_rate_hz\": 0\\.0,"), "");
  ASSERT_EQ(text.find("leg_frame_rate_hz"), std::string::npos);
  const mission::MissionPlan old = parsePlanJson(text, "plan.json");
  EXPECT_FALSE(old.camera_axis_xy_m.allFinite());  // unknown
  EXPECT_EQ(old.leg_frame_rate_hz, 0.0);           // photos at the views only
  // Frames without an axis, or at a bad rate, are errors naming the key.
  mission::MissionPlan plan = test::squarePlan();
  plan.leg_frame_rate_hz = 20.0;
  try {
    parsePlanJson(planJsonText(plan), "p/plan.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "p/plan.json: camera_axis_xy_m is missing (needed when leg_frame_rate_hz > 0)");
  }
  plan.camera_axis_xy_m = Eigen::Vector2d(0, 0);
  plan.leg_frame_rate_hz = -1.0;
  try {
    parsePlanJson(planJsonText(plan), "p/plan.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "p/plan.json: leg_frame_rate_hz must be in [0, 1000] Hz (got -1)");
  }
  const std::string bad_axis = std::regex_replace(planJsonText(test::squarePlan()),
                                                  std::regex("\"geofence_m\""),
                                                  "\"camera_axis_xy_m\": [1],\n  \"geofence_m\"");
  try {
    parsePlanJson(bad_axis, "p/plan.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "p/plan.json: camera_axis_xy_m must be an array of 2 numbers");
  }
}

// The vertical rates (docs/model.md 26) survive the round trip; plans written before them load
// with 0 (legs at the cruise speed, as they were timed); a bad rate names its key.
TEST(PlanIo, TheClimbAndDescentRatesSurviveTheRoundTripAndMayBeAbsent) {
  mission::MissionPlan plan = test::squarePlan();
  plan.climb_speed_mps = 2.5;
  plan.descent_speed_mps = 1.5;
  const mission::MissionPlan back = parsePlanJson(planJsonText(plan), "plan.json");
  EXPECT_EQ(back.climb_speed_mps, 2.5);
  EXPECT_EQ(back.descent_speed_mps, 1.5);
  EXPECT_EQ(planJsonText(back), planJsonText(plan));
  std::string text = planJsonText(plan);
  text = std::regex_replace(text, std::regex("\\s*\"(climb|descent)_speed_mps\": [0-9.]+,"), "");
  ASSERT_EQ(text.find("_speed_mps\": 1.5"), std::string::npos);
  const mission::MissionPlan old = parsePlanJson(text, "plan.json");
  EXPECT_EQ(old.climb_speed_mps, 0.0);
  EXPECT_EQ(old.descent_speed_mps, 0.0);
  plan.descent_speed_mps = -1.0;
  EXPECT_EQ(test_support::inputErrorOf([&] { parsePlanJson(planJsonText(plan), "p/plan.json"); }),
            "p/plan.json: descent_speed_mps must be in [0, 100] m/s, 0 for legs at the cruise speed (got -1)");
}

TEST(PlanIo, AReturnThatWasNotPlannedSurvivesTheRoundTrip) {
  mission::MissionPlan plan = test::squarePlan();
  plan.waypoints.pop_back();
  plan.return_planned = false;
  const std::string dir = test::tempDir("plan_noreturn") + "/out";
  savePlan(plan, dir);
  EXPECT_FALSE(loadPlan(dir).return_planned);
}

TEST(PlanIo, MalformedPlansNameFileAndField) {
  try {
    parsePlanJson("{\"format\": \"vantage-plan\", \"version\": 1}", "p/plan.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "p/plan.json: home is missing");
  }
  std::string text = planJsonText(test::squarePlan());
  const std::string bad = std::regex_replace(text, std::regex("\"kind\": \"land\""), "\"kind\": \"dive\"");
  try {
    parsePlanJson(bad, "plan.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "plan.json: waypoints[9]: waypoint kind \"dive\" is not one of takeoff, transit, "
                 "view, land");
  }
  EXPECT_THROW(parsePlanJson("{\"format\": \"other\"}", "x"), InputError);
  EXPECT_THROW(parsePlanJson(text.substr(0, text.size() / 2), "x"), InputError);
  const std::string no_number =
      std::regex_replace(text, std::regex("\"time_limit_s\": 1200.0"), "\"time_limit_s\": \"x\"");
  try {
    parsePlanJson(no_number, "plan.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "plan.json: time_limit_s must be a number");
  }
  EXPECT_THROW(loadPlan("/nonexistent/dir"), InputError);
}

TEST(Timeline, OneRowPerWaypoint) {
  const mission::MissionPlan plan = test::squarePlan();
  const std::vector<std::string> lines = test::splitLines(timelineCsv(plan));
  ASSERT_EQ(lines.size(), 11u);
  EXPECT_EQ(lines[0],
            "index,kind,x_m,y_m,z_m,lat_deg,lon_deg,alt_amsl_m,heading_deg,gimbal_pitch_deg,eta_s,"
            "distance_m,time_home_s,margin_s,after_critical");
  const std::vector<std::string> c = test::split(lines[2], ',');
  ASSERT_EQ(c.size(), 15u);
  EXPECT_EQ(c[0], "1");
  EXPECT_EQ(c[1], "view");
  EXPECT_EQ(c[2], "10.000");
  EXPECT_EQ(c[3], "-23.000");
  EXPECT_EQ(c[4], "20.000");
  EXPECT_EQ(c[8], "270.000");
  EXPECT_EQ(c[9], "-30.000");
  // 10 m from the top of the climb at 2 m/s: 5 s.
  EXPECT_EQ(c[10], "5.000");
  EXPECT_EQ(c[11], "10.000");
  EXPECT_EQ(test::split(lines[2], ',')[14], "0");
  // The last view is 80 m out (eta 40 s = t_critical): after the critical time, like the landing.
  EXPECT_EQ(test::split(lines[9], ',')[14], "1");
  EXPECT_EQ(test::split(lines[10], ',')[14], "1");
}

TEST(ExportAll, WritesEveryFormat) {
  const std::string dir = test::tempDir("all") + "/mission";
  const std::vector<std::string> paths = exportAll(test::squarePlan(), dir, Firmware::Px4);
  EXPECT_EQ(paths.size(), 11u);
  for (const char* name : {"mission.plan", "mission.waypoints", "mission_litchi.csv", "mission.kml",
                           "mission.geojson", "mission.kmz", "timeline.csv", "geo.txt",
                           "colmap_images.txt", "colmap_positions.txt", "camera_poses.csv"})
    EXPECT_TRUE(std::filesystem::is_regular_file(dir + "/" + name)) << name;
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 11);  // no temporary left
  EXPECT_EQ(test::readText(dir + "/geo.txt"), odmGeoText(test::squarePlan()));
  EXPECT_EQ(test::readText(dir + "/camera_poses.csv"), photoReferenceCsv(test::squarePlan()));
  const std::vector<std::string> split = exportAll(test::longPlan(250), dir + "2", Firmware::ArduPilot);
  EXPECT_TRUE(std::filesystem::is_regular_file(dir + "2/mission_litchi_3.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir + "2/mission_litchi.csv"));
  EXPECT_EQ(parseExportFormat("wpml"), ExportFormat::Wpml);
  try {
    parseExportFormat("gpx");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "--format = \"gpx\": must be one of plan, wpl, litchi, kml, geojson, wpml, odm, "
                 "colmap, colmap-positions, metashape");
  }
}

}  // namespace
}  // namespace vantage::io
