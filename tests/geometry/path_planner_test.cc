#include "geometry/path_planner.h"

#include <cmath>
#include <thread>

#include <gtest/gtest.h>

#include "core/error.h"
#include "geometry/candidates.h"
#include "test_maps.h"

namespace vantage::geometry {
namespace {

using testing::BruteDistance;
using testing::inBox;
using testing::makeBox;
using testing::makeMap;

// Box [0,30]x[0,20]x[0,12]: ground occupied, a full-height wall x in [14.5, 15.5], y in [0, 14].
VoxelGrid wallMap() {
  return makeMap(makeBox(0, 0, 0, 30, 20, 12), [](const Eigen::Vector3d& c) {
    if (c.z() < 0.5) return 2;
    if (inBox(c, 14.5, 0, 0, 15.5, 14, 12)) return 2;
    return 1;
  });
}

// Every point of the path (every 2 cm) is clear by brute force and inside the bounds and area.
void expectSafe(const Path& path, const BruteDistance& brute, double clearance_m,
                const Box& bounds, const FlightArea& area) {
  ASSERT_GE(path.points_m.size(), 2u);
  for (std::size_t k = 1; k < path.points_m.size(); ++k) {
    const Eigen::Vector3d a = path.points_m[k - 1], b = path.points_m[k];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.02)));
    for (int s = 0; s <= n; ++s) {
      const Eigen::Vector3d p = a + (b - a) * (double(s) / n);
      ASSERT_GE(brute(p), clearance_m - 1e-9) << "leg " << k << " at " << p.transpose();
      ASSERT_TRUE(bounds.contains(p)) << p.transpose();
      ASSERT_TRUE(area.contains(p)) << p.transpose();
    }
  }
}

TEST(PathPlanner, ClearStraightSegmentIsKept) {
  const VoxelGrid g = wallMap();
  const ClearanceField field(g);
  const FlightArea area;
  const PathPlanner planner(field, area, g.box(), PathOptions{}, 1.0, 1);
  const PathResult r = planner.plan({5, 5, 4}, {12, 8, 6});
  ASSERT_TRUE(r.reachable) << r.reason;
  EXPECT_FALSE(r.planned);
  ASSERT_EQ(r.path.points_m.size(), 2u);
  EXPECT_NEAR(r.path.lengthM(), std::sqrt(49.0 + 9.0 + 4.0), 1e-12);
}

TEST(PathPlanner, BlockedStraightLineGoesAroundTheWall) {
  const VoxelGrid g = wallMap();
  const ClearanceField field(g);
  const BruteDistance brute(g);
  const FlightArea area;
  for (const char* name : {"rrt_connect", "rrt_star"}) {
    PathOptions options;
    options.planner = name;
    const PathPlanner planner(field, area, g.box(), options, 1.0, 3);
    const Eigen::Vector3d from(5, 5, 4), to(25, 5, 4);
    const PathResult r = planner.plan(from, to);
    ASSERT_TRUE(r.reachable) << name << ": " << r.reason;
    EXPECT_TRUE(r.planned);
    EXPECT_EQ(r.path.points_m.front(), from);
    EXPECT_EQ(r.path.points_m.back(), to);
    expectSafe(r.path, brute, 1.0, g.box(), area);
    // Crossing x = 15 needs y >= 15: at least 2 * |(10, 10)| long; simplified, not much more.
    EXPECT_GE(r.path.lengthM(), 2 * std::sqrt(200.0) - 1e-9) << name;
    EXPECT_LE(r.path.lengthM(), 1.35 * 2 * std::sqrt(200.0)) << name;
    // A detour turns: at least the 45 deg needed to reach y = 15 and come back.
    EXPECT_GT(r.path.maxDirectionChangeRad(Eigen::Vector3d::Zero()), degToRad(40.0)) << name;
  }
}

