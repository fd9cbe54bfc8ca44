#include "io/geodetic.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/error.h"
#include "io/export_common.h"

namespace vantage::io {
namespace {

TEST(GeodeticFrame, HomeIsTheOrigin) {
  const GeodeticFrame frame(50.7260, 7.0863, 60.0);
  const Eigen::Vector3d enu = frame.toLocal(50.7260, 7.0863, 60.0);
  EXPECT_NEAR(enu.norm(), 0.0, 1e-9);
  const GeodeticPoint p = frame.toGeodetic(Eigen::Vector3d::Zero());
  EXPECT_NEAR(p.latitude_deg, 50.7260, 1e-12);
  EXPECT_NEAR(p.longitude_deg, 7.0863, 1e-12);
  EXPECT_NEAR(p.altitude_amsl_m, 60.0, 1e-9);
}

TEST(GeodeticFrame, RoundTripBelowAMicrometre) {
  const GeodeticFrame frame(50.7260, 7.0863, 60.0);
  for (const Eigen::Vector3d& enu :
       {Eigen::Vector3d(10, -23, 20), Eigen::Vector3d(-850, 420, 120), Eigen::Vector3d(999, 999, 0.5),
        Eigen::Vector3d(-3, -1000, 35)}) {
    const GeodeticPoint g = frame.toGeodetic(enu);
    const Eigen::Vector3d back = frame.toLocal(g.latitude_deg, g.longitude_deg, g.altitude_amsl_m);
    EXPECT_LT((back - enu).norm(), 1e-6) << enu.transpose();
  }
}

// Independent check: 0.001 deg of latitude is the meridian radius of curvature
// M = a (1 - e^2) / (1 - e^2 sin^2 phi)^1.5 times the angle (WGS84 a, f).
TEST(GeodeticFrame, NorthOffsetMatchesMeridianRadius) {
  const double lat = 50.7260;
  const GeodeticFrame frame(lat, 7.0863, 60.0);
  const double a = 6378137.0, f = 1.0 / 298.257223563, e2 = f * (2 - f);
  const double s = std::sin(lat * M_PI / 180.0);
  const double m = a * (1 - e2) / std::pow(1 - e2 * s * s, 1.5);
  const double expected = (m + 60.0) * 0.001 * M_PI / 180.0;  // about 111.2 m
  const Eigen::Vector3d enu = frame.toLocal(lat + 0.001, 7.0863, 60.0);
  EXPECT_NEAR(enu.y(), expected, 2e-3);
  EXPECT_NEAR(enu.x(), 0.0, 1e-6);
  EXPECT_NEAR(enu.z(), -enu.y() * enu.y() / (2 * 6371000.0), 1e-4);  // the earth curves away
}

TEST(GeodeticFrame, RejectsAHomeOutOfRange) {
  try {
    GeodeticFrame frame(95.0, 7.0, 60.0);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "home.latitude_deg = 95: must be in [-90, 90]");
  }
}

TEST(CompassHeading, FromEnuYaw) {
  EXPECT_NEAR(compassHeadingDeg(0.0), 90.0, 1e-12);           // east
  EXPECT_NEAR(compassHeadingDeg(M_PI / 2), 0.0, 1e-12);       // north
  EXPECT_NEAR(compassHeadingDeg(M_PI), 270.0, 1e-12);         // west
  EXPECT_NEAR(compassHeadingDeg(-M_PI / 2), 180.0, 1e-12);    // south
  EXPECT_NEAR(compassHeadingDeg(3 * M_PI / 4), 315.0, 1e-12); // north-west
  EXPECT_NEAR(compassHeadingSignedDeg(3 * M_PI / 4), -45.0, 1e-12);
  EXPECT_NEAR(compassHeadingSignedDeg(-M_PI / 2), 180.0, 1e-12);
}

TEST(UtmZone, NamesAndEpsgCodes) {
  EXPECT_EQ(parseUtmZone("32N", "--prior-utm").name(), "32N");
  EXPECT_EQ(parseUtmZone("33s", "--prior-utm").name(), "33S");
  EXPECT_EQ(parseUtmZone("EPSG:32632", "--prior-utm").name(), "32N");
  EXPECT_EQ(parseUtmZone("epsg:32760", "--prior-utm").name(), "60S");
  for (const char* bad : {"61N", "0N", "32", "32X", "N", "EPSG:32661", "EPSG:32500", "EPSG:4326", "32NN", ""}) {
    try {
      parseUtmZone(bad, "--prior-utm");
      ADD_FAILURE() << bad;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.field(), "--prior-utm");
      EXPECT_EQ(std::string(e.what()), std::string("--prior-utm = \"") + bad +
                                           "\": must be a UTM zone of WGS84, 1-60 with N or S (\"32N\"), or "
                                           "EPSG:326zz (north) / EPSG:327zz (south)");
    }
  }
}

