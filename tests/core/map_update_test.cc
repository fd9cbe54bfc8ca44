#include "core/map_update.h"

#include <algorithm>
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

// downFrame with a range of 4 m.
DepthFrame downFrame4m(int size, double fx, float depth) {
  DepthFrame f = downFrame(size, fx, depth);
  f.max_range_m = 4.0;
  return f;
}

VoxelState stateAt(const VoxelGrid& g, const Eigen::Vector3f& p) {
  const Eigen::Vector3i k = g.keyOf(p.cast<double>());
  return g.state(g.index(k.x(), k.y(), k.z()));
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
  const DepthFrame f = downFrame4m(1, 1.0, 30.0f);
  u.integrate(g, f);
  EXPECT_EQ(countState(g, VoxelState::Occupied), 0);
  EXPECT_EQ(countState(g, VoxelState::Free), 8);  // z = 3 .. 10; the voxel at 4 m is the ray end
  for (int z = 3; z <= 10; ++z) EXPECT_EQ(g.state(g.index(4, 4, z)), VoxelState::Free) << z;
}

// docs/model.md 27. A no-return pixel straight down from 5.25 m with a 4 m range crosses the
// voxels z = 10 .. 3 of its column (as MaxRangeClearsFreeSpaceOnly frees them for a far return):
// each counts the frame once, and the occupancy does not change.
TEST(MapUpdater, NoReturnPixelsCountTheUnknownVoxelsTheyCrossAndChangeNoOccupancy) {
  MapOptions m;
  VoxelGrid g(smallBox(), m);
  MapUpdater u(m, CameraOptions{});
  const DepthFrame f = downFrame4m(1, 1.0, 0.0f);
  u.integrate(g, f);
  EXPECT_EQ(countState(g, VoxelState::Unknown), g.size());
  for (std::int64_t i = 0; i < g.size(); ++i) EXPECT_EQ(g.logOdds(i), 0.0f);
  for (std::int64_t i = 0; i < g.size(); ++i) {
    const Eigen::Vector3i k = g.key(i);
    const bool column = k.x() == 4 && k.y() == 4 && k.z() >= 3 && k.z() <= 10;
    ASSERT_EQ(g.noReturnFrames(i), column ? 1 : 0) << k.transpose();
  }
  EXPECT_EQ(u.lastStats().no_return_rays, 1);
  EXPECT_EQ(u.lastStats().no_return_voxels, 8);
  u.integrate(g, f);
  EXPECT_EQ(g.noReturnFrames(g.index(4, 4, 3)), 2);
  // A voxel already known does not count: a return frees the column, then a no-return adds nothing.
  u.integrate(g, downFrame(1, 1.0, 5.0f));
  u.integrate(g, f);
  EXPECT_EQ(u.lastStats().no_return_voxels, 0);
  EXPECT_EQ(g.noReturnFrames(g.index(4, 4, 3)), 2);
}

