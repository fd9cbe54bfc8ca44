#include "core/metrics.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/synthetic.h"

namespace vantage {
namespace {

TEST(Metrics, GlobalUncertaintyAndExploredByHand) {
  Box b;
  b.min_m = Eigen::Vector3d::Zero();
  b.max_m = Eigen::Vector3d::Constant(1.0);
  MapOptions m;
  VoxelGrid g(b, m);  // 2 x 2 x 2
  EXPECT_DOUBLE_EQ(globalUncertainty(g), 1.0);
  EXPECT_EQ(exploredVoxels(g), 0);
  g.setLogOdds(0, logit(0.4));  // free: sigma_v^2 = 0
  EXPECT_DOUBLE_EQ(globalUncertainty(g), 7.0 / 8.0);
  g.setLogOdds(1, logit(0.7));  // occupied without surface data: sigma_max^2
  EXPECT_DOUBLE_EQ(voxelUncertainty(g, 1), 1e7);
  const std::int32_t s = g.ensureSlot(1);
  Eigen::Matrix3d c = Eigen::Vector3d(1.0, 2.0, 3.0).asDiagonal();
  g.setCovariance(s, c);
  EXPECT_NEAR(voxelUncertainty(g, 1), 3.0, 1e-12);  // lambda_max
  EXPECT_NEAR(globalUncertainty(g), (6.0 * 1e7 + 3.0) / (8.0 * 1e7), 1e-15);
  EXPECT_EQ(exploredVoxels(g), 2);
  g.setCovariance(s, Eigen::Matrix3d::Identity() * 0.005);  // sigma 0.07 m <= 0.1 m
  const SurfaceCoverage cov = surfaceCoverage(g, {1, 2, 3, 4});
  EXPECT_DOUBLE_EQ(cov.observed_frac, 0.25);
  EXPECT_DOUBLE_EQ(cov.good_frac, 0.25);
  EXPECT_THROW(surfaceCoverage(g, {8}), InputError);
}

// A hollow building of surface voxels in a 10 x 10 x 10 grid: walls at x = 2 and 7 and y = 2
// and 7 for z 0..5, a roof at z = 5, no floor (the ground closes it). Its inside is the
// 4 x 4 x 5 voxels x, y 3..6, z 0..4; a window in a wall opens the axis line behind it.
TEST(Metrics, TheSurfaceEnclosesTheBuildingsInsideOnly) {
  Box b;
  b.min_m = Eigen::Vector3d::Zero();
  b.max_m = Eigen::Vector3d::Constant(5.0);
  VoxelGrid g(b, MapOptions{});
  ASSERT_EQ(g.size(), 1000);
  auto building = [&](bool roof, bool window) {
    std::vector<std::int64_t> s;
    for (int z = 0; z <= 5; ++z)
      for (int y = 2; y <= 7; ++y)
        for (int x = 2; x <= 7; ++x) {
          const bool wall = z < 5 && (x == 2 || x == 7 || y == 2 || y == 7);
          if (window && x == 2 && y == 4 && z == 2) continue;
          if (wall || (roof && z == 5)) s.push_back(g.index(x, y, z));
        }
    return s;
  };
  const auto inside = enclosedVoxels(g, building(true, false));
  ASSERT_EQ(inside.size(), 80u);
  for (std::int64_t i : inside) {
    const Eigen::Vector3i k = g.key(i);
    EXPECT_TRUE(k.x() >= 3 && k.x() <= 6 && k.y() >= 3 && k.y() <= 6 && k.z() <= 4) << k.transpose();
  }
  // The window (2, 4, 2): the four voxels x = 3..6 on its line see out.
  EXPECT_EQ(enclosedVoxels(g, building(true, true)).size(), 76u);
  // Without the roof it is a courtyard, open to the sky.
  EXPECT_TRUE(enclosedVoxels(g, building(false, false)).empty());
  // Shares of Eq. (19): every voxel unknown, the inside holds 80 of 1000.
  EXPECT_DOUBLE_EQ(uncertaintyShare(g, inside), 0.08);
  g.setLogOdds(inside.front(), logit(0.4));  // one of them free
  EXPECT_DOUBLE_EQ(uncertaintyShare(g, inside), 0.079);
  EXPECT_DOUBLE_EQ(globalUncertainty(g) - uncertaintyShare(g, inside), 0.92);
  EXPECT_THROW(enclosedVoxels(g, {1000}), InputError);
}

TEST(Synthetic, DepthOfGroundBelowAndBenchmarkStateIsHalfExplored) {
  SyntheticScene scene;  // ground only
  CameraOptions c;
  Pose p;
  p.position_m = Eigen::Vector3d(0, 0, 7);
  p.pitch_rad = kPi / 2;
  const DepthFrame f = renderDepthFrame(scene, p, c, 4);
  EXPECT_NEAR(f.depth_m[1 * 4 + 1], 7.0, 1e-5);  // z-depth of a plane facing the camera
  EXPECT_NEAR(f.depth_m[0], 7.0, 1e-5);
  const VoxelGrid g = makeBenchmarkState(MapOptions{}, c, 32);
  const double explored = static_cast<double>(exploredVoxels(g)) / g.size();
  EXPECT_GT(explored, 0.05);
  EXPECT_LT(explored, 0.9);
  EXPECT_GT(g.numSlots(), 100);
}

}  // namespace
}  // namespace vantage