// A vehicle that new data left 0.7 m from the wall (clearance 1 m; the wall's face is x = 14.5)
// backs away first: the path starts where it is, its first leg runs straight away from the wall
// with a clearance that never falls below 0.7 m, and from the second point on every point keeps
// the full metre. Inside the wall there is no way out.
TEST(PathPlanner, AVehicleTooCloseToASurfaceBacksAwayFirst) {
  const VoxelGrid g = wallMap();
  const ClearanceField field(g);
  const BruteDistance brute(g);
  const FlightArea area;
  const PathPlanner planner(field, area, g.box(), PathOptions{}, 1.0, 1);
  const Eigen::Vector3d from(13.8, 5.25, 6.25), to(5, 5, 6);
  ASSERT_NEAR(brute(from), 0.7, 1e-9);
  ASSERT_FALSE(planner.pointProblem(from).empty());
  const PathResult r = planner.plan(from, to);
  ASSERT_TRUE(r.reachable) << r.reason << " field " << field.distanceM(from);
  ASSERT_GE(r.path.points_m.size(), 3u);
  EXPECT_EQ(r.path.points_m.front(), from);
  const Eigen::Vector3d out = r.path.points_m[1];
  EXPECT_LT(out.x(), from.x());                            // away from the wall
  EXPECT_NEAR(out.y(), from.y(), 1e-9);                    // straight out, along the normal
  EXPECT_LE((out - from).norm(), 2.0);                     // at most two clearances
  for (int k = 0; k <= 100; ++k) EXPECT_GE(brute(from + (out - from) * (k / 100.0)), 0.7 - 1e-9);
  Path rest;
  rest.points_m.assign(r.path.points_m.begin() + 1, r.path.points_m.end());
  expectSafe(rest, brute, 1.0, g.box(), area);
  EXPECT_FALSE(planner.plan(Eigen::Vector3d(15.0, 5.25, 6.25), to).reachable);  // in the wall
}

TEST(PathPlanner, DeterministicForAGivenSeed) {
  const VoxelGrid g = wallMap();
  const ClearanceField field(g);
  const FlightArea area;
  for (const char* name : {"rrt_connect", "rrt_star"}) {
    PathOptions options;
    options.planner = name;
    options.max_iterations = 500;
    const PathPlanner a(field, area, g.box(), options, 1.0, 9);
    const PathPlanner b(field, area, g.box(), options, 1.0, 9);
    const PathResult r1 = a.plan({5, 5, 4}, {25, 6, 5});
    const PathResult r2 = a.plan({5, 5, 4}, {25, 6, 5});
    // Other queries first, on another thread: neither the order nor the thread matter (RRT*'s
    // goal bias draws from the query's seed, not OMPL's global sequence).
    PathResult r3;
    std::thread other([&] {
      b.plan({5, 20, 4}, {25, 20, 5});
      b.plan({5, 5, 6}, {25, 8, 4});
      r3 = b.plan({5, 5, 4}, {25, 6, 5});
    });
    other.join();
    ASSERT_TRUE(r1.reachable && r2.reachable && r3.reachable) << name;
    EXPECT_EQ(r1.path.points_m, r2.path.points_m) << name;
    EXPECT_EQ(r1.path.points_m, r3.path.points_m) << name;
  }
}