// The no-return walk skips the rays that pass the box (docs/performance.md). Two 64 x 64 frames
// with a 116 deg field over an 8 m range: from 2 m off a corner of the box, towards it (many
// rays pass a whole side of the box, some its corner, the rest cross it), and from 7.3 m before
// a face, where the rays that reach the box end in its second layer of voxels (the walk leaves
// out the end voxel: they count the first layer only). Every voxel counts
// the frame exactly when OctoMap's own computeRayKeys, from the camera over the range, crosses
// it for some sampled pixel (a fresh map: nothing occupied to stop at).
TEST(MapUpdater, NoReturnCountsAreOctoMapsRayKeysWhetherOrNotTheRayPassesTheBox) {
  struct View {
    Eigen::Vector3d at;
    double yaw_rad;
    int min_missing, min_counted;
  };
  for (const View& view : {View{{-4.0, -3.9, 3.2}, kPi / 4, 64 * 64 / 4, 100},
                           View{{-9.3, 0.1, 3.2}, 0.0, 64 * 64 / 2, 4}}) {
    MapOptions m;
    VoxelGrid g(smallBox(), m);
    MapUpdater u(m, CameraOptions{});
    Pose p;
    p.position_m = view.at;
    p.yaw_rad = view.yaw_rad;  // level
    DepthFrame f;
    f.width = f.height = 64;
    f.fx_px = f.fy_px = 20.0;  // every pixel sampled: floor(20 * 0.5 / 8) = 1
    f.cx_px = f.cy_px = 32.0;
    f.T_world_camera = worldFromCamera(p);
    f.max_range_m = 8.0;
    f.depth_m.assign(64 * 64, 0.0f);
    u.integrate(g, f);
    EXPECT_EQ(u.lastStats().no_return_rays, 64 * 64);

    octomap::OcTree tree(m.voxel_size_m);
    std::vector<int> expected(static_cast<std::size_t>(g.size()), 0);
    const Eigen::Matrix3d R = f.T_world_camera.linear();
    const Eigen::Vector3f o = p.position_m.cast<float>();  // the box's corner is on the lattice
    int missing = 0;
    for (int row = 0; row < 64; ++row)
      for (int col = 0; col < 64; ++col) {
        const Eigen::Vector3d ray((col + 0.5 - 32.0) / 20.0, (row + 0.5 - 32.0) / 20.0, 1.0);
        const Eigen::Vector3f dir = (R * ray.normalized()).cast<float>();
        const Eigen::Vector3f end = o + dir * 8.0f;
        octomap::KeyRay keys;
        ASSERT_TRUE(tree.computeRayKeys(octomap::point3d(o.x(), o.y(), o.z()),
                                        octomap::point3d(end.x(), end.y(), end.z()), keys));
        bool in = false;
        for (const octomap::OcTreeKey& k : keys) {
          const octomap::point3d c = tree.keyToCoord(k);
          const Eigen::Vector3d centre(c.x(), c.y(), c.z());
          if (!g.box().contains(centre)) continue;
          const Eigen::Vector3i v = g.keyOf(centre);
          expected[static_cast<std::size_t>(g.index(v.x(), v.y(), v.z()))] = 1;
          in = true;
        }
        missing += !in;
      }
    EXPECT_GT(missing, view.min_missing) << view.at.transpose();
    int counted = 0;
    for (std::int64_t i = 0; i < g.size(); ++i) {
      ASSERT_EQ(g.noReturnFrames(i), expected[static_cast<std::size_t>(i)])
          << g.key(i).transpose() << " from " << view.at.transpose();
      counted += expected[static_cast<std::size_t>(i)];
    }
    EXPECT_GE(counted, view.min_counted) << view.at.transpose();
    EXPECT_EQ(u.lastStats().no_return_voxels, counted);
  }
}

TEST(MapUpdater, ANoReturnRayStopsAtAnOccupiedVoxel) {
  // A point cloud seen sideways makes voxel (4, 4, 4) occupied and leaves the column above it
  // unknown; the no-return ray down the column counts z = 10 .. 5 and stops there.
  MapOptions m;
  VoxelGrid g(smallBox(), m);
  MapUpdater u(m, CameraOptions{});
  PointCloudFrame cloud;
  cloud.origin_m = Eigen::Vector3d(1.75, 0.25, 2.25);
  cloud.points_m = {Eigen::Vector3f(0.25f, 0.25f, 2.25f)};
  u.integrate(g, cloud);
  ASSERT_EQ(g.state(g.index(4, 4, 4)), VoxelState::Occupied);
  const DepthFrame f = downFrame4m(1, 1.0, 0.0f);
  u.integrate(g, f);
  for (int z = 5; z <= 10; ++z) EXPECT_EQ(g.noReturnFrames(g.index(4, 4, z)), 1) << z;
  EXPECT_EQ(g.noReturnFrames(g.index(4, 4, 4)), 0);
  EXPECT_EQ(g.noReturnFrames(g.index(4, 4, 3)), 0);
  EXPECT_EQ(u.lastStats().no_return_voxels, 6);
}

TEST(MapUpdater, NoReturnPixelsAreSampledAVoxelApartAtRange) {
  // fx = 80 px, s = 0.5 m, range 4 m: every floor(80 * 0.5 / 4) = 10th pixel from the 5th, so a
  // 30 x 30 frame walks 3 x 3 of its no-return pixels; a frame whose only no-returns lie between
  // the samples walks none.
  MapOptions m;
  VoxelGrid g(smallBox(), m);
  MapUpdater u(m, CameraOptions{});
  const DepthFrame f = downFrame4m(30, 80.0, 0.0f);
  u.integrate(g, f);
  EXPECT_EQ(u.lastStats().no_return_rays, 9);
  DepthFrame between = downFrame4m(30, 80.0, 5.0f);
  for (int row = 0; row < 30; ++row)
    for (int col = 0; col < 30; ++col)
      if (row % 10 != 5 || col % 10 != 5) between.depth_m[row * 30 + col] = 0.0f;
  VoxelGrid h(smallBox(), m);
  u.integrate(h, between);
  EXPECT_EQ(u.lastStats().no_return_rays, 0);
  EXPECT_EQ(std::count_if(h.noReturnArray().begin(), h.noReturnArray().end(), [](std::uint8_t c) { return c > 0; }), 0);
}