// UTM positions and their WGS84 coordinates from proj4js 2.x (an independent implementation of
// the transverse Mercator projection): proj4("+proj=utm +zone=32 +datum=WGS84", "EPSG:4326", ...).
TEST(UtmZone, ToWorldAgreesWithProj4) {
  const GeodeticFrame frame(50.7260, 7.0863, 60.0);
  const UtmZone z32 = parseUtmZone("32N", "zone");
  const Eigen::Vector2d home_xy(3.0, -4.0);
  const auto to_world = utmToWorld(frame, z32, Eigen::Vector3d::Zero(), home_xy, "m.obj");
  const double utm[4][2] = {{364950, 5621120}, {364960, 5621120}, {364960, 5621130}, {364950, 5621130}};
  const double wgs84[4][2] = {{50.7261638515, 7.0865476436}, {50.7261661759, 7.0866892441},
                              {50.7262560550, 7.0866855822}, {50.7262537306, 7.0865439815}};
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d w = to_world(Eigen::Vector3d(utm[k][0], utm[k][1], 68.0));
    Eigen::Vector3d expected = frame.toLocal(wgs84[k][0], wgs84[k][1], 68.0);
    expected.head<2>() += home_xy;
    EXPECT_LT((w - expected).norm(), 1e-3) << k;  // 1e-10 deg of the printed values: 0.01 mm
  }
  // The grid is turned against ENU by the meridian convergence, (7.09 - 9) deg * sin(50.73 deg) =
  // -1.48 deg here to first order: a grid-east edge points 1.48 deg north of ENU east.
  const Eigen::Vector3d a = to_world(Eigen::Vector3d(364950, 5621120, 60)),
                        b = to_world(Eigen::Vector3d(364960, 5621120, 60));
  EXPECT_NEAR(std::atan2(b.y() - a.y(), b.x() - a.x()) * 180.0 / M_PI, 1.48, 0.01);
  // The offset is added first.
  const auto shifted = utmToWorld(frame, z32, Eigen::Vector3d(364900, 5621100, 50), home_xy, "m.obj");
  EXPECT_LT((shifted(Eigen::Vector3d(50, 20, 18)) - to_world(Eigen::Vector3d(364950, 5621120, 68))).norm(), 1e-9);
  // Southern hemisphere: (448949.4657, 7401039.8017) in 33S is (-23.5, 14.5) (proj4js).
  const GeodeticFrame namibia(-23.5, 14.5, 0.0);
  const auto south = utmToWorld(namibia, parseUtmZone("EPSG:32733", "zone"), Eigen::Vector3d::Zero(),
                                Eigen::Vector2d::Zero(), "m.obj");
  EXPECT_LT(south(Eigen::Vector3d(448949.4657, 7401039.8017, 0)).norm(), 1e-3);
  try {
    to_world(Eigen::Vector3d(5.0e6, 5621120, 0));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "m.obj: easting 5000000.0 m, northing 5621120.0 m is outside UTM zone 32N (eastings "
                           "0-1000 km, northings 0-10000 km in the hemisphere)");
  }
}

}  // namespace
}  // namespace vantage::io
