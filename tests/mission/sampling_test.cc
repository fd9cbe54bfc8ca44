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

TEST(SamplePath, StraightPathAtTwentyHertz) {
  // 2 m at 1 m/s, 20 Hz: 41 poses 5 cm apart, the last one exactly at the end.
  const auto poses = samplePath(path({{0, 0, 3}, {2, 0, 3}}), 1.0, 20.0, 10.0, {1, 5}, degToRad(45));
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
  const auto poses = samplePath(path({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}), 2.0, 4.0, 0.0, {0, 0}, 0.0);
  ASSERT_EQ(poses.size(), 5u);
  const Eigen::Vector3d expected[5] = {{0, 0, 0}, {0.5, 0, 0}, {1, 0, 0}, {1, 0.5, 0}, {1, 1, 0}};
  for (int k = 0; k < 5; ++k) {
    EXPECT_NEAR((poses[k].pose.position_m - expected[k]).norm(), 0.0, 1e-12) << k;
    EXPECT_NEAR(poses[k].t_s, 0.25 * k, 1e-12);
  }
}

TEST(SamplePath, EndIsAlwaysSampled) {
  // 1 m at 0.3 m per frame: 0, 0.3, 0.6, 0.9, then the end at t = 1 s.
  const auto poses = samplePath(path({{0, 0, 0}, {0, 1, 0}}), 3.0, 10.0, 0.0, {5, 5}, 0.1);
  ASSERT_EQ(poses.size(), 5u);
  EXPECT_NEAR(poses[3].pose.position_m.y(), 0.9, 1e-12);
  EXPECT_NEAR(poses[3].t_s, 0.3, 1e-12);
  EXPECT_EQ(poses[4].pose.position_m, Eigen::Vector3d(0, 1, 0));
  EXPECT_NEAR(poses[4].t_s, 1.0 / 3.0, 1e-12);
}

TEST(SamplePath, DegenerateAndBadInput) {
  EXPECT_TRUE(samplePath(path({}), 1.0, 20.0, 0.0, {0, 0}, 0.0).empty());
  const auto one = samplePath(path({{3, 4, 5}}), 1.0, 20.0, 7.0, {0, 0}, 0.0);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].t_s, 7.0);
  try {
    samplePath(path({{0, 0, 0}}), 0.0, 20.0, 0.0, {0, 0}, 0.0);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "samplePath speed_mps = 0: must be > 0");
  }
}

}  // namespace
}  // namespace vantage::mission