// Four views of the benchmark scene integrated by MapUpdater and by OctoMap's
// insertPointCloud(..., discretize = true). Counts voxels whose state or log-odds differ, split
// by whether our map holds the voxel occupied with a surface estimate while OctoMap's log-odds is
// lower (a miss the surface rule withheld) or anything else.
struct OctoMapComparison {
  int known = 0, withheld = 0, other = 0;
  std::int64_t protected_misses = 0;
};
OctoMapComparison compareWithOctoMap(const MapOptions& m) {
  OctoMapComparison r;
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
    r.protected_misses += u.lastStats().protected_misses;
    const Eigen::Vector3f o = p.position_m.cast<float>();
    tree.insertPointCloud(pc, octomap::point3d(o.x(), o.y(), o.z()), c.max_range_m, false, true);
  }
  for (std::int64_t i = 0; i < g.size(); ++i) {
    const Eigen::Vector3d ctr = g.center(i);
    const octomap::OcTreeNode* n = tree.search(ctr.x(), ctr.y(), ctr.z());
    if (n == nullptr) {
      r.other += g.state(i) != VoxelState::Unknown;
      continue;
    }
    ++r.known;
    if (g.state(i) != VoxelState::Unknown && g.logOdds(i) == n->getLogOdds()) continue;
    const bool withheld = g.state(i) == VoxelState::Occupied && g.slot(i) >= 0 && n->getLogOdds() < g.logOdds(i);
    (withheld ? r.withheld : r.other) += 1;
  }
  return r;
}

TEST(MapUpdater, SameAsOctoMapInsertPointCloudDiscretized) {
  MapOptions m;
  m.protect_surface = false;  // OctoMap's rule: every voxel equal
  const OctoMapComparison r = compareWithOctoMap(m);
  EXPECT_GT(r.known, 1000);
  EXPECT_EQ(r.withheld + r.other, 0);
  EXPECT_EQ(r.protected_misses, 0);
}

// With the surface rule (the default) every voxel still equals OctoMap's except surface voxels
// that kept a higher log-odds because the rule withheld a miss; and the rule did act here.
TEST(MapUpdater, TheSurfaceRuleDiffersFromOctoMapOnlyWhereItWithholdsAMiss) {
  const OctoMapComparison r = compareWithOctoMap(MapOptions{});
  EXPECT_GT(r.known, 1000);
  EXPECT_EQ(r.other, 0);
  EXPECT_GT(r.protected_misses, 0);
  EXPECT_GT(r.withheld, 0);
}

// A wall one voxel thick (the plane x = 0.25 m through voxel centres, 8 x 7 voxels) seen head-on,
// then from six poses along it at grazing angles of 12 to 24 deg, each frame sampling only the
// wall's far column (a grazing view samples a wall sparsely). The rays to that column run inside
// the wall's voxel slab over their last 0.25 m / sin(angle) <= 1.2 m, through wall voxels the frame
// does not hit: OctoMap's rule counts a miss for each and carves them after three frames (0.85 -
// 3 x 0.41 < 0); the surface rule (those voxels lie within sqrt(3) s / sin 10 deg = 5 m of the ray's
// end) keeps all 56.
int wallVoxelsLeftAfterGrazingViews(const MapOptions& m) {
  Box box;
  box.min_m = Eigen::Vector3d(-1, -8, 0);
  box.max_m = Eigen::Vector3d(6, 4, 5);
  VoxelGrid g(box, m);
  MapUpdater u(m, CameraOptions{});
  auto wallPoint = [](int j, int k) { return Eigen::Vector3f(0.25f, -1.75f + 0.5f * j, 0.75f + 0.5f * k); };
  PointCloudFrame head_on;
  head_on.origin_m = {5.0, 0.0, 2.25};
  for (int j = 0; j < 8; ++j)
    for (int k = 0; k < 7; ++k) head_on.points_m.push_back(wallPoint(j, k));
  u.integrate(g, head_on);
  int wall = 0;
  for (int j = 0; j < 8; ++j)
    for (int k = 0; k < 7; ++k) wall += stateAt(g, wallPoint(j, k)) == VoxelState::Occupied;
  EXPECT_EQ(wall, 56);
  for (int f = 0; f < 6; ++f) {
    PointCloudFrame grazing;
    grazing.origin_m = {2.0, -6.0 + 0.3 * f, 2.25};
    for (int k = 0; k < 7; ++k) grazing.points_m.push_back(wallPoint(7, k));
    u.integrate(g, grazing);
  }
  int left = 0;
  for (int j = 0; j < 8; ++j)
    for (int k = 0; k < 7; ++k) left += stateAt(g, wallPoint(j, k)) == VoxelState::Occupied;
  return left;
}

