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

}  // namespace
}  // namespace vantage::io
