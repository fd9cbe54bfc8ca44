#include "io/export_litchi.h"

#include <cstdio>

#include <gtest/gtest.h>

#include "export_test_plan.h"

namespace vantage::io {
namespace {

TEST(ExportLitchi, HeaderByteIdenticalToTheFixture) {
  const std::string fixture = test::readText(test::formatsDir() + "/litchi/litchi_wp_waypoints.csv");
  const std::string first_line = fixture.substr(0, fixture.find('\n'));
  EXPECT_EQ(litchiHeader(), first_line);
  EXPECT_EQ(test::split(first_line, ',').size(), 46u);
  const std::vector<std::string> parts = litchiCsvParts(test::squarePlan());
  ASSERT_EQ(parts.size(), 1u);
  EXPECT_EQ(parts[0].substr(0, parts[0].find('\n')), first_line);
}

TEST(ExportLitchi, RowsHave46ColumnsAndOurConventions) {
  const std::vector<std::string> fixture =
      test::splitLines(test::readText(test::formatsDir() + "/litchi/litchi_wp_waypoints.csv"));
  for (std::size_t i = 1; i < fixture.size(); ++i) EXPECT_EQ(test::split(fixture[i], ',').size(), 46u);
  const std::vector<std::string> lines = test::splitLines(litchiCsvParts(test::squarePlan())[0]);
  ASSERT_EQ(lines.size(), 1u + 9u);  // header, take-off, 8 views (the landing is Litchi's RTH)
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> c = test::split(lines[i], ',');
    ASSERT_EQ(c.size(), 46u);
    for (const std::string& v : c) EXPECT_NO_THROW(std::stod(v)) << v;  // all numeric, no NaN
    EXPECT_EQ(lines[i].find("nan"), std::string::npos);
  }
  const std::vector<std::string> view = test::split(lines[2], ',');
  EXPECT_EQ(view[2], "20.00");    // altitude relative to home
  EXPECT_EQ(view[3], "270.00");   // heading: looks west
  EXPECT_EQ(view[4], "0.0");      // curvesize
  EXPECT_EQ(view[6], "2");        // gimbalmode interpolate
  EXPECT_EQ(view[7], "-30.00");   // gimbal pitch, negative down
  EXPECT_EQ(view[8], "0");        // stay ...
  EXPECT_EQ(view[9], "1500");     // ... 1500 ms
  EXPECT_EQ(view[10], "1");       // take photo
  EXPECT_EQ(view[12], "-1");      // no third action
  EXPECT_EQ(view[38], "0");       // altitudemode: relative to take-off
  EXPECT_EQ(view[39], "2.0");     // speed
  const std::vector<std::string> takeoff = test::split(lines[1], ',');
  EXPECT_EQ(takeoff[8], "-1");    // no action at the take-off waypoint
}

TEST(ExportLitchi, SplitsBeyond99WaypointsContinuingWhereThePreviousEnded) {
  const mission::MissionPlan plan = test::longPlan(250);  // 249 Litchi waypoints (no landing)
  const std::vector<std::string> parts = litchiCsvParts(plan);
  ASSERT_EQ(parts.size(), 3u);
  std::vector<std::vector<std::string>> lines;
  for (const std::string& p : parts) lines.push_back(test::splitLines(p));
  EXPECT_EQ(lines[0].size(), 1u + 99u);
  EXPECT_EQ(lines[1].size(), 1u + 99u);
  EXPECT_EQ(lines[2].size(), 1u + (249u - 99u - 98u + 1u));
  EXPECT_EQ(lines[1][1], lines[0].back());
  EXPECT_EQ(lines[2][1], lines[1].back());
  for (const auto& l : lines) EXPECT_EQ(l[0], litchiHeader());

  const std::string dir = test::tempDir("litchi");
  const std::vector<std::string> paths = writeLitchi(plan, dir + "/mission_litchi.csv");
  ASSERT_EQ(paths.size(), 3u);
  EXPECT_EQ(paths[0], dir + "/mission_litchi_1.csv");
  EXPECT_EQ(paths[2], dir + "/mission_litchi_3.csv");
  EXPECT_EQ(test::readText(paths[1]), parts[1]);
  const std::vector<std::string> one = writeLitchi(test::longPlan(100), dir + "/short.csv");
  ASSERT_EQ(one.size(), 1u);  // 99 Litchi waypoints fit into one file
  EXPECT_EQ(one[0], dir + "/short.csv");
}

}  // namespace
}  // namespace vantage::io