TEST(MapUpdater, AThinWallSeenAtGrazingAnglesKeepsItsSurface) {
  EXPECT_EQ(wallVoxelsLeftAfterGrazingViews(MapOptions{}), 56);
  MapOptions octomap_rule;
  octomap_rule.protect_surface = false;
  EXPECT_LT(wallVoxelsLeftAfterGrazingViews(octomap_rule), 56);  // the erosion the rule prevents
}

// docs/model.md 29: a wall whose plane (x = 0.02 m) lies near a face of its voxels, 0.23 m from
// their centres, seen head-on `head_on_frames` times, then by rays along it through the voxels'
// centres (x = 0.25 m) that end on a wall 7 to 10.5 m beyond. Those rays pass through the
// voxels' cores, where nothing is, and far from their own end: by the centre alone (decision 19)
// every frame of them is a miss for each wall voxel; they pass 0.23 m from where the wall was
// seen, so once the wall is confirmed (at the upper clamp) they are not misses for it.
int wallVoxelsLeftAfterRaysAlongItsFace(const MapOptions& m, int head_on_frames, int along_frames,
                                        VoxelGrid* out = nullptr) {
  Box box;
  box.min_m = Eigen::Vector3d(-2, -10, 0);
  box.max_m = Eigen::Vector3d(6, 6, 5);
  VoxelGrid g(box, m);
  MapUpdater u(m, CameraOptions{});
  auto voxelCentre = [](int j) { return Eigen::Vector3f(0.25f, -1.75f + 0.5f * j, 2.25f); };
  PointCloudFrame head_on;
  head_on.origin_m = {5.0, 0.0, 2.25};
  for (int j = 0; j < 8; ++j) head_on.points_m.emplace_back(0.02f, -1.75f + 0.5f * j, 2.25f);
  for (int f = 0; f < head_on_frames; ++f) u.integrate(g, head_on);
  for (int j = 0; j < 8; ++j) EXPECT_EQ(stateAt(g, voxelCentre(j)), VoxelState::Occupied) << j;
  for (int f = 0; f < along_frames; ++f) {
    PointCloudFrame along;
    along.origin_m = {0.25, 5.25, 2.25};
    along.points_m = {Eigen::Vector3f(0.25f, -8.75f, 2.25f)};
    u.integrate(g, along);
  }
  int left = 0;
  for (int j = 0; j < 8; ++j) left += stateAt(g, voxelCentre(j)) == VoxelState::Occupied;
  if (out) *out = g;
  return left;
}

TEST(MapUpdater, RaysThroughTheEmptyCoreOfAVoxelWhoseSurfaceIsNearAFaceDoNotCarveIt) {
  VoxelGrid g(smallBox(), MapOptions{});
  // Confirmed by five head-on frames (0.85 each, clamped at 3.48), then 12 frames along it.
  EXPECT_EQ(wallVoxelsLeftAfterRaysAlongItsFace(MapOptions{}, 5, 12, &g), 8);
  // The surface points are the head-on hits, (0.02, y, 2.25), not the centres.
  const Eigen::Vector3i k = g.keyOf(Eigen::Vector3d(0.25, 0.25, 2.25));
  const std::int32_t s = g.slot(g.index(k.x(), k.y(), k.z()));
  ASSERT_GE(s, 0);
  EXPECT_LT((g.surfacePoint(s) - Eigen::Vector3f(0.02f, 0.25f, 2.25f)).norm(), 1e-6f);
  EXPECT_FLOAT_EQ(g.logOdds(g.index(k.x(), k.y(), k.z())), logit(MapOptions{}.clamp_max));
  // By the centre alone the same rays carve it: 3.48 - 12 x 0.41 < 0 (the frames from one place
  // counted one by one, as before decision 30).
  MapOptions centre_only;
  centre_only.core_at_surface_point = false;
  centre_only.spaced_misses = false;
  EXPECT_EQ(wallVoxelsLeftAfterRaysAlongItsFace(centre_only, 5, 12), 0);
  // Seen once (0.85, not confirmed) the centre's test applies and three frames carve it, as a
  // voxel that a rounding of the end point made occupied next to a surface should be.
  EXPECT_EQ(wallVoxelsLeftAfterRaysAlongItsFace(MapOptions{}, 1, 3), 0);
}

