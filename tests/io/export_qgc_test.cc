#include "io/export_qgc.h"

#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "export_test_plan.h"
#include "io/export_common.h"
#include "io/geodetic.h"

namespace vantage::io {
namespace {

using nlohmann::json;

json fixture(const std::string& name) {
  return json::parse(test::readText(test::formatsDir() + "/qgc/" + name));
}

std::set<std::string> keys(const json& j) {
  std::set<std::string> out;
  for (auto it = j.begin(); it != j.end(); ++it) out.insert(it.key());
  return out;
}

TEST(ExportQgc, SameStructureAsQgcFiles) {
  const json ours = json::parse(qgcPlanText(test::squarePlan(), Firmware::Px4));
  const json square = fixture("simple_square.plan");
  const json sample = fixture("MAVSDK_qgroundcontrol_sample.plan");
  EXPECT_EQ(keys(ours), keys(square));
  EXPECT_EQ(keys(ours["mission"]), keys(square["mission"]));
  EXPECT_EQ(keys(ours["geoFence"]), keys(square["geoFence"]));
  EXPECT_EQ(keys(ours["rallyPoints"]), keys(square["rallyPoints"]));
  EXPECT_EQ(ours["fileType"], "Plan");
  EXPECT_EQ(ours["version"], 1);
  EXPECT_EQ(ours["mission"]["version"], 2);
  EXPECT_EQ(ours["mission"]["firmwareType"], 12);
  EXPECT_EQ(ours["mission"]["vehicleType"], 2);
  EXPECT_EQ(ours["geoFence"]["version"], 2);
  EXPECT_EQ(ours["rallyPoints"]["version"], 2);
  EXPECT_EQ(ours["mission"]["plannedHomePosition"], json::array({50.7260, 7.0863, 60.0}));

  // Key sets per item kind, as QGC writes them: positional items carry the three altitude keys,
  // command items (camera, RTL) do not; ours add "vantage" (the predicted timing) to positional
  // items, a key QGC's and MAVSDK's loaders leave alone.
  std::set<std::string> nav_keys = keys(square["mission"]["items"][0]);
  std::set<std::string> cmd_keys;
  for (const json& item : sample["mission"]["items"])
    if (item["command"] == 2000) cmd_keys = keys(item);
  ASSERT_EQ(nav_keys.size(), 9u);
  ASSERT_EQ(cmd_keys.size(), 6u);
  nav_keys.insert("vantage");
  const json& items = ours["mission"]["items"];
  int jump = 1;
  for (const json& item : items) {
    EXPECT_EQ(item["doJumpId"], jump++);
    EXPECT_EQ(item["type"], "SimpleItem");
    EXPECT_EQ(item["autoContinue"], true);
    ASSERT_TRUE(item["params"].is_array());
    EXPECT_EQ(item["params"].size(), 7u);
    const int command = item["command"];
    const bool nav = command == 16 || command == 21 || command == 22;
    EXPECT_EQ(keys(item), nav ? nav_keys : cmd_keys) << item.dump();
    EXPECT_EQ(item["frame"], nav ? 3 : 2);
    for (const json& p : item["params"]) EXPECT_TRUE(p.is_number() || p.is_null());
    if (nav) {
      EXPECT_EQ(item["AltitudeMode"], 1);
      EXPECT_TRUE(item["AMSLAltAboveTerrain"].is_null());
      for (int k = 4; k < 7; ++k) EXPECT_TRUE(item["params"][k].is_number());
      EXPECT_EQ(item["Altitude"], item["params"][6]);
    }
  }
  // Sequence: take-off, then per view gimbal (205), waypoint (16), photo (2000); land (21).
  ASSERT_EQ(items.size(), 1u + 8u * 3u + 1u);
  EXPECT_EQ(items[0]["command"], 22);
  EXPECT_EQ(items[1]["command"], 205);
  EXPECT_EQ(items[2]["command"], 16);
  EXPECT_EQ(items[3]["command"], 2000);
  EXPECT_EQ(items[25]["command"], 21);
  EXPECT_EQ(items[25]["Altitude"], 0);
  EXPECT_EQ(items[1]["params"], json::array({-30.0, 0, 0, 0, 0, 0, 2}));
  EXPECT_EQ(items[3]["params"], json::array({0, 0, 1, 0, 0, 0, 0}));  // as QGC writes it
  EXPECT_TRUE(items[0]["params"][3].is_null());

  // Geofence: one inclusion polygon with 4 [lat, lon] vertices.
  const json& fence = ours["geoFence"]["polygons"];
  ASSERT_EQ(fence.size(), 1u);
  EXPECT_EQ(fence[0]["inclusion"], true);
  EXPECT_EQ(fence[0]["version"], 1);
  EXPECT_EQ(fence[0]["polygon"].size(), 4u);
}

// Each positional item carries the timing of its waypoint, rounded to the millisecond. The first
// view of the square plan is 10 m east of the take-off point, 20 m up, at 2 m/s: ETA 5 s, home
// sqrt(10^2 + 20^2) / 2 = 11.180 s away, margin 1200 - 5 - 11.180 = 1183.820 s.
TEST(ExportQgc, PositionalItemsCarryTheWaypointTiming) {
  const mission::MissionPlan plan = test::squarePlan();
  const json items = json::parse(qgcPlanText(plan, Firmware::Px4))["mission"]["items"];
  ASSERT_EQ(items[2]["command"], 16);
  const json& t = items[2]["vantage"];
  EXPECT_EQ(t["waypoint"], 1);
  EXPECT_EQ(t["kind"], "view");
  EXPECT_DOUBLE_EQ(t["eta_s"].get<double>(), 5.0);
  EXPECT_DOUBLE_EQ(t["time_home_s"].get<double>(), 11.18);
  EXPECT_DOUBLE_EQ(t["margin_s"].get<double>(), 1183.82);
  int positional = 0;
  for (const json& item : items) {
    if (!item.contains("Altitude")) {
      EXPECT_FALSE(item.contains("vantage")) << item.dump();  // commands have no waypoint of their own
      continue;
    }
    const auto& w = plan.waypoints[item["vantage"]["waypoint"].get<std::size_t>()];
    EXPECT_NEAR(item["vantage"]["eta_s"].get<double>(), w.eta_s, 5e-4);
    EXPECT_NEAR(item["vantage"]["margin_s"].get<double>(), w.margin_s, 5e-4);
    ++positional;
  }
  EXPECT_EQ(positional, static_cast<int>(plan.waypoints.size()));
}

TEST(ExportQgc, Px4HeadingInParam4AndPositionsRoundTrip) {
  const mission::MissionPlan plan = test::squarePlan();
  const json items = json::parse(qgcPlanText(plan, Firmware::Px4))["mission"]["items"];
  const GeodeticFrame frame(plan.home);
  // First view at home + (10, 0) looks west (ENU yaw pi): compass 270.
  EXPECT_NEAR(items[2]["params"][3].get<double>(), 270.0, 1e-9);
  // Second view at home + (10, 10) looks south-west: compass 225.
  EXPECT_NEAR(items[5]["params"][3].get<double>(), 225.0, 1e-9);
  int k = 1;
  for (const json& item : items) {
    if (item["command"] != 16) continue;
    const mission::Waypoint& w = plan.waypoints[k++];
    const Eigen::Vector3d enu =
        frame.toLocal(item["params"][4].get<double>(), item["params"][5].get<double>(),
                      plan.home.altitude_amsl_m + item["params"][6].get<double>());
    const Eigen::Vector3d expected = w.position_m - Eigen::Vector3d(0, -23, 0);
    EXPECT_LT((enu.head<2>() - expected.head<2>()).norm(), 1e-6);
    EXPECT_NEAR(item["params"][6].get<double>(), 20.0, 1e-12);
  }
  EXPECT_EQ(k, 9);
}

TEST(ExportQgc, ArduPilotUsesConditionYawAndDigicam) {
  const json plan = json::parse(qgcPlanText(test::squarePlan(), Firmware::ArduPilot));
  EXPECT_EQ(plan["mission"]["firmwareType"], 3);
  const json& items = plan["mission"]["items"];
  ASSERT_EQ(items.size(), 1u + 8u * 4u + 1u);
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (items[i]["command"] != 16) continue;
    ASSERT_GE(i, 2u);
    EXPECT_EQ(items[i - 2]["command"], 115);  // CONDITION_YAW, then the gimbal, then the waypoint
    EXPECT_EQ(items[i - 1]["command"], 205);
    EXPECT_EQ(items[i + 1]["command"], 203);
    EXPECT_TRUE(items[i]["params"][3].is_null());  // ArduPilot ignores param 4
    EXPECT_EQ(items[i + 1]["params"], json::array({0, 0, 0, 0, 1, 0, 0}));
  }
  EXPECT_NEAR(items[1]["params"][0].get<double>(), 270.0, 1e-9);
  EXPECT_EQ(items[1]["params"][3], 0);  // absolute angle
}

TEST(ExportQgc, ReturnToLaunchWhenThePlanDoesNotLand) {
  mission::MissionPlan plan = test::squarePlan();
  plan.waypoints.pop_back();
  plan.geofence_m.clear();
  const json j = json::parse(qgcPlanText(plan, Firmware::Px4));
  EXPECT_EQ(j["mission"]["items"].back()["command"], 20);
  EXPECT_EQ(j["mission"]["items"].back()["frame"], 2);
  EXPECT_TRUE(j["geoFence"]["polygons"].empty());
  // Where no return could be planned (status no_return) nothing unchecked is added: the mission
  // ends at its last waypoint, where the autopilot holds.
  plan.return_planned = false;
  const json k = json::parse(qgcPlanText(plan, Firmware::Px4));
  EXPECT_EQ(k["mission"]["items"].size() + 1, j["mission"]["items"].size());
  EXPECT_NE(k["mission"]["items"].back()["command"], 20);
}

TEST(ExportQgc, RejectsNonFiniteWaypoints) {
  mission::MissionPlan plan = test::squarePlan();
  plan.waypoints[3].yaw_rad = std::nan("");
  try {
    qgcPlanText(plan, Firmware::Px4);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "mission plan: waypoint 3 has a position, yaw or gimbal pitch that is not finite");
  }
  EXPECT_THROW(qgcPlanText(mission::MissionPlan{}, Firmware::Px4), InputError);
}

TEST(ExportQgc, FirmwareNames) {
  EXPECT_EQ(parseFirmware("px4"), Firmware::Px4);
  EXPECT_EQ(parseFirmware("ardupilot"), Firmware::ArduPilot);
  try {
    parseFirmware("apm");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "--firmware = \"apm\": must be one of px4, ardupilot");
  }
}

}  // namespace
}  // namespace vantage::io
