// Geometry costs per decision on a half-explored map of a box building the size of the bundled
// scene gz_house_1 (16.5 x 12.9 x 7.7 m in its suggested box): hull rebuild, clearance field,
// candidate sampling and 100 path queries between candidates.

#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "core/voxel_grid.h"
#include "geometry/candidates.h"
#include "geometry/clearance.h"
#include "geometry/hull.h"
#include "geometry/path_planner.h"

namespace {

using namespace vantage;
using namespace vantage::geometry;

bool inside(const Eigen::Vector3d& c, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return (c.array() > lo.array()).all() && (c.array() < hi.array()).all();
}

// Observed half (y < 0): ground and the building's walls and roof occupied, air free. The other
// half and the building's interior are still unknown.
const VoxelGrid& halfExploredMap() {
  static const VoxelGrid grid = [] {
    Box box;
    box.min_m = {-10.24, -8.47, 0.0};
    box.max_m = {10.24, 8.47, 9.69};
    VoxelGrid g(box, MapOptions{});
    const float occupied = g.occupiedThresholdLogOdds() + 2.0f, free_l = g.occupiedThresholdLogOdds() - 2.0f;
    const Eigen::Vector3d lo(-8.245, -6.465, 0.0), hi(8.245, 6.465, 7.687);
    const Eigen::Vector3d in_lo = lo + Eigen::Vector3d(0.5, 0.5, 0.0), in_hi = hi - Eigen::Vector3d::Constant(0.5);
    for (std::int64_t i = 0; i < g.size(); ++i) {
      const Eigen::Vector3d c = g.center(i);
      if (c.y() >= 0.0) continue;  // unexplored half
      if (c.z() < 0.5) {
        g.setLogOdds(i, occupied);
      } else if (inside(c, lo, hi)) {
        if (!inside(c, in_lo, in_hi)) g.setLogOdds(i, occupied);
      } else {
        g.setLogOdds(i, free_l);
      }
    }
    return g;
  }();
  return grid;
}

void BM_HullRebuild(benchmark::State& state) {
  const VoxelGrid& g = halfExploredMap();
  HullOptions options;
  options.refine_tolerance_m = static_cast<double>(state.range(0)) / 100.0;
  std::size_t triangles = 0, points = 0;
  for (auto _ : state) {
    const Hull hull = buildHull(g, options);
    triangles = hull.triangles.size();
    points = hull.input_points.size();
    benchmark::DoNotOptimize(triangles);
  }
  state.counters["points"] = static_cast<double>(points);
  state.counters["triangles"] = static_cast<double>(triangles);
}
BENCHMARK(BM_HullRebuild)->Arg(0)->Arg(20)->ArgName("refine_cm")->Unit(benchmark::kMillisecond);

void BM_ClearanceField(benchmark::State& state) {
  const VoxelGrid& g = halfExploredMap();
  for (auto _ : state) {
    const ClearanceField field(g);
    benchmark::DoNotOptimize(field.hasObstacles());
  }
  state.counters["voxels"] = static_cast<double>(g.size());
}
BENCHMARK(BM_ClearanceField)->Unit(benchmark::kMillisecond);

void BM_CandidateSampling(benchmark::State& state) {
  const VoxelGrid& g = halfExploredMap();
  const Hull hull = buildHull(g, HullOptions{});
  const ClearanceField field(g);
  std::mt19937_64 rng(1);
  std::size_t n = 0;
  for (auto _ : state) {
    const auto candidates =
        sampleCandidates(hull, field, FlightArea{}, g.box(), CandidateOptions{}, CameraOptions{}, rng);
    n = candidates.size();
    benchmark::DoNotOptimize(n);
  }
  state.counters["candidates"] = static_cast<double>(n);
}
BENCHMARK(BM_CandidateSampling)->Unit(benchmark::kMicrosecond);

void BM_PathQueries100(benchmark::State& state) {
  const VoxelGrid& g = halfExploredMap();
  const Hull hull = buildHull(g, HullOptions{});
  const ClearanceField field(g);
  std::mt19937_64 rng(2);
  const auto candidates =
      sampleCandidates(hull, field, FlightArea{}, g.box(), CandidateOptions{}, CameraOptions{}, rng);
  Box bounds = g.box();
  bounds.min_m.head<2>().array() -= 7.0;
  bounds.max_m.array() += 7.0;
  PathOptions options;
  options.planner = state.range(0) == 0 ? "rrt_connect" : "rrt_star";
  const FlightArea area;
  const PathPlanner planner(field, area, bounds, options, 1.0, 3);
  int reachable = 0, planned = 0;
  for (auto _ : state) {
    reachable = planned = 0;
    // From one candidate to all the others: the mission's query pattern.
    const Eigen::Vector3d from = candidates.front().pose.position_m;
    for (std::size_t k = 0; k < 100; ++k) {
      const PathResult r = planner.plan(from, candidates[1 + k % (candidates.size() - 1)].pose.position_m);
      reachable += r.reachable;
      planned += r.planned;
    }
  }
  state.counters["reachable"] = reachable;
  state.counters["planned"] = planned;
}
BENCHMARK(BM_PathQueries100)->Arg(0)->Arg(1)->ArgName("rrt_star")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