TEST(PathPlanner, UnreachableTargetsComeWithAReason) {
  // A sealed room: shell [3.5, 8.5]^3 occupied, the 4 m cavity inside free.
  const VoxelGrid g = makeMap(makeBox(0, 0, 0, 14, 14, 12), [](const Eigen::Vector3d& c) {
    if (inBox(c, 4, 4, 4, 8, 8, 8)) return 1;
    if (inBox(c, 3.5, 3.5, 3.5, 8.5, 8.5, 8.5)) return 2;
    return 1;
  });
  const ClearanceField field(g);
  FlightArea area;
  PathOptions options;
  options.max_iterations = 300;
  const PathPlanner planner(field, area, g.box(), options, 1.0, 5);
  const PathResult sealed = planner.plan({1.5, 1.5, 4}, {6, 6, 6});
  EXPECT_FALSE(sealed.reachable);
  EXPECT_TRUE(sealed.path.points_m.empty());
  EXPECT_EQ(sealed.reason,
            "the straight segment [1.5, 1.5, 4] -> [6, 6, 6] is blocked and rrt_connect found no "
            "path in 300 iterations (paths.max_iterations)");
  PathOptions capped = options;
  capped.max_iterations = 100000000;
  capped.time_cap_s = 0.01;
  EXPECT_EQ(PathPlanner(field, area, g.box(), capped, 1.0, 5).plan({1.5, 1.5, 4}, {6, 6, 6}).reason,
            "the straight segment [1.5, 1.5, 4] -> [6, 6, 6] is blocked and rrt_connect found no "
            "path in 0.01 s (paths.time_cap_s)");
  const PathResult in_wall = planner.plan({1.5, 1.5, 4}, {3.75, 6, 6});
  EXPECT_FALSE(in_wall.reachable);
  EXPECT_EQ(in_wall.reason,
            "target [3.75, 6, 6] is not a valid position: its clearance 0 m is below 1 m");
  const PathResult low = planner.plan({1.5, 1.5, 1}, {12, 12, 4});
  EXPECT_EQ(low.reason,
            "start [1.5, 1.5, 1] is not a valid position: its altitude 1 m is outside the flight "
            "band 2 .. 120 m");
  area.polygon_m = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  const PathPlanner fenced(field, area, g.box(), options, 1.0, 5);
  EXPECT_EQ(fenced.plan({1.5, 1.5, 4}, {12, 12, 4}).reason,
            "target [12, 12, 4] is not a valid position: it is outside the flight area polygon");
}

TEST(PathPlanner, BadOptionsAreConfigErrors) {
  const VoxelGrid g = wallMap();
  const ClearanceField field(g);
  const FlightArea area;
  PathOptions options;
  options.planner = "prm";
  EXPECT_THROW(PathPlanner(field, area, g.box(), options, 1.0, 1), ConfigError);
  EXPECT_THROW(PathPlanner(field, area, g.box(), PathOptions{}, -1.0, 1), ConfigError);
}

// Property: random queries around a half-explored box building and an L-shaped building; every
// returned path is safe when checked densely by brute force, and most queries succeed.
TEST(PathPlanner, NoPathEverViolatesTheClearance) {
  int maps = 0;
  for (const VoxelGrid& g : {testing::boxBuildingMap(true), testing::lBuildingMap()}) {
    ++maps;
    const ClearanceField field(g);
    const BruteDistance brute(g);
    FlightArea area;
    Box bounds = g.box();
    bounds.min_m.head<2>().array() -= 6.0;
    bounds.max_m.array() += 6.0;
    const double clearance_m = 1.0;
    const PathPlanner planner(field, area, bounds, PathOptions{}, clearance_m, 17);
    std::mt19937_64 rng(100 + maps);
    auto randomValidPoint = [&] {
      for (;;) {
        const Eigen::Vector3d u(uniform01(rng), uniform01(rng), uniform01(rng));
        const Eigen::Vector3d p = bounds.min_m + (bounds.size().array() * u.array()).matrix();
        if (planner.pointProblem(p).empty()) return p;
      }
    };
    int reachable = 0, planned = 0;
    const int queries = 30;
    for (int q = 0; q < queries; ++q) {
      const Eigen::Vector3d from = randomValidPoint(), to = randomValidPoint();
      const PathResult r = planner.plan(from, to);
      if (!r.reachable) continue;
      ++reachable;
      planned += r.planned;
      expectSafe(r.path, brute, clearance_m, bounds, area);
    }
    EXPECT_GE(reachable, queries - 2) << "map " << maps;
    EXPECT_GE(planned, 3) << "map " << maps;  // the property covers OMPL paths, not only lines
  }
}

}  // namespace
}  // namespace vantage::geometry
