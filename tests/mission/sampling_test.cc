#include "mission/sampling.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/error.h"

namespace vantage::mission {
namespace {

geometry::Path path(std::vector<Eigen::Vector3d> p) {
  geometry::Path out;
  out.points_m = std::move(p);
  return out;
}

// MODEL's clock: every leg at `cruise` along its 3-D length.
MissionOptions speeds(double cruise, double climb = 0.0, double descent = 0.0) {
  MissionOptions o;
  o.cruise_speed_mps = cruise;
  o.climb_speed_mps = climb;
  o.descent_speed_mps = descent;
  return o;
}

TEST(SamplePath, StraightPathAtTwentyHertz) {
  // 2 m at 1 m/s, 20 Hz: 41 poses 5 cm apart, the last one exactly at the end.
  const auto poses = samplePath(path({{0, 0, 3}, {2, 0, 3}}), speeds(1.0), 20.0, 10.0, {1, 5}, degToRad(45));
  ASSERT_EQ(poses.size(), 41u);
  for (std::size_t k = 0; k < poses.size(); ++k) {
    EXPECT_NEAR(poses[k].t_s, 10.0 + 0.05 * k, 1e-12);
    EXPECT_NEAR((poses[k].pose.position_m - Eigen::Vector3d(0.05 * k, 0, 3)).norm(), 0.0, 1e-12);
    EXPECT_DOUBLE_EQ(poses[k].pose.pitch_rad, degToRad(45));
  }
  // Yaw towards the axis through (1, 5): from (0, 0) that is atan2(5, 1); from (1, 0) north.
  EXPECT_NEAR(poses[0].pose.yaw_rad, std::atan2(5.0, 1.0), 1e-12);
  EXPECT_NEAR(poses[20].pose.yaw_rad, kPi / 2, 1e-12);
  EXPECT_NEAR(poses[40].pose.yaw_rad, std::atan2(5.0, -1.0), 1e-12);
}

TEST(SamplePath, CornersAreFollowedAtConstantSpeed) {
  // L-shaped 2 m path, 2 m/s, 4 Hz: 0.5 m steps, the third sample on the corner.
  const auto poses = samplePath(path({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}), speeds(2.0), 4.0, 0.0, {0, 0}, 0.0);
  ASSERT_EQ(poses.size(), 5u);
  const Eigen::Vector3d expected[5] = {{0, 0, 0}, {0.5, 0, 0}, {1, 0, 0}, {1, 0.5, 0}, {1, 1, 0}};
  for (int k = 0; k < 5; ++k) {
    EXPECT_NEAR((poses[k].pose.position_m - expected[k]).norm(), 0.0, 1e-12) << k;
    EXPECT_NEAR(poses[k].t_s, 0.25 * k, 1e-12);
  }
}

TEST(SamplePath, EndIsAlwaysSampled) {
  // 1 m at 0.3 m per frame: 0, 0.3, 0.6, 0.9, then the end at t = 1 s.
  const auto poses = samplePath(path({{0, 0, 0}, {0, 1, 0}}), speeds(3.0), 10.0, 0.0, {5, 5}, 0.1);
  ASSERT_EQ(poses.size(), 5u);
  EXPECT_NEAR(poses[3].pose.position_m.y(), 0.9, 1e-12);
  EXPECT_NEAR(poses[3].t_s, 0.3, 1e-12);
  EXPECT_EQ(poses[4].pose.position_m, Eigen::Vector3d(0, 1, 0));
  EXPECT_NEAR(poses[4].t_s, 1.0 / 3.0, 1e-12);
}

TEST(SamplePath, DegenerateAndBadInput) {
  EXPECT_TRUE(samplePath(path({}), speeds(1.0), 20.0, 0.0, {0, 0}, 0.0).empty());
  const auto one = samplePath(path({{3, 4, 5}}), speeds(1.0), 20.0, 7.0, {0, 0}, 0.0);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].t_s, 7.0);
  try {
    samplePath(path({{0, 0, 0}}), speeds(0.0), 20.0, 0.0, {0, 0}, 0.0);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "samplePath cruise_speed_mps = 0: must be > 0");
  }
}

TEST(SamplePath, ClimbsAndDescentsAtTheirOwnRates) {
  // Up 5 m at 2.5 m/s (2 s), 10 m east at 5 m/s (2 s), down 3 m at 1.5 m/s (2 s); 1 Hz.
  const auto poses = samplePath(path({{0, 0, 0}, {0, 0, 5}, {10, 0, 5}, {10, 0, 2}}), speeds(5.0, 2.5, 1.5), 1.0,
                                100.0, {0, 0}, 0.0);
  const Eigen::Vector3d expected[7] = {{0, 0, 0}, {0, 0, 2.5}, {0, 0, 5}, {5, 0, 5}, {10, 0, 5}, {10, 0, 3.5}, {10, 0, 2}};
  const double arc[7] = {0, 2.5, 5, 10, 15, 16.5, 18};
  ASSERT_EQ(poses.size(), 7u);
  for (int k = 0; k < 7; ++k) {
    EXPECT_NEAR((poses[k].pose.position_m - expected[k]).norm(), 0.0, 1e-12) << k;
    EXPECT_NEAR(poses[k].t_s, 100.0 + k, 1e-12);
    EXPECT_NEAR(poses[k].arc_m, arc[k], 1e-12) << k;
  }
  // A climbing leg: 8 m east and 6 m up takes max(8 / 4, 6 / 2) = 3 s, not 10 m / 4 m/s.
  const auto slope = samplePath(path({{0, 0, 0}, {8, 0, 6}}), speeds(4.0, 2.0, 1.0), 1.0, 0.0, {0, 0}, 0.0);
  ASSERT_EQ(slope.size(), 4u);
  EXPECT_NEAR(slope.back().t_s, 3.0, 1e-12);
  EXPECT_NEAR((slope[1].pose.position_m - Eigen::Vector3d(8.0 / 3, 0, 2)).norm(), 0.0, 1e-12);
}

TEST(LegTime, LongerOfTheHorizontalRunAndTheVerticalOne) {
  MissionOptions o = speeds(5.0, 2.5, 1.5);
  EXPECT_DOUBLE_EQ(o.legTimeS({0, 0, 0}, {10, 0, 0}), 2.0);   // level: 10 m at 5 m/s
  EXPECT_DOUBLE_EQ(o.legTimeS({0, 0, 0}, {0, 0, 10}), 4.0);   // straight up at 2.5 m/s
  EXPECT_DOUBLE_EQ(o.legTimeS({0, 0, 10}, {0, 0, 0}), 10.0 / 1.5);  // straight down at 1.5 m/s
  EXPECT_DOUBLE_EQ(o.legTimeS({0, 0, 0}, {30, 40, -3}), 10.0);  // 50 m level run: 10 s; 3 m down: 2 s
  EXPECT_DOUBLE_EQ(o.legTimeS({0, 0, 0}, {3, 4, -15}), 10.0);   // 5 m: 1 s; 15 m down: 10 s
  o.useModelSpeeds();  // MODEL 6: 1 m/s along the 3-D length
  EXPECT_DOUBLE_EQ(o.legTimeS({0, 0, 0}, {3, 4, -12}), 13.0);
  o = speeds(2.0, 0.0, 1.0);  // no climb rate: climbs along the 3-D length at cruise speed
  EXPECT_DOUBLE_EQ(o.legTimeS({0, 0, 0}, {0, 6, 8}), 5.0);
  EXPECT_DOUBLE_EQ(o.legTimeS({0, 6, 8}, {0, 0, 0}), 8.0);
}

}  // namespace
}  // namespace vantage::mission