// The rule still lets real evidence through: a lone surface voxel in open space (one stray
// return) that later rays pass straight through, along its centre line and on to a wall 8 m
// behind it (beyond the 5 m of the rule), is carved after three frames, as OctoMap would
// (0.85 - 3 x 0.41 < 0).
TEST(MapUpdater, RaysThroughASurfaceVoxelsCoreFarFromTheirEndStillCarveIt) {
  Box box;
  box.min_m = Eigen::Vector3d(-4, -8, 0);
  box.max_m = Eigen::Vector3d(8, 4, 5);
  MapOptions m;
  VoxelGrid g(box, m);
  MapUpdater u(m, CameraOptions{});
  const Eigen::Vector3f stray(5.25f, 0.25f, 2.25f);
  PointCloudFrame first;
  first.origin_m = {5.25, -5.0, 2.25};
  first.points_m = {stray};
  u.integrate(g, first);
  ASSERT_EQ(stateAt(g, stray), VoxelState::Occupied);
  for (int f = 0; f < 3; ++f) {
    PointCloudFrame through;
    through.origin_m = {7.25, 0.25, 2.25};                        // looking along -x
    through.points_m = {Eigen::Vector3f(-2.75f, 0.25f, 2.25f)};   // 8 m behind the stray voxel
    u.integrate(g, through);
    EXPECT_EQ(stateAt(g, stray), f < 2 ? VoxelState::Occupied : VoxelState::Free) << f;
    EXPECT_EQ(u.lastStats().protected_misses, 0);
  }
}

