#include "core/gain_model.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "core/depth_uncertainty.h"
#include "core/error.h"
#include "core/gain_policies.h"
#include "core/gain_walk.h"
#include "core/octomap_convert.h"
#include "core/reference_gain.h"
#include "core/synthetic.h"

namespace vantage {
namespace {

// A 3 x 3 x 3 map of 0.5 m voxels on [0, 1.5]^3, seen by one ray along +x through the middle row
// (voxels (0,1,1), (1,1,1), (2,1,1) at ranges 1.25, 1.75, 2.25 m).
struct HandMap {
  MapOptions map;
  CameraOptions camera;
  GainOptions gain;
  VoxelGrid grid;
  Pose pose;
  HandMap() : grid(makeBox(), map) {
    gain.rays_per_axis = 1;
    pose.position_m = Eigen::Vector3d(-1.0, 0.75, 0.75);
    pose.yaw_rad = 0.0;
    pose.pitch_rad = 0.0;
  }
  static Box makeBox() {
    Box b;
    b.min_m = Eigen::Vector3d::Zero();
    b.max_m = Eigen::Vector3d::Constant(1.5);
    return b;
  }
  std::int64_t row(int ix) const { return grid.index(ix, 1, 1); }
  double gainOf(const std::string& model) {
    gain.model = model;
    GainScratch scratch;
    return makeGainModel(gain, camera, map)->frameGain(grid, pose, scratch);
  }
};

double unknownGain(double r, const CameraOptions& c, const MapOptions& m) {
  const double lat = std::pow(r * c.sigma_img_px / c.modelFocalPx(), 2);
  return 0.5 * std::log(std::pow(m.sigma_max_sq_m2, 3) / (m.sigma_max_sq_m2 * lat * lat));
}

TEST(GainModel, UnknownRowByHand) {
  HandMap h;
  const double expected = unknownGain(1.25, h.camera, h.map) + 0.5 * unknownGain(1.75, h.camera, h.map) +
                          0.25 * unknownGain(2.25, h.camera, h.map);
  EXPECT_NEAR(h.gainOf("expected_uncertainty"), expected, 1e-9 * expected);
  EXPECT_NEAR(h.gainOf("occlusion_aware"), 1.75 * std::log(2.0), 1e-12);
  EXPECT_NEAR(h.gainOf("unobserved_voxel"), 1.75 * std::log(2.0), 1e-12);
}

// The screen of gain.evaluation (docs/model.md 23) walks the rays of every screen_ray_stride-th
// row and column from stride / 2: at R = 3 and stride 3 that is the middle ray alone, the optical
// axis, which meets the hand-computed row of UnknownRowByHand; at stride 1 it is every ray.
TEST(GainModel, TheScreenWalksEveryStrideThRowAndColumn) {
  HandMap h;
  const double expected = unknownGain(1.25, h.camera, h.map) + 0.5 * unknownGain(1.75, h.camera, h.map) +
                          0.25 * unknownGain(2.25, h.camera, h.map);
  h.gain.rays_per_axis = 3;
  h.gain.screen_ray_stride = 3;
  GainScratch scratch;
  EXPECT_NEAR(makeGainModel(h.gain, h.camera, h.map)->screenGain(h.grid, {h.pose}, scratch), expected,
              1e-9 * expected);
  h.gain.screen_ray_stride = 1;
  const auto model = makeGainModel(h.gain, h.camera, h.map);
  EXPECT_EQ(model->screenGain(h.grid, {h.pose}, scratch), model->expectedGain(h.grid, {h.pose}, scratch));
  EXPECT_GT(model->expectedGain(h.grid, {h.pose}, scratch), expected);  // the 8 other rays add voxels
}

// docs/model.md 27: an unknown voxel crossed by the no-return rays of gain.no_return_frames
// frames is expected empty: no gain, and the ray goes on with its P_vis (as through free space).
TEST(GainModel, NoReturnEvidenceMakesAnUnknownVoxelExpectedEmpty) {
  HandMap h;
  const double g1 = unknownGain(1.25, h.camera, h.map), g2 = unknownGain(1.75, h.camera, h.map),
               g3 = unknownGain(2.25, h.camera, h.map);
  const double all = g1 + 0.5 * g2 + 0.25 * g3;
  ASSERT_EQ(h.gain.no_return_frames, 2);  // the default
  h.grid.addNoReturnFrame(h.row(0));
  EXPECT_NEAR(h.gainOf("expected_uncertainty"), all, 1e-9 * all);  // one frame is not enough
  h.grid.addNoReturnFrame(h.row(0));
  const double without_first = g2 + 0.5 * g3;
  EXPECT_NEAR(h.gainOf("expected_uncertainty"), without_first, 1e-9 * without_first);
  h.grid.addNoReturnFrame(h.row(2));
  h.grid.addNoReturnFrame(h.row(2));
  EXPECT_NEAR(h.gainOf("expected_uncertainty"), g2, 1e-9 * g2);
  // The reference walker (OctoMap) applies the same rule.
  const auto tree = toOcTree(h.grid);
  const ReferenceSideData side = makeReferenceSideData(h.grid);
  EXPECT_NEAR(ReferenceGain(h.gain, h.camera, h.map).frameGain(*tree, side, h.pose), g2, 1e-9 * g2);
  // Off (MODEL 5): every unknown voxel alike.
  h.gain.no_return_frames = 0;
  EXPECT_NEAR(h.gainOf("expected_uncertainty"), all, 1e-9 * all);
  // The baselines keep their published gains.
  h.gain.no_return_frames = 2;
  EXPECT_NEAR(h.gainOf("occlusion_aware"), 1.75 * std::log(2.0), 1e-12);
  EXPECT_NEAR(h.gainOf("unobserved_voxel"), 1.75 * std::log(2.0), 1e-12);
}

TEST(GainModel, VisibilityCutStopsTheRay) {
  HandMap h;
  h.gain.min_visibility = 0.3;  // after two unknown voxels P_vis = 0.25 < 0.3
  const double expected = unknownGain(1.25, h.camera, h.map) + 0.5 * unknownGain(1.75, h.camera, h.map);
  EXPECT_NEAR(h.gainOf("expected_uncertainty"), expected, 1e-9 * expected);
}

// The unknown voxels' gains are summed per visibility class with one logarithm per class; here
// against a plain sum with one logarithm per voxel, on a map that is all unknown, with rays that
// go on through 40 unknown voxels (beyond the 24 classes) and classes whose products of r^2 need
// renormalising many times.
TEST(GainModel, UnknownGainPerClassEqualsAPlainSum) {
  MapOptions map;
  CameraOptions camera;
  GainOptions gain;
  gain.rays_per_axis = 16;
  gain.min_visibility = 1e-12;
  const VoxelGrid grid(benchmarkBox(), map);
  Pose pose;
  pose.position_m = Eigen::Vector3d(0.3, -2.1, 7.7);
  pose.yaw_rad = 0.4;
  pose.pitch_rad = degToRad(30.0);
  GainScratch scratch;
  const double fast = makeGainModel(gain, camera, map)->frameGain(grid, pose, scratch);

  const detail::DdaFrame f(grid);
  const Eigen::Matrix3d R = rotationWorldCamera(pose.yaw_rad, pose.pitch_rad);
  const Eigen::Vector3f o = f.toFrame(pose.position_m);
  const double k = camera.sigma_img_px / camera.modelFocalPx();
  std::vector<bool> seen(static_cast<std::size_t>(grid.size()), false);
  double plain = 0;
  int deep = 0;
  for (const Eigen::Vector3d& d : gainRayDirections(gain.rays_per_axis, camera.fov_deg)) {
    const Eigen::Vector3f dir = (R * d).cast<float>();
    double p_vis = 1.0;
    int j = 0;
    detail::walkOctoRay(f, o, o + dir * static_cast<float>(camera.max_range_m), [&](int kx, int ky, int kz) {
      const Eigen::Vector3i key = Eigen::Vector3i(kx, ky, kz) - f.key_offset;
      if (!grid.inside(key)) return false;
      const std::int64_t i = grid.index(key.x(), key.y(), key.z());
      if (!seen[static_cast<std::size_t>(i)]) {
        seen[static_cast<std::size_t>(i)] = true;
        const double r2 = (grid.center(i) - pose.position_m).squaredNorm();
        plain += p_vis * std::log(map.sigma_max_sq_m2 / (r2 * k * k));
      }
      p_vis *= 0.5;
      deep = std::max(deep, ++j);
      return p_vis >= gain.min_visibility;
    });
  }
  EXPECT_GE(deep, 30);
  EXPECT_NEAR(fast, plain, 1e-9 * plain);
}

// A grid of 0.5 m voxels (min corner a multiple of s) of the given size in m with random states: a
// share `free` of the voxels free, the rest half occupied, half unknown.
VoxelGrid randomStateGrid(std::uint32_t seed, const Eigen::Vector3d& size_m, double free) {
  Box b;
  b.min_m = Eigen::Vector3d(-2.0, 1.0, 0.0);
  b.max_m = b.min_m + size_m;
  VoxelGrid g(b, MapOptions{});
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::int64_t i = 0; i < g.size(); ++i) {
    const double x = u(rng);
    if (x < free) g.setLogOdds(i, -2.0f);                    // free
    else if (x < 0.5 * (1.0 + free)) g.setLogOdds(i, 2.0f);  // occupied; the rest stays unknown
  }
  return g;
}

// The octant fields against their definition, by brute force: the largest free cube with the
// voxel at its corner, growing towards the octant (voxels outside the grid are free).
// With a no-return threshold, unknown voxels with at least that many no-return frames count as
// free (docs/model.md 27).
// The baselines' band rules (docs/model.md 28) by their occupancy: unknown voxels at 0.5.
void checkOctantFields(const VoxelGrid& g, int no_return_frames, PassRule rule = PassRule::FreeState) {
  GainScratch scratch;
  const std::uint8_t* fields = scratch.octantDistance(g, rule, no_return_frames, 0.5);
  auto passable = [&](std::int64_t i) {
    const double p = g.state(i) == VoxelState::Unknown ? 0.5 : 1.0 / (1.0 + std::exp(-g.logOddsArray()[i]));
    if (rule == PassRule::BelowOccupiedBand) return p <= 0.8;
    if (rule == PassRule::FreeBand) return p < 0.2;
    return g.state(i) == VoxelState::Free ||
           (no_return_frames > 0 && g.state(i) == VoxelState::Unknown && g.noReturnFrames(i) >= no_return_frames);
  };
  const int n[3] = {g.nx(), g.ny(), g.nz()};
  const int longest = *std::max_element(n, n + 3);
  int nonzero = 0, grown = 0;
  for (int o = 0; o < 8; ++o) {
    const int s[3] = {(o & 1) ? -1 : 1, (o & 2) ? -1 : 1, (o & 4) ? -1 : 1};
    for (int z = 0; z < n[2]; ++z)
      for (int y = 0; y < n[1]; ++y)
        for (int x = 0; x < n[0]; ++x) {
          auto cubeFree = [&](int e) {
            for (int k = 0; k < e; ++k)
              for (int j = 0; j < e; ++j)
                for (int i = 0; i < e; ++i) {
                  const Eigen::Vector3i v(x + s[0] * i, y + s[1] * j, z + s[2] * k);
                  if (g.inside(v) && !passable(g.index(v.x(), v.y(), v.z()))) return false;
                }
            return true;
          };
          int e = 0;
          while (e < longest && cubeFree(e + 1)) ++e;
          if (e == longest) e = 255;  // the cube covers the grid's whole octant: no bound
          const int got = fields[o * g.size() + g.index(x, y, z)];
          ASSERT_EQ(got, e) << "octant " << o << " voxel " << x << "," << y << "," << z;
          nonzero += e > 0;
          grown += e > 1 && e < 255;
        }
  }
  EXPECT_GT(nonzero, 1000);  // the check is not vacuous: free voxels, and cubes larger than one
  EXPECT_GT(grown, 100);
}

TEST(GainScratch, OctantFieldsAreTheLargestFreeCubes) {
  VoxelGrid g = randomStateGrid(7, {4.5, 3.5, 3.0}, 0.7);  // 9 x 7 x 6 voxels
  checkOctantFields(g, 0);
  // Every other unknown voxel with two no-return frames, every fourth with one.
  int expected_empty = 0;
  for (std::int64_t i = 0; i < g.size(); i += 2) {
    if (g.state(i) != VoxelState::Unknown) continue;
    g.addNoReturnFrame(i);
    if (i % 4 != 0) {
      g.addNoReturnFrame(i);
      ++expected_empty;
    }
  }
  ASSERT_GT(expected_empty, 10);
  checkOctantFields(g, 2);
  checkOctantFields(g, 0);  // off: the counts change nothing
  // A cached field follows the threshold and the counts.
  GainScratch scratch;
  const std::vector<std::uint8_t> off(scratch.octantDistance(g, 0), scratch.octantDistance(g, 0) + 8 * g.size());
  const std::vector<std::uint8_t> on(scratch.octantDistance(g, 2), scratch.octantDistance(g, 2) + 8 * g.size());
  EXPECT_NE(off, on);
}

// The baselines' rules: free-state voxels of both bands and occupied ones of both bands.
TEST(GainScratch, BandFieldsAreTheLargestCubesOfTheirBand) {
  VoxelGrid g = randomStateGrid(9, {4.5, 3.5, 3.0}, 0.7);
  int unknown_band_free = 0, unknown_band_occupied = 0;
  for (std::int64_t i = 0; i < g.size(); i += 3) {
    if (g.state(i) == VoxelState::Free) {
      g.setLogOdds(i, -0.4f);  // p = 0.40: free, in the unknown band
      ++unknown_band_free;
    } else if (g.state(i) == VoxelState::Occupied) {
      g.setLogOdds(i, 0.85f);  // p = 0.70: occupied, in the unknown band
      ++unknown_band_occupied;
    }
  }
  ASSERT_GT(unknown_band_free, 20);
  ASSERT_GT(unknown_band_occupied, 5);
  checkOctantFields(g, 0, PassRule::FreeBand);
  checkOctantFields(g, 0, PassRule::BelowOccupiedBand);
  // A cached band field follows a change of occupancy that changes no state.
  GainScratch scratch;
  const std::vector<std::uint8_t> before(scratch.octantDistance(g, PassRule::FreeBand, 0, 0.5),
                                         scratch.octantDistance(g, PassRule::FreeBand, 0, 0.5) + 8 * g.size());
  const std::uint64_t state_revision = g.stateRevision();
  for (std::int64_t i = 0; i < g.size(); i += 3)
    if (g.state(i) == VoxelState::Free) g.setLogOdds(i, -2.0f);  // p = 0.12: into the free band
  EXPECT_EQ(g.stateRevision(), state_revision);
  const std::vector<std::uint8_t> after(scratch.octantDistance(g, PassRule::FreeBand, 0, 0.5),
                                        scratch.octantDistance(g, PassRule::FreeBand, 0, 0.5) + 8 * g.size());
  EXPECT_NE(before, after);
  checkOctantFields(g, 0, PassRule::FreeBand);
}

// Scoring threads share one set of fields; a scratch that computes fields for another map makes
// its own and leaves the shared ones as they were.
TEST(GainScratch, SharedOctantFieldsAreNeverOverwritten) {
  const VoxelGrid a = randomStateGrid(7, {4.5, 3.5, 3.0}, 0.7);
  const VoxelGrid b = randomStateGrid(8, {4.5, 3.5, 3.0}, 0.7);
  GainScratch first, second, fresh;
  const std::uint8_t* fields_a = first.octantDistance(a);
  second.shareOctantFields(first);
  EXPECT_EQ(second.octantDistance(a), fields_a);  // shared, not copied
  const std::vector<std::uint8_t> before(fields_a, fields_a + 8 * a.size());
  const std::uint8_t* fields_b = first.octantDistance(b);
  EXPECT_NE(fields_b, fields_a);
  EXPECT_TRUE(std::equal(before.begin(), before.end(), second.octantDistance(a)));
  const std::uint8_t* expected_b = fresh.octantDistance(b);
  EXPECT_TRUE(std::equal(expected_b, expected_b + 8 * b.size(), fields_b));
  EXPECT_FALSE(std::equal(before.begin(), before.end(), fields_b));  // the maps differ
}

// The skipping walk meets the non-free voxels of computeRayKeys' walk, in its order, up to where
// the ray leaves the grid: random rays from inside and outside a sparse grid, octant fields as jumps.
TEST(SkippingWalk, MeetsTheNonFreeVoxelsOfTheFullWalk) {
  const Eigen::Vector3d size_m(10.0, 8.0, 6.0);
  const VoxelGrid g = randomStateGrid(11, size_m, 0.97);
  GainScratch scratch;
  const std::uint8_t* fields = scratch.octantDistance(g);
  const detail::DdaFrame f(g);
  detail::SkippingWalk walk;
  const int offset[3] = {f.key_offset.x(), f.key_offset.y(), f.key_offset.z()}, n[3] = {g.nx(), g.ny(), g.nz()};
  walk.setGrid(offset, n);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const Eigen::Vector3f centre = f.toFrame(g.origin() + 0.5 * size_m);
  int compared = 0;
  std::int64_t steps = 0, full_steps = 0;
  for (int k = 0; k < 8000; ++k) {
    const float spread = k % 2 == 0 ? 3.0f : 12.0f;  // even: from inside the grid; odd: mostly outside
    const Eigen::Vector3f from = centre + spread * Eigen::Vector3f(u(rng), u(rng), u(rng));
    const Eigen::Vector3f end = from + 20.0f * Eigen::Vector3f(u(rng), u(rng), u(rng));
    std::vector<std::int64_t> expected;
    bool entered = false;
    detail::walkOctoRay(f, from, end, [&](int kx, int ky, int kz) {
      const Eigen::Vector3i key = Eigen::Vector3i(kx, ky, kz) - f.key_offset;
      if (!g.inside(key)) return !entered;  // before the grid: go on; after it: stop
      entered = true;
      ++full_steps;
      const std::int64_t i = g.index(key.x(), key.y(), key.z());
      if (g.state(i) != VoxelState::Free) expected.push_back(i);
      return true;
    });
    // The walk along from + t dir, started at the grid's entry parameter (or at `from` when it
    // is inside the grid), as the gain engine starts it.
    std::vector<std::int64_t> met;
    const Eigen::Vector3f dir = (end - from).normalized();
    const double inv[3] = {1.0 / dir.x(), 1.0 / dir.y(), 1.0 / dir.z()};
    const int from_key[3] = {f.keyOf(from.x()), f.keyOf(from.y()), f.keyOf(from.z())};
    double t0 = 0.0, t1 = (end - from).norm();  // slab test against the grid's box
    for (int a = 0; a < 3; ++a) {
      const double lo = offset[a] * f.res, hi = (offset[a] + n[a]) * f.res;
      const double ta = (lo - from[a]) * inv[a], tb = (hi - from[a]) * inv[a];
      t0 = std::max(t0, std::min(ta, tb));
      t1 = std::min(t1, std::max(ta, tb));
    }
    if (t0 <= t1 && walk.startUnit(f, from, from_key, dir, inv, t0, (end - from).norm())) {
      const std::uint8_t* field = fields + walk.octant() * g.size();
      while (walk.step(field, steps, [&](std::int64_t i, const int* key) {
        EXPECT_EQ(i, g.index(key[0] - offset[0], key[1] - offset[1], key[2] - offset[2]));
        met.push_back(i);
        return true;
      })) {
      }
    }
    ASSERT_EQ(met, expected) << "ray " << k;
    compared += static_cast<int>(expected.size());
  }
  EXPECT_GT(compared, 1000);
  EXPECT_LT(steps, full_steps / 2) << full_steps;  // the jumps skipped voxels
}

TEST(GainModel, VoxelCountsOncePerFrame) {
  HandMap h;
  h.camera.fov_deg = 0.01;  // (also changes the model focal length: compare like with like)
  const double one = h.gainOf("expected_uncertainty");
  h.gain.rays_per_axis = 2;  // four rays, all through the same three voxels
  EXPECT_NEAR(h.gainOf("expected_uncertainty"), one, 1e-9 * one);
  GainScratch scratch;
  h.gain.model = "expected_uncertainty";
  // A path of two frames at the same pose: with sum_of_frames (MODEL 6 as printed) each frame
  // counts the voxels again; with distinct_voxels (the default) the second frame adds nothing.
  h.gain.path_gain = "sum_of_frames";
  EXPECT_NEAR(makeGainModel(h.gain, h.camera, h.map)->expectedGain(h.grid, {h.pose, h.pose}, scratch), 2 * one,
              1e-9 * one);
  h.gain.path_gain = "distinct_voxels";
  EXPECT_NEAR(makeGainModel(h.gain, h.camera, h.map)->expectedGain(h.grid, {h.pose, h.pose}, scratch), one,
              1e-9 * one);
}

TEST(GainModel, OccupiedVoxelGainIsBestPairFusion) {
  HandMap h;
  h.grid.setLogOdds(h.row(0), logit(0.3));  // free
  h.grid.setLogOdds(h.row(1), logit(0.7));  // occupied, covariance sigma_max^2 I
  const std::int32_t s = h.grid.ensureSlot(h.row(1));
  const Eigen::Vector3d ci(0.75, 0.75, 5.0);
  h.grid.addView(s, ci.cast<float>());
  // Independent: brute-force best CI weight of the current information and the pair estimate.
  const Eigen::Vector3d x = h.grid.center(h.row(1));
  const Eigen::Matrix3d A = Eigen::Matrix3d::Identity() / h.map.sigma_max_sq_m2;
  const Eigen::Matrix3d B = pairCovariance(x, ci, h.pose.position_m, h.camera.sigma_img_px,
                                           h.camera.modelFocalPx(), h.map.sigma_max_sq_m2)
                                .inverse();
  double best = A.determinant();
  for (int k = 0; k <= 1000; ++k) best = std::max(best, ((k / 1000.0) * A + (1 - k / 1000.0) * B).determinant());
  const double expected = 0.5 * std::log(best / A.determinant());
  EXPECT_NEAR(h.gainOf("expected_uncertainty"), expected, 1e-6 * expected);
  // B dominates A here, so the gain is 1/2 ln(sigma_max^6 / (sigma_ik^2 sigma_lat^4)).
  const double var = depthVariance(x, ci, h.pose.position_m, 1.0, h.camera.modelFocalPx(), 1e7);
  const double lat = std::pow((x - ci).norm() / h.camera.modelFocalPx(), 2);
  EXPECT_NEAR(expected, 0.5 * std::log(1e21 / (var * lat * lat)), 1e-6 * expected);
}

// A voxel seen once from an oblique view c_i: covariance sigma_max^2 along that ray and sigma_lat^2
// across (condition number ~1e12). The new view's pair (c_i, c_k) has the same ray and lateral
// variance with a far smaller depth variance, so its information dominates and the gain is
// 1/2 ln(det B / det A) = 1/2 ln(sigma_max^2 / sigma_ik^2) by hand. Both engines' CI need the
// first sight's information to the last digit that the double covariance holds for that: det A
// to about 3e-4, so the gain to 2e-4 nats (docs/model.md, decision 15; with the cofactor inverse
// of the covariance this gain came out as 27.2 nats instead of 14.5).
TEST(GainModel, VoxelSeenOnceByHand) {
  HandMap h;
  h.grid.setLogOdds(h.row(0), logit(0.3));  // free
  h.grid.setLogOdds(h.row(1), logit(0.7));  // occupied
  const std::int32_t s = h.grid.ensureSlot(h.row(1));
  const Eigen::Vector3d x = h.grid.center(h.row(1));
  const Eigen::Vector3d ci = x + Eigen::Vector3d(1.3, 2.35, 3.65);
  const double f = h.camera.modelFocalPx(), smax = h.map.sigma_max_sq_m2;
  h.grid.setCovariance(s, singleViewCovariance(x, ci, h.camera.sigma_img_px, f, smax));
  h.grid.addView(s, ci.cast<float>());
  const double var = depthVariance(x, ci, h.pose.position_m, h.camera.sigma_img_px, f, smax);
  ASSERT_LT(var, 1e-2);
  const double expected = 0.5 * std::log(smax / var);
  EXPECT_NEAR(h.gainOf("expected_uncertainty"), expected, 2e-4);
  const auto tree = toOcTree(h.grid);
  const ReferenceSideData side = makeReferenceSideData(h.grid);
  h.gain.model = "expected_uncertainty";
  EXPECT_NEAR(ReferenceGain(h.gain, h.camera, h.map).frameGain(*tree, side, h.pose), expected, 2e-4);
}

TEST(GainModel, BaselinesOnHandMaps) {
  HandMap h;
  h.grid.setLogOdds(h.row(1), logit(0.97));  // occupied behind one unknown voxel
  EXPECT_DOUBLE_EQ(h.gainOf("rear_side_voxel"), 1.0);
  EXPECT_NEAR(h.gainOf("rear_side_entropy"), std::log(2.0), 1e-12);
  const double h97 = -0.97 * std::log(0.97) - 0.03 * std::log(0.03);
  EXPECT_NEAR(h.gainOf("average_entropy"), 0.5 * (std::log(2.0) + h97), 1e-6);

  HandMap p;
  p.grid.setLogOdds(p.row(0), logit(0.97));  // surface first, two unknown voxels behind it
  // behind by 0.5 m and 1.0 m with a 2 m reach: weights 0.75 + 0.5
  EXPECT_NEAR(p.gainOf("proximity_count"), 1.25, 1e-12);
}

TEST(GainModel, AreaFactorCurve) {
  EXPECT_DOUBLE_EQ(detail::areaFactor(0.0, 0.2), 0.0);
  EXPECT_DOUBLE_EQ(detail::areaFactor(0.2, 0.2), 1.0);
  EXPECT_NEAR(detail::areaFactor(1.0, 0.2), 0.0, 1e-12);
  EXPECT_NEAR(detail::areaFactor(0.1, 0.2), 0.5, 1e-12);
  EXPECT_NEAR(detail::areaFactor(0.8, 0.8), 1.0, 1e-12);
  EXPECT_NEAR(detail::areaFactor(0.2 + 1e-9, 0.2), 1.0, 1e-6);  // continuous at a
}

TEST(GainModel, WrongNameListsValidNames) {
  GainOptions g;
  g.model = "frontier";
  try {
    makeGainModel(g, CameraOptions{}, MapOptions{});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "gain.model = \"frontier\": must be one of expected_uncertainty, proximity_count, "
                 "vasquez_gomez, occlusion_aware, unobserved_voxel, rear_side_voxel, rear_side_entropy, "
                 "average_entropy");
    EXPECT_EQ(e.field(), "gain.model");
  }
}

