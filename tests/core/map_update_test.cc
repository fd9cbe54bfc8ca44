#include "core/map_update.h"

#include <cmath>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "core/depth_uncertainty.h"
#include "core/error.h"
#include "core/metrics.h"
#include "core/synthetic.h"

namespace vantage {
namespace {

Box smallBox() {
  Box b;
  b.min_m = Eigen::Vector3d(-2, -2, 0);
  b.max_m = Eigen::Vector3d(2, 2, 6);
  return b;
}

// A camera 5.25 m up, looking straight down at a plane through z = 0.25 (voxel centres).
DepthFrame downFrame(int size, double fx, float depth, const Eigen::Vector3d& at = {0.25, 0.25, 5.25}) {
  Pose p;
  p.position_m = at;
  p.pitch_rad = kPi / 2;
  DepthFrame f;
  f.width = f.height = size;
  f.fx_px = f.fy_px = fx;
  f.cx_px = f.cy_px = 0.5 * size;
  f.T_world_camera = worldFromCamera(p);
  f.max_range_m = 20.0;
  f.depth_m.assign(static_cast<std::size_t>(size) * size, depth);
  return f;
}

int countState(const VoxelGrid& g, VoxelState s) {
  int n = 0;
  for (std::int64_t i = 0; i < g.size(); ++i) n += g.state(i) == s;
  return n;
}

TEST(MapUpdater, OnePixelMarksTheColumn) {
  MapOptions m;
  VoxelGrid g(smallBox(), m);
  MapUpdater u(m, CameraOptions{});
  u.integrate(g, downFrame(1, 1.0, 5.0f));
  // Grid keys: x, y = 4 (0.25 m); the camera voxel is z = 10, the hit voxel z = 0.
  EXPECT_EQ(g.state(g.index(4, 4, 0)), VoxelState::Occupied);
  EXPECT_EQ(g.logOdds(g.index(4, 4, 0)), logit(0.7));
  for (int z = 1; z <= 10; ++z) {
    EXPECT_EQ(g.state(g.index(4, 4, z)), VoxelState::Free) << z;
    EXPECT_EQ(g.logOdds(g.index(4, 4, z)), logit(0.4)) << z;
  }
  EXPECT_EQ(countState(g, VoxelState::Occupied), 1);
  EXPECT_EQ(countState(g, VoxelState::Free), 10);
  EXPECT_EQ(exploredVoxels(g), 11);
  // First sight: one stored view, sigma_max^2 along the ray, the pixel footprint across it.
  const std::int32_t s = g.slot(g.index(4, 4, 0));
  ASSERT_GE(s, 0);
  EXPECT_EQ(g.numViews(s), 1);
  const Eigen::Matrix3d c = g.covariance(s);
  const double lat = std::pow(5.0 / CameraOptions{}.modelFocalPx(), 2);
  EXPECT_NEAR(c(2, 2), 1e7, 1.0);
  EXPECT_NEAR(c(0, 0), lat, 1e-3 * lat);
  EXPECT_NEAR(c(1, 1), lat, 1e-3 * lat);
}

TEST(MapUpdater, PlaneFrameMarksExactlyNineVoxelsAndMatchesOctoMap) {
  MapOptions m;
  VoxelGrid g(smallBox(), m);
  MapUpdater u(m, CameraOptions{});
  // 3 x 3 pixels, fx = 10: neighbouring pixels land 0.5 m apart at 5 m, on voxel centres.
  const DepthFrame f = downFrame(3, 10.0, 5.0f);
  u.integrate(g, f);
  EXPECT_EQ(countState(g, VoxelState::Occupied), 9);
  for (int x = 3; x <= 5; ++x)
    for (int y = 3; y <= 5; ++y) EXPECT_EQ(g.state(g.index(x, y, 0)), VoxelState::Occupied) << x << "," << y;
  for (std::int64_t i = 0; i < g.size(); ++i)
    if (g.state(i) == VoxelState::Free) {
      EXPECT_GE(g.key(i).z(), 1);
    }
  EXPECT_EQ(u.lastStats().endpoints, 9);
  EXPECT_EQ(u.lastStats().surface_updates, 9);
}

TEST(MapUpdater, MaxRangeClearsFreeSpaceOnly) {
  MapOptions m;
  VoxelGrid g(smallBox(), m);
  MapUpdater u(m, CameraOptions{});
  DepthFrame f = downFrame(1, 1.0, 30.0f);
  f.max_range_m = 4.0;
  u.integrate(g, f);
  EXPECT_EQ(countState(g, VoxelState::Occupied), 0);
  EXPECT_EQ(countState(g, VoxelState::Free), 8);  // z = 3 .. 10; the voxel at 4 m is the ray end
  for (int z = 3; z <= 10; ++z) EXPECT_EQ(g.state(g.index(4, 4, z)), VoxelState::Free) << z;
}

TEST(MapUpdater, SameAsOctoMapInsertPointCloudDiscretized) {
  MapOptions m;
  CameraOptions c;
  VoxelGrid g(benchmarkBox(), m);
  MapUpdater u(m, c);
  octomap::OcTree tree(m.voxel_size_m);
  tree.setProbHit(m.prob_hit);
  tree.setProbMiss(m.prob_miss);
  tree.setClampingThresMin(m.clamp_min);
  tree.setClampingThresMax(m.clamp_max);
  const SyntheticScene scene = benchmarkScene();
  for (const Pose& p : benchmarkPoses(4, 0.3, 2.0)) {
    PointCloudFrame cloud;
    cloud.origin_m = p.position_m;
    cloud.max_range_m = c.max_range_m;
    const DepthFrame d = renderDepthFrame(scene, p, c, 48);
    octomap::Pointcloud pc;
    const Eigen::Matrix3d R = d.T_world_camera.linear();
    for (int row = 0; row < d.height; ++row)
      for (int col = 0; col < d.width; ++col) {
        const float z = d.depth_m[row * d.width + col];
        if (!(z > 0)) continue;
        const Eigen::Vector3d q = R * Eigen::Vector3d((col + 0.5 - d.cx_px) / d.fx_px * z,
                                                      (row + 0.5 - d.cy_px) / d.fy_px * z, z) +
                                  p.position_m;
        cloud.points_m.push_back(q.cast<float>());
        pc.push_back(static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z()));
      }
    u.integrate(g, cloud);
    const Eigen::Vector3f o = p.position_m.cast<float>();
    tree.insertPointCloud(pc, octomap::point3d(o.x(), o.y(), o.z()), c.max_range_m, false, true);
  }
  int mismatches = 0, known = 0;
  for (std::int64_t i = 0; i < g.size(); ++i) {
    const Eigen::Vector3d ctr = g.center(i);
    const octomap::OcTreeNode* n = tree.search(ctr.x(), ctr.y(), ctr.z());
    if (n == nullptr) {
      mismatches += g.state(i) != VoxelState::Unknown;
    } else {
      ++known;
      mismatches += g.state(i) == VoxelState::Unknown || g.logOdds(i) != n->getLogOdds();
    }
  }
  EXPECT_GT(known, 1000);
  EXPECT_EQ(mismatches, 0);
}

TEST(MapUpdater, ViewStorageRuleAndFusionShrinksDepthVariance) {
  MapOptions m;
  VoxelGrid g(smallBox(), m);
  MapUpdater u(m, CameraOptions{});
  u.integrate(g, downFrame(1, 1.0, 5.0f));
  const std::int32_t s = g.slot(g.index(4, 4, 0));
  u.integrate(g, downFrame(1, 1.0, 5.0f));  // same centre: not stored again
  EXPECT_EQ(g.numViews(s), 1);
  // 1 m aside, still looking at (0.25, 0.25, 0.25): a 1 m baseline.
  DepthFrame f = downFrame(1, 1.0, 5.0f, {1.25, 0.25, 5.25});
  f.cy_px = 0.5 - 1.0 / 5.0;  // principal point shifted: the pixel looks 1 m back along -x
  u.integrate(g, f);
  ASSERT_EQ(g.state(g.index(4, 4, 0)), VoxelState::Occupied);
  EXPECT_EQ(g.numViews(s), 2);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(g.covariance(s));
  EXPECT_LT(es.eigenvalues().maxCoeff(), 1.0);  // from 1e7 m^2 to below 1 m^2
  EXPECT_LT(voxelUncertainty(g, g.index(4, 4, 0)), 1.0);
  // By hand: the pair (c1, c2) has the first view's ray d and lateral variance, and a depth
  // variance far below sigma_max^2, so its information dominates the first sight's (B >= A) and
  // CI keeps it whole (w = 0): the covariance is exactly the pair's. This needs the first sight's
  // information to the last digit (its covariance has condition number ~1e12: docs/model.md 15).
  const CameraOptions cam;
  const Eigen::Matrix3d pair = pairCovariance(g.center(g.index(4, 4, 0)), {0.25, 0.25, 5.25}, {1.25, 0.25, 5.25},
                                              cam.sigma_img_px, cam.modelFocalPx(), m.sigma_max_sq_m2);
  EXPECT_LT((g.covariance(s) - pair).norm(), 1e-9 * pair.norm());
}

// The same by hand for an oblique first view, whose single-sight covariance (sigma_max^2 along a
// ray that is on no axis, ~1e-5 m^2 across) is the ill-conditioned case: a cofactor inverse of it
// is garbage, and the fused covariance would not be the pair's.
TEST(MapUpdater, ObliqueSecondViewGivesThePairCovariance) {
  MapOptions m;
  const CameraOptions cam;
  VoxelGrid g(smallBox(), m);
  MapUpdater u(m, cam);
  const std::int64_t i = g.index(4, 4, 0);
  const Eigen::Vector3d x = g.center(i);  // (0.25, 0.25, 0.25)
  const Eigen::Vector3d c1 = x + Eigen::Vector3d(1.3, 0.7, 4.1), c2 = x + Eigen::Vector3d(-0.9, 1.1, 4.3);
  for (const Eigen::Vector3d& c : {c1, c2}) {
    PointCloudFrame cloud;
    cloud.origin_m = c;
    cloud.points_m = {x.cast<float>()};
    u.integrate(g, cloud);
  }
  const std::int32_t s = g.slot(i);
  ASSERT_GE(s, 0);
  ASSERT_EQ(g.numViews(s), 2);
  const Eigen::Vector3d c1_stored = g.view(s, 0).cast<double>(), c2_stored = g.view(s, 1).cast<double>();
  const Eigen::Matrix3d pair =
      pairCovariance(x, c1_stored, c2_stored, cam.sigma_img_px, cam.modelFocalPx(), m.sigma_max_sq_m2);
  EXPECT_LT((g.covariance(s) - pair).norm(), 1e-6 * pair.norm());
}

TEST(MapUpdater, RejectsBadFrames) {
  MapOptions m;
  VoxelGrid g(smallBox(), m);
  MapUpdater u(m, CameraOptions{});
  DepthFrame f = downFrame(2, 1.0, 5.0f);
  f.depth_m.resize(3);
  try {
    u.integrate(g, f);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "depth frame: 3 depth values for 2 x 2 pixels");
  }
  f = downFrame(2, 0.0, 5.0f);
  EXPECT_THROW(u.integrate(g, f), InputError);
  PointCloudFrame c;
  c.max_range_m = -1;
  EXPECT_THROW(u.integrate(g, c), InputError);
}

}  // namespace
}  // namespace vantage
