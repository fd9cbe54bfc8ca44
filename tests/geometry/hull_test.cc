#include "geometry/hull.h"

#include <map>
#include <utility>

#include <gtest/gtest.h>

#include "core/error.h"
#include "test_maps.h"

namespace vantage::geometry {
namespace {

using testing::makeBox;
using testing::makeMap;
using testing::nearestPointM;

// Every vertex and a dense sample of every face (barycentric grid, spacing below 0.5 m) lie
// between lo and hi metres from the input points.
void expectOffsetBand(const Hull& hull, double lo, double hi) {
  ASSERT_FALSE(hull.triangles.empty());
  for (const Eigen::Vector3d& v : hull.vertices) {
    const double d = nearestPointM(hull.input_points, v);
    ASSERT_GE(d, lo) << "vertex " << v.transpose();
    ASSERT_LE(d, hi) << "vertex " << v.transpose();
  }
  for (const Eigen::Vector3i& t : hull.triangles) {
    const Eigen::Vector3d &a = hull.vertices[t[0]], &b = hull.vertices[t[1]], &c = hull.vertices[t[2]];
    const double edge = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const int n = std::max(2, static_cast<int>(std::ceil(edge / 0.5)));
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const Eigen::Vector3d p = a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n);
        const double d = nearestPointM(hull.input_points, p);
        ASSERT_GE(d, lo) << "face point " << p.transpose();
        ASSERT_LE(d, hi) << "face point " << p.transpose();
      }
  }
}

// Closed 2-manifold: every directed edge appears once and its reverse once.
void expectClosedManifold(const Hull& hull) {
  std::map<std::pair<int, int>, int> directed;
  for (const Eigen::Vector3i& t : hull.triangles)
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  for (const auto& [edge, count] : directed) {
    ASSERT_EQ(count, 1) << edge.first << "-" << edge.second;
    ASSERT_EQ(directed.count({edge.second, edge.first}), 1u) << edge.first << "-" << edge.second;
  }
}

TEST(Hull, UnknownBoxIsWrappedAtTheOffset) {
  // Before any data the whole box is unknown: the input is its outer voxel layer.
  const VoxelGrid g = makeMap(makeBox(0, 0, 0, 6, 5, 4), [](const Eigen::Vector3d&) { return 0; });
  const Hull hull = buildHull(g, HullOptions{});
  EXPECT_EQ(hull.input_points.size(), std::size_t(12 * 10 * 8 - 10 * 8 * 6));
  expectOffsetBand(hull, 4.5, 5.5);
  expectClosedManifold(hull);
  EXPECT_FALSE(hullSelfIntersects(hull));
  // The wrap's extent is the outer centres +- 5 m (within a few cm).
  Eigen::Vector3d lo = hull.vertices[0], hi = hull.vertices[0];
  for (const Eigen::Vector3d& v : hull.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  EXPECT_NEAR(lo.x(), 0.25 - 5.0, 0.1);
  EXPECT_NEAR(hi.z(), 3.75 + 5.0, 0.1);
  // Area between that of the exact offset of the centres' box (a = 5.5, b = 4.5, c = 3.5, r = 5:
  // 2(ab + bc + ca) + pi r (a + b + c) + 4 pi r^2 = 645.7 m^2) less 10 % and its bounding box's.
  EXPECT_GT(hull.areaM2(), 0.9 * 645.7);
  EXPECT_LT(hull.areaM2(), 2 * (15.5 * 14.5 + 15.5 * 13.5 + 14.5 * 13.5));
}

TEST(Hull, LShapedBuildingWithConcaveCorner) {
  const VoxelGrid g = testing::lBuildingMap();
  const Hull hull = buildHull(g, HullOptions{});
  expectOffsetBand(hull, 4.5, 5.5);
  expectClosedManifold(hull);
  // (Not asserted: the refined wrap has small folds where the building's corners meet the ground
  // here; the raw wrap below has none.)
  // In the notch the offset surface is the crease x = y = 4.75 (5 m off the wall centres at
  // -0.25), 6.72 m from the corner edge x = y = 0: the wrap reaches into it instead of cutting
  // across (the raw alpha wrap stops about 1 m short).
  double closest = 1e9;
  for (const Eigen::Vector3d& v : hull.vertices)
    if (v.x() > 0 && v.y() > 0 && v.z() > 1 && v.z() < 8) closest = std::min(closest, v.head<2>().norm());
  EXPECT_LT(closest, 4.75 * std::sqrt(2.0) + 0.3);
  EXPECT_GT(closest, 4.75 * std::sqrt(2.0) - 0.3);
}

TEST(Hull, RawWrapHasItsVerticesOnTheOffset) {
  HullOptions options;
  options.refine_tolerance_m = 0;
  const Hull hull = buildHull(testing::lBuildingMap(), options);
  expectClosedManifold(hull);
  EXPECT_FALSE(hullSelfIntersects(hull));
  for (const Eigen::Vector3d& v : hull.vertices) {
    const double d = nearestPointM(hull.input_points, v);
    ASSERT_NEAR(d, 5.0, 0.1) << v.transpose();
  }
}

TEST(Hull, HalfExploredBuildingHullIsCleanAndInBand) {
  const Hull hull = buildHull(testing::boxBuildingMap(true), HullOptions{});
  expectOffsetBand(hull, 4.5, 5.5);
  expectClosedManifold(hull);
  EXPECT_FALSE(hullSelfIntersects(hull));
}

TEST(Hull, SelfIntersectionCheckDetectsCrossingTriangles) {
  Hull crossing;
  crossing.vertices = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0.5, 0.5, -1}, {0.5, 0.5, 1}, {3, 3, 0}};
  crossing.triangles = {{0, 1, 2}, {3, 4, 5}};
  EXPECT_TRUE(hullSelfIntersects(crossing));
  crossing.vertices[3].z() = 0.5;  // both new vertices above the first triangle: apart
  EXPECT_FALSE(hullSelfIntersects(crossing));
}

