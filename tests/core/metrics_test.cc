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
