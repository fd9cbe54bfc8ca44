#include "geometry/clearance.h"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "geometry/candidates.h"
#include "test_maps.h"

namespace vantage::geometry {
namespace {

using testing::BruteDistance;
using testing::makeBox;
using testing::makeMap;

VoxelGrid randomMap(std::uint64_t seed, double fraction_non_free) {
  std::mt19937_64 rng(seed);
  return makeMap(makeBox(-1.0, 2.0, 0.0, 3.0, 5.5, 2.5), [&](const Eigen::Vector3d&) {
    const double u = uniform01(rng);
    if (u < 0.5 * fraction_non_free) return 0;
    if (u < fraction_non_free) return 2;
    return 1;
  });
}

TEST(ClearanceField, ExactAtHalfVoxelLatticePoints) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const VoxelGrid g = randomMap(seed, 0.04);
    const ClearanceField field(g);
    const BruteDistance brute(g);
    const double h = 0.5 * g.voxelSize();
    for (int c = 0; c <= 2 * g.nz(); ++c)
      for (int b = 0; b <= 2 * g.ny(); ++b)
        for (int a = 0; a <= 2 * g.nx(); ++a) {
          const Eigen::Vector3d p = g.origin() + h * Eigen::Vector3d(a, b, c);
          ASSERT_NEAR(field.distanceM(p), brute(p), 1e-5) << "seed " << seed << " at " << p.transpose();
        }
  }
}

TEST(ClearanceField, ConservativeAndTightEverywhere) {
  const VoxelGrid g = randomMap(7, 0.03);
  const ClearanceField field(g);
  const BruteDistance brute(g);
  std::mt19937_64 rng(11);
  const double slack = std::sqrt(3.0) * 0.5 * g.voxelSize();
  for (int k = 0; k < 20000; ++k) {
    // Points in the grid and up to 3 m around it (outside counts as free).
    const Eigen::Vector3d p(-4 + 10 * uniform01(rng), -1 + 9.5 * uniform01(rng),
                            -3 + 8.5 * uniform01(rng));
    const double exact = brute(p);
    const double bound = field.distanceM(p);
    ASSERT_LE(bound, exact + 1e-6) << p.transpose();
    // Tight within the field's 2 m of padding around the grid.
    const Eigen::Vector3d lo = g.origin().array() - 2.0, hi = g.box().max_m.array() + 2.0;
    if ((p.array() >= lo.array()).all() && (p.array() <= hi.array()).all()) {
      ASSERT_GE(bound, exact - slack - 1e-6) << p.transpose();
    }
  }
}

TEST(ClearanceField, SingleVoxelGivesCubeDistances) {
  // One occupied voxel, cube [0, 0.5]^3, in a free 4 x 4 x 4 m grid.
  const VoxelGrid g = makeMap(makeBox(-2, -2, -2, 2, 2, 2), [](const Eigen::Vector3d& c) {
    return c.x() > 0 && c.x() < 0.5 && c.y() > 0 && c.y() < 0.5 && c.z() > 0 && c.z() < 0.5 ? 2 : 1;
  });
  const ClearanceField field(g);
  EXPECT_TRUE(field.hasObstacles());
  EXPECT_NEAR(field.distanceM({2.0, 0.25, 0.25}), 1.5, 1e-6);             // face
  EXPECT_NEAR(field.distanceM({1.5, 1.5, 0.25}), std::sqrt(2.0), 1e-6);  // edge
  EXPECT_NEAR(field.distanceM({-1.0, -1.0, -1.0}), std::sqrt(3.0), 1e-6);  // corner
  EXPECT_NEAR(field.distanceM({0.25, 0.25, 0.25}), 0.0, 1e-9);           // inside
  // Outside the grid (free space): exact within the 2 m padding, a lower bound beyond it.
  EXPECT_NEAR(field.distanceM({3.5, 0.25, 0.25}), 3.0, 1e-6);
  EXPECT_NEAR(field.distanceM({0.25, -3.5, 0.25}), 3.5, 1e-6);
  const double far = field.distanceM({8.0, 0.25, 0.25});  // exact 7.5; lattice edge at x = 4
  EXPECT_NEAR(far, std::sqrt(3.5 * 3.5 + 4.0 * 4.0), 1e-6);
  EXPECT_LE(far, 7.5);
}

TEST(ClearanceField, AllFreeMapHasInfiniteClearance) {
  const VoxelGrid g = makeMap(makeBox(0, 0, 0, 2, 2, 2), [](const Eigen::Vector3d&) { return 1; });
  const ClearanceField field(g);
  EXPECT_FALSE(field.hasObstacles());
  EXPECT_EQ(field.distanceM({1, 1, 1}), std::numeric_limits<double>::infinity());
  EXPECT_TRUE(field.segmentClear({0, 0, 0}, {2, 2, 2}, 100.0, 0.25));
}

TEST(ClearanceField, UnknownCountsAsObstacle) {
  // Free everywhere except an unknown slab x in [0, 0.5].
  const VoxelGrid g = makeMap(makeBox(-3, -1, -1, 3, 1, 1), [](const Eigen::Vector3d& c) {
    return c.x() > 0 && c.x() < 0.5 ? 0 : 1;
  });
  const ClearanceField field(g);
  EXPECT_NEAR(field.distanceM({-1.0, 0.0, 0.0}), 1.0, 1e-6);
}

TEST(ClearanceField, SegmentClearNeverLiesAndAcceptsClearSegments) {
  const VoxelGrid g = randomMap(5, 0.05);
  const ClearanceField field(g);
  const BruteDistance brute(g);
  std::mt19937_64 rng(3);
  int clear = 0, blocked = 0;
  for (int k = 0; k < 300; ++k) {
    const Eigen::Vector3d a(-3 + 8 * uniform01(rng), 0 + 7.5 * uniform01(rng), -2 + 6.5 * uniform01(rng));
    const Eigen::Vector3d b(-3 + 8 * uniform01(rng), 0 + 7.5 * uniform01(rng), -2 + 6.5 * uniform01(rng));
    const double clearance_m = 0.5;
    if (!field.segmentClear(a, b, clearance_m, 0.25)) {
      ++blocked;
      continue;
    }
    ++clear;
    const int n = static_cast<int>(std::ceil((b - a).norm() / 0.01));
    for (int s = 0; s <= n; ++s) {
      const Eigen::Vector3d p = a + (b - a) * (double(s) / std::max(n, 1));
      ASSERT_GE(brute(p), clearance_m - 1e-9) << "segment " << k << " at " << p.transpose();
    }
  }
  EXPECT_GT(clear, 20);
  EXPECT_GT(blocked, 20);
  // A segment straight through an obstacle-free corridor far from everything is clear.
  const VoxelGrid one = makeMap(makeBox(-2, -2, -2, 2, 2, 2), [](const Eigen::Vector3d& c) {
    return c.norm() < 0.5 ? 2 : 1;  // the 8 voxels of [-0.5, 0.5]^3
  });
  const ClearanceField f1(one);
  EXPECT_TRUE(f1.segmentClear({-1.9, 1.6, 0}, {1.9, 1.6, 0}, 1.0, 0.25));  // 1.1 m off
  EXPECT_FALSE(f1.segmentClear({-1.9, 1.4, 0}, {1.9, 1.4, 0}, 1.0, 0.25));  // 0.9 m off
}

}  // namespace
}  // namespace vantage::geometry