TEST(Hull, OnlyBoundaryVoxelsAreWrapped) {
  // A solid 3 x 3 x 3 occupied block in free space: 26 boundary voxels, the centre one left out.
  const VoxelGrid g = makeMap(makeBox(0, 0, 0, 5, 5, 5), [](const Eigen::Vector3d& c) {
    return (c.array() > 1.0).all() && (c.array() < 2.5).all() ? 2 : 1;
  });
  const Hull hull = buildHull(g, HullOptions{});
  EXPECT_EQ(hull.input_points.size(), 26u);
  expectOffsetBand(hull, 4.5, 5.5);
}

TEST(Hull, OptionsChangeTheOffset) {
  const VoxelGrid g = makeMap(makeBox(0, 0, 0, 5, 5, 5), [](const Eigen::Vector3d& c) {
    return (c.array() > 1.0).all() && (c.array() < 2.5).all() ? 2 : 1;
  });
  HullOptions options;
  options.offset_m = 3.0;
  options.alpha_m = 1.5;
  expectOffsetBand(buildHull(g, options), 2.7, 3.3);
}

TEST(Hull, MapWithoutNonFreeVoxelsIsAnError) {
  const VoxelGrid g = makeMap(makeBox(0, 0, 0, 2, 2, 2), [](const Eigen::Vector3d&) { return 1; });
  try {
    buildHull(g, HullOptions{});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "hull: the map over box [0, 0, 0] .. [2, 2, 2] has no occupied or unknown voxel: "
                 "there is nothing to wrap");
  }
}

TEST(Hull, BoxSmallerThanAVoxelIsAnError) {
  try {
    makeMap(makeBox(0, 0, 0, 2, 0.3, 2), [](const Eigen::Vector3d&) { return 0; });
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "map box is 0.3 m along y: it must be at least one voxel (0.5 m)");
  }
}

TEST(Hull, BadOptionsAreConfigErrors) {
  const VoxelGrid g = makeMap(makeBox(0, 0, 0, 2, 2, 2), [](const Eigen::Vector3d&) { return 0; });
  HullOptions options;
  options.alpha_m = 0;
  EXPECT_THROW(buildHull(g, options), ConfigError);
}

void expectSameHull(const Hull& a, const Hull& b) {
  EXPECT_EQ(a.input_points, b.input_points);
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.triangles, b.triangles);
}

TEST(HullCache, GivesBuildHullsHullAndWrapsAgainOnlyWhenItsInputChanged) {
  // A 3 x 3 x 3 occupied block in free space, and the same block with one more voxel on its side.
  const Box box = makeBox(0, 0, 0, 5, 5, 5);
  auto block = [](const Eigen::Vector3d& c) {
    return (c.array() > 1.0).all() && (c.array() < 2.5).all() ? 2 : 1;
  };
  const VoxelGrid g = makeMap(box, block);
  const VoxelGrid bumped = makeMap(box, [&](const Eigen::Vector3d& c) {
    return (c - Eigen::Vector3d(2.75, 1.75, 1.75)).norm() < 0.1 ? 2 : block(c);
  });
  const VoxelGrid empty = makeMap(box, [](const Eigen::Vector3d&) { return 1; });
  HullCache cache;
  expectSameHull(cache.build(g, HullOptions{}), buildHull(g, HullOptions{}));
  EXPECT_FALSE(cache.lastReused());
  const Hull* kept = &cache.build(g, HullOptions{});  // the same map: no wrap
  EXPECT_TRUE(cache.lastReused());
  expectSameHull(*kept, buildHull(g, HullOptions{}));
  expectSameHull(cache.build(bumped, HullOptions{}),
                 buildHull(bumped, HullOptions{}));  // one voxel more
  EXPECT_FALSE(cache.lastReused());
  // 26 points again, other ones: the bump in, the face voxel it covers out.
  EXPECT_EQ(cache.build(bumped, HullOptions{}).input_points.size(), 26u);
  EXPECT_TRUE(cache.lastReused());
  HullOptions closer;
  closer.offset_m = 3.0;
  closer.alpha_m = 1.5;
  expectSameHull(cache.build(bumped, closer), buildHull(bumped, closer));  // other options
  EXPECT_FALSE(cache.lastReused());
  // A failed build keeps nothing: the next one wraps.
  EXPECT_THROW(cache.build(empty, closer), InputError);
  expectSameHull(cache.build(bumped, closer), buildHull(bumped, closer));
  EXPECT_FALSE(cache.lastReused());
}

}  // namespace
}  // namespace vantage::geometry
