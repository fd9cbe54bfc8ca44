#include "io/export_wpl.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "export_test_plan.h"
#include "io/geodetic.h"

namespace vantage::io {
namespace {

const char* kFixtures[] = {"/qgc/MissionPlanner.waypoints", "/ardupilot/CMAC-copter-circuit.txt"};

TEST(ExportWpl, TwelveTabColumnsAndTheHeaderOfTheFixtures) {
  const std::string ours = wplText(test::squarePlan(), Firmware::ArduPilot);
  const std::vector<std::string> lines = test::splitLines(ours);
  for (const char* name : kFixtures) {
    const std::string fixture = test::readText(test::formatsDir() + name);
    const std::vector<std::string> flines = test::splitLines(fixture);
    EXPECT_EQ(lines[0], flines[0]) << name;
    for (std::size_t i = 1; i < flines.size(); ++i)
      EXPECT_EQ(test::split(flines[i], '\t').size(), 12u) << name << ":" << i + 1;
    EXPECT_NE(fixture.find("\r\n"), std::string::npos);  // Mission Planner writes CRLF; so do we
    EXPECT_NO_THROW(parseWpl(fixture, name));
  }
  EXPECT_NE(ours.find("\r\n"), std::string::npos);
  EXPECT_EQ(ours.find("nan"), std::string::npos);
  EXPECT_EQ(ours.find("inf"), std::string::npos);
  for (std::size_t i = 1; i < lines.size(); ++i)
    EXPECT_EQ(test::split(lines[i], '\t').size(), 12u) << i + 1;
  // Home row first: index 0, current 1, frame 0 (absolute), NAV_WAYPOINT, AMSL altitude, as the
  // Mission Planner fixture's row 0.
  const std::vector<std::string> home = test::split(lines[1], '\t');
  EXPECT_EQ(home[0], "0");
  EXPECT_EQ(home[1], "1");
  EXPECT_EQ(home[2], "0");
  EXPECT_EQ(home[3], "16");
  EXPECT_EQ(home[8], "50.72600000");
  EXPECT_EQ(home[9], "7.08630000");
  EXPECT_EQ(home[10], "60.000000");
  // Next: take-off row, relative frame 3, 20 m.
  const std::vector<std::string> takeoff = test::split(lines[2], '\t');
  EXPECT_EQ(takeoff[0], "1");
  EXPECT_EQ(takeoff[1], "0");
  EXPECT_EQ(takeoff[2], "3");
  EXPECT_EQ(takeoff[3], "22");
  EXPECT_EQ(takeoff[7], "0.000000");  // null param written as 0
  EXPECT_EQ(takeoff[10], "20.000000");
  EXPECT_EQ(takeoff[11], "1");
}

TEST(ExportWpl, RoundTripPositionsWithin1e7Degrees) {
  const mission::MissionPlan plan = test::squarePlan();
  const std::vector<WplRow> rows = parseWpl(wplText(plan, Firmware::Px4), "ours");
  const GeodeticFrame frame(plan.home);
  std::size_t k = 0;
  for (const WplRow& r : rows) {
    if (r.index == 0 || !(r.command == 16 || r.command == 22 || r.command == 21)) continue;
    const mission::Waypoint& w = plan.waypoints[k++];
    const GeodeticPoint g = frame.toGeodetic(w.position_m - Eigen::Vector3d(0, -23, 0));
    EXPECT_NEAR(r.latitude_deg, g.latitude_deg, 1e-7);
    EXPECT_NEAR(r.longitude_deg, g.longitude_deg, 1e-7);
    EXPECT_NEAR(r.altitude_m, r.command == 21 ? 0.0 : w.position_m.z(), 1e-6);
  }
  EXPECT_EQ(k, plan.waypoints.size());
  for (std::size_t i = 0; i < rows.size(); ++i) EXPECT_EQ(rows[i].index, static_cast<int>(i));
}

TEST(ExportWpl, ParserRejectsBadRows) {
  try {
    parseWpl("QGC WPL 110\r\n0\t1\t0\t16\t0\t0\t0\t0\t1\t2\t3\r\n", "m.waypoints");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "m.waypoints:2: has 11 TAB-separated columns, expected 12");
  }
  EXPECT_THROW(parseWpl("QGC WPL 120\n", "m"), InputError);
  EXPECT_THROW(parseWpl("QGC WPL 110\n0\t1\t0\t16\t0\t0\t0\tnan\t1\t2\t3\t1\n", "m"), InputError);
}

}  // namespace
}  // namespace vantage::io
