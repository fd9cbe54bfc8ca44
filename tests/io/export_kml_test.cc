#include "io/export_kml.h"

#include <cstdlib>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "export_test_plan.h"
#include "io/geodetic.h"

namespace vantage::io {
namespace {

bool haveXmllint() { return std::system("command -v xmllint > /dev/null 2>&1") == 0; }

const std::string kSchema = std::string(VANTAGE_KML_SCHEMA_DIR) + "/ogckml22.xsd";

int xmllint(const std::string& path) {
  const std::string cmd =
      "xmllint --noout --nonet --schema '" + kSchema + "' '" + path + "' > '" + path + ".log' 2>&1";
  return std::system(cmd.c_str());
}

TEST(ExportKml, ValidatesAgainstTheOgcSchema) {
  if (!haveXmllint()) GTEST_SKIP() << "xmllint not installed (apt install libxml2-utils)";
  if (!std::ifstream(kSchema))
    GTEST_SKIP() << "no OGC KML 2.2 schema at " << kSchema << " (cmake -DVANTAGE_KML_SCHEMA_DIR=...)";
  const std::string dir = test::tempDir("kml");
  const std::string path = dir + "/mission.kml";
  writeKml(test::squarePlan(), path);
  EXPECT_EQ(xmllint(path), 0) << test::readText(path + ".log");
  // The check can fail: an element out of schema order is rejected.
  std::string text = test::readText(path);
  const std::size_t pos = text.find("<name>Flight path</name>");
  ASSERT_NE(pos, std::string::npos);
  text.insert(pos, "<altitudeMode>absolute</altitudeMode>");
  std::ofstream(dir + "/broken.kml") << text;
  EXPECT_NE(xmllint(dir + "/broken.kml"), 0);
}

TEST(ExportKml, PathPlacemarksAndTiming) {
  const mission::MissionPlan plan = test::squarePlan();
  const std::string kml = kmlText(plan);
  EXPECT_NE(kml.find("<LineString>\n        <altitudeMode>absolute</altitudeMode>"), std::string::npos);
  std::size_t placemarks = 0;
  for (std::size_t p = kml.find("<Placemark>"); p != std::string::npos; p = kml.find("<Placemark>", p + 1))
    ++placemarks;
  EXPECT_EQ(placemarks, 1u + 10u + 1u);  // path, waypoints, flight area
  for (const char* key : {"eta_s", "distance_m", "time_home_s", "margin_s", "after_critical"})
    EXPECT_NE(kml.find(std::string("<Data name=\"") + key + "\">"), std::string::npos) << key;
  // The take-off point: lon,lat at the start, 20 m above the home altitude of 60 m AMSL.
  const GeodeticPoint g = GeodeticFrame(plan.home).toGeodetic(Eigen::Vector3d(0, 0, 20));
  char expected[128];
  std::snprintf(expected, sizeof expected, "<coordinates>%.9f,%.9f,%.3f</coordinates>",
                g.longitude_deg, g.latitude_deg, g.altitude_amsl_m);
  EXPECT_NE(kml.find(expected), std::string::npos) << expected;
  EXPECT_NEAR(g.altitude_amsl_m, 80.0, 1e-3);
}

TEST(ExportGeoJson, FeatureCollectionRoundTrip) {
  const mission::MissionPlan plan = test::squarePlan();
  const nlohmann::json j = nlohmann::json::parse(geoJsonText(plan));
  EXPECT_EQ(j["type"], "FeatureCollection");
  EXPECT_EQ(j["altitude_datum"], "amsl");
  const nlohmann::json& f = j["features"];
  ASSERT_EQ(f.size(), 1u + 10u + 1u);
  EXPECT_EQ(f[0]["geometry"]["type"], "LineString");
  EXPECT_EQ(f[0]["geometry"]["coordinates"].size(), 10u);
  const GeodeticFrame frame(plan.home);
  for (std::size_t i = 0; i < 10; ++i) {
    const nlohmann::json& point = f[1 + i];
    EXPECT_EQ(point["type"], "Feature");
    EXPECT_EQ(point["geometry"]["type"], "Point");
    const nlohmann::json& c = point["geometry"]["coordinates"];
    ASSERT_EQ(c.size(), 3u);  // [lon, lat, alt]
    const Eigen::Vector3d back = frame.toLocal(c[1].get<double>(), c[0].get<double>(), c[2].get<double>());
    const Eigen::Vector3d expected = plan.waypoints[i].position_m - Eigen::Vector3d(0, -23, 0);
    EXPECT_LT((back - expected).norm(), 1e-6) << i;
    const nlohmann::json& p = point["properties"];
    EXPECT_DOUBLE_EQ(p["eta_s"].get<double>(), plan.waypoints[i].eta_s);
    EXPECT_DOUBLE_EQ(p["margin_s"].get<double>(), plan.waypoints[i].margin_s);
    EXPECT_DOUBLE_EQ(p["time_home_s"].get<double>(), plan.waypoints[i].time_home_s);
    EXPECT_DOUBLE_EQ(p["distance_m"].get<double>(), plan.waypoints[i].distance_m);
    EXPECT_EQ(p["after_critical"].get<bool>(), plan.waypoints[i].after_critical);
  }
  // Polygon: closed ring, counterclockwise (RFC 7946), 4 + 1 positions.
  const nlohmann::json& ring = f[11]["geometry"]["coordinates"][0];
  ASSERT_EQ(ring.size(), 5u);
  EXPECT_EQ(ring[0], ring[4]);
  double area2 = 0;
  for (std::size_t i = 0; i + 1 < ring.size(); ++i)
    area2 += ring[i][0].get<double>() * ring[i + 1][1].get<double>() -
             ring[i + 1][0].get<double>() * ring[i][1].get<double>();
  EXPECT_GT(area2, 0.0);
}

}  // namespace
}  // namespace vantage::io