TEST(GainModel, EveryNameMakesAModel) {
  for (const auto& n : gainModelNames()) {
    GainOptions g;
    g.model = n;
    auto m = makeGainModel(g, CameraOptions{}, MapOptions{});
    EXPECT_EQ(std::string(m->name()), n);
    EXPECT_EQ(m->isBaseline(), n != "expected_uncertainty");
  }
}

TEST(GainModel, DenseEqualsOctoMapReferenceForEveryModel) {
  MapOptions map;
  CameraOptions camera;
  const VoxelGrid plain = makeBenchmarkState(map, camera, 48);
  // With no-return evidence (docs/model.md 27) on a third of the unknown voxels: two frames on
  // most, one (below the default threshold) on some.
  VoxelGrid grid = plain;
  for (std::int64_t i = 0; i < grid.size(); i += 3) {
    if (grid.state(i) != VoxelState::Unknown) continue;
    grid.addNoReturnFrame(i);
    if (i % 4 != 0) grid.addNoReturnFrame(i);
  }
  const auto tree = toOcTree(grid);
  const ReferenceSideData side = makeReferenceSideData(grid);
  ASSERT_GT(side.no_return_frames.size(), 1000u);
  std::vector<Pose> poses = benchmarkGainPoses();
  poses.resize(5);
  poses[1].position_m = Eigen::Vector3d(-20.0, 3.0, 9.0);  // outside the box, the box in front
  poses[1].yaw_rad = yawTowardsAxis(poses[1].position_m, {0.0, 0.0});
  poses[4].position_m = Eigen::Vector3d(-16.0, -3.0, 6.0);  // outside, turned away: corners behind
  poses[4].yaw_rad = yawTowardsAxis(poses[4].position_m, {0.0, 0.0}) + degToRad(70.0);
  int lowered = 0;  // poses whose paper's gain the evidence lowered
  for (const auto& n : gainModelNames()) {
    GainOptions g;
    g.model = n;
    g.rays_per_axis = 24;
    auto dense = makeGainModel(g, camera, map);
    ReferenceGain reference(g, camera, map);
    GainScratch scratch;
    for (std::size_t k = 0; k < poses.size(); ++k) {
      const double a = dense->frameGain(grid, poses[k], scratch);
      const double b = reference.frameGain(*tree, side, poses[k]);
      // The paper's gain: the dense engine's rank-one CI on eigenvalues against the reference's
      // general closed form on formed matrices (cofactor determinants): the same to about 1e-8.
      const double tol = n == "expected_uncertainty" ? 1e-7 : 1e-9;
      EXPECT_NEAR(a, b, tol * std::max(1.0, std::abs(b))) << n << " pose " << k;
      if (n == "expected_uncertainty") {
        EXPECT_GT(a, 0.0);
        const double without = dense->frameGain(plain, poses[k], scratch);
        EXPECT_LE(a, without) << "pose " << k;
        lowered += a < without ? 1 : 0;
      }
    }
  }
  EXPECT_GE(lowered, 2);  // the rule is at work
}

TEST(ReferenceGain, RejectsUnalignedBox) {
  Box b;
  b.min_m = Eigen::Vector3d(0.1, 0, 0);
  b.max_m = Eigen::Vector3d(2.1, 2, 2);
  // A grid over this box lies on the OctoMap lattice (its corner at x = 0): the reference works.
  EXPECT_NO_THROW(makeReferenceSideData(VoxelGrid(b, MapOptions{})));
  // A grid at the box corner itself (a map of format 1 or 2) does not.
  VoxelGrid g(b, MapOptions{}, GridAlignment::BoxCorner);
  EXPECT_THROW(makeReferenceSideData(g), InputError);
  // The dense engine works on any box.
  GainScratch scratch;
  Pose p;
  p.position_m = Eigen::Vector3d(1.1, 1, 1);
  GainOptions opt;
  opt.rays_per_axis = 8;
  EXPECT_GT(makeGainModel(opt, CameraOptions{}, MapOptions{})->frameGain(g, p, scratch), 0.0);
}

}  // namespace
}  // namespace vantage