// Decision 30: a confirmed voxel takes one miss per voxel size of camera motion. The stray voxel
// of the test above, confirmed by five frames (0.85 each, clamped at logit(0.97) = 3.476), then
// rays through its centre and its surface point on to a wall 8 m behind it: from one place, ten
// frames apply one miss (3.476 - 0.405); from places 0.5 m = s apart along the ray, one each, so
// that it is free after the ninth place (3.476 - 8 x 0.405 = 0.23 > 0, - 9 x 0.405 = -0.17 < 0),
// however many frames each place sends. Without the rule ten frames from one place carve it.
TEST(MapUpdater, AConfirmedVoxelTakesOneMissPerVoxelSizeOfCameraMotion) {
  Box box;
  box.min_m = Eigen::Vector3d(-4, -8, 0);
  box.max_m = Eigen::Vector3d(16, 4, 5);
  const Eigen::Vector3f stray(5.25f, 0.25f, 2.25f);
  auto confirmed = [&](const MapOptions& m, VoxelGrid& g, MapUpdater& u) {
    PointCloudFrame first;
    first.origin_m = {5.25, -5.0, 2.25};
    first.points_m = {stray};
    for (int k = 0; k < 5; ++k) u.integrate(g, first);
    const Eigen::Vector3i key = g.keyOf(stray.cast<double>());
    const std::int32_t s = g.slot(g.index(key.x(), key.y(), key.z()));
    EXPECT_TRUE(g.surfaceConfirmed(s));
    EXPECT_FLOAT_EQ(g.logOdds(g.slotVoxel(s)), logit(m.clamp_max));
    EXPECT_TRUE(g.lastMissCamera(s).array().isNaN().all());
    return s;
  };
  auto through = [](double x) {
    PointCloudFrame f;
    f.origin_m = {x, 0.25, 2.25};                          // looking along -x
    f.points_m = {Eigen::Vector3f(-2.75f, 0.25f, 2.25f)};  // 8 m behind the stray voxel
    return f;
  };
  {
    const MapOptions m;
    VoxelGrid g(box, m);
    MapUpdater u(m, CameraOptions{});
    const std::int32_t s = confirmed(m, g, u);
    for (int k = 0; k < 10; ++k) {
      u.integrate(g, through(7.25));
      EXPECT_EQ(u.lastStats().spaced_misses, k == 0 ? 0 : 1) << k;
    }
    EXPECT_FLOAT_EQ(g.logOdds(g.slotVoxel(s)), logit(m.clamp_max) + logit(m.prob_miss));
    EXPECT_EQ(g.lastMissCamera(s), Eigen::Vector3f(7.25f, 0.25f, 2.25f));
    for (int place = 1; place < 8; ++place) {
      for (int k = 0; k < 3; ++k) u.integrate(g, through(7.25 + 0.5 * place));
      EXPECT_EQ(stateAt(g, stray), VoxelState::Occupied) << place;
    }
    u.integrate(g, through(7.25 + 0.5 * 8));  // the ninth miss: 3.476 - 9 x 0.405 = -0.173
    EXPECT_EQ(stateAt(g, stray), VoxelState::Free);
    EXPECT_FALSE(g.surfaceConfirmed(s));  // free: the latch is off, and its last miss forgotten
    EXPECT_TRUE(g.lastMissCamera(s).array().isNaN().all());
    // Hit once more it is occupied (0.847 - 0.173) but not confirmed, so misses count frame by
    // frame: two from one place carve it (0.674 - 0.811 < 0).
    PointCloudFrame again;
    again.origin_m = {5.25, -5.0, 2.25};
    again.points_m = {stray};
    u.integrate(g, again);
    ASSERT_EQ(stateAt(g, stray), VoxelState::Occupied);
    EXPECT_FALSE(g.surfaceConfirmed(s));
    u.integrate(g, through(7.25));
    u.integrate(g, through(7.25));
    EXPECT_EQ(stateAt(g, stray), VoxelState::Free);
  }
  {
    MapOptions m;
    m.spaced_misses = false;
    VoxelGrid g(box, m);
    MapUpdater u(m, CameraOptions{});
    confirmed(m, g, u);
    for (int k = 0; k < 10; ++k) {
      u.integrate(g, through(7.25));
      EXPECT_EQ(stateAt(g, stray), k < 8 ? VoxelState::Occupied : VoxelState::Free) << k;
      EXPECT_EQ(u.lastStats().spaced_misses, 0);
    }
  }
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

TEST(MapUpdater, FarEndPointsAreMaxRangeRaysInTheirDirection) {
  // Before: an end point more than 2^20 voxels away overflowed the packed key and cleared voxels
  // in the wrong direction. Now any far point is a max-range ray along its own direction, the
  // same update as a point just beyond the max range in that direction.
  MapOptions m;
  CameraOptions c;
  const Eigen::Vector3d origin(0.25, 0.25, 3.25);
  for (const Eigen::Vector3f& dir : {Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(-0.6f, 0.8f, 0),
                                    Eigen::Vector3f(0, -0.6f, -0.8f)}) {
    PointCloudFrame near, far;
    near.origin_m = far.origin_m = origin;
    near.max_range_m = far.max_range_m = 3.0;
    near.points_m = {origin.cast<float>() + 10.0f * dir};
    for (float r : {6e5f, 3e7f, 1e30f, 3e38f}) far.points_m.push_back(origin.cast<float>() + r * dir);
    VoxelGrid a(smallBox(), m), b(smallBox(), m);
    MapUpdater u(m, c);
    u.integrate(a, near);
    u.integrate(b, far);
    EXPECT_EQ(countState(a, VoxelState::Occupied), 0);
    EXPECT_GE(countState(a, VoxelState::Free), 4);
    EXPECT_TRUE(a == b) << "direction " << dir.transpose();
  }
  // A depth frame whose depths are huge (1e30 m): max-range rays, no overflow.
  VoxelGrid a(smallBox(), m), b(smallBox(), m);
  MapUpdater u(m, c);
  DepthFrame f = downFrame(3, 2.0, 1e30f);
  f.max_range_m = 4.0;
  u.integrate(a, f);
  f.depth_m.assign(f.depth_m.size(), 30.0f);
  u.integrate(b, f);
  EXPECT_EQ(countState(a, VoxelState::Occupied), 0);
  EXPECT_TRUE(a == b);
}

TEST(MapUpdater, ASensorFarFromTheBoxIsRefused) {
  MapOptions m;
  VoxelGrid g(smallBox(), m);
  MapUpdater u(m, CameraOptions{});
  PointCloudFrame c;
  c.origin_m = Eigen::Vector3d(1e12, 0, 0);
  c.max_range_m = 1e15;
  c.points_m = {Eigen::Vector3f(0, 0, 1)};
  try {
    u.integrate(g, c);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("m from the map's box: more than 2^16 voxels"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace vantage
