// Geometry costs per decision on a half-explored map of the bundled scene gz_house_1: hull
// rebuild, clearance field, candidate sampling and 100 path queries between candidates.

#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include <cmath>

#include "core/camera.h"
#include "core/map_update.h"
#include "core/synthetic.h"
#include "core/voxel_grid.h"
#include "geometry/candidates.h"
#include "geometry/clearance.h"
#include "geometry/hull.h"
#include "geometry/path_planner.h"
#include "io/scene.h"
#include "io/sim_camera.h"

namespace {

using namespace vantage;
using namespace vantage::geometry;

// The bundled scene gz_house_1 in its suggested box, half explored: the map after 12 simulated
// depth frames (128 px) from the southern half of a circle around the house. The northern half
// and the inside stay unknown.
const VoxelGrid& halfExploredMap() {
  static const VoxelGrid grid = [] {
    const io::Scene scene = io::loadScene("gz_house_1");
    VoxelGrid g(scene.default_box, MapOptions{});
    CameraOptions camera;
    MapUpdater updater(MapOptions{}, camera);
    io::DepthRenderer renderer(scene.mesh);
    const Eigen::Vector2d axis = scene.default_box.center().head<2>();
    for (int k = 0; k < 12; ++k) {
      const double a = -kPi + kPi * (k + 0.5) / 12.0;  // angles in (-pi, 0): the south side
      Pose pose;
      pose.position_m = Eigen::Vector3d(axis.x() + 14.0 * std::cos(a), axis.y() + 12.0 * std::sin(a), 8.0);
      pose.yaw_rad = yawTowardsAxis(pose.position_m, axis);
      pose.pitch_rad = degToRad(camera.mount_pitch_deg);
      updater.integrate(g, renderer.render(pose, camera, 128, 0));
    }
    return g;
  }();
  return grid;
}

// core/synthetic.h's half-explored benchmark state in its 104 x 64 x 52 m box: how the work over
// the whole grid grows with a 100 m site.
const VoxelGrid& largeMap() {
  static const VoxelGrid grid = makeBenchmarkState(MapOptions{}, CameraOptions{}, 128, largeBenchmarkBox());
  return grid;
}

void BM_HullRebuild(benchmark::State& state) {
  const VoxelGrid& g = state.range(1) == 1 ? largeMap() : halfExploredMap();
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
BENCHMARK(BM_HullRebuild)
    ->ArgsProduct({{0, 20}, {0, 1}})
    ->ArgNames({"refine_cm", "large"})
    ->Unit(benchmark::kMillisecond);

// A decision whose map boundary did not change: the boundary points and their comparison with
// the kept hull's, no wrap (geometry::HullCache).
void BM_HullCacheHit(benchmark::State& state) {
  const VoxelGrid& g = state.range(0) == 1 ? largeMap() : halfExploredMap();
  HullCache cache;
  cache.build(g, HullOptions{});
  for (auto _ : state) {
    const Hull& hull = cache.build(g, HullOptions{});
    benchmark::DoNotOptimize(hull.triangles.data());
  }
  state.counters["reused"] = cache.lastReused() ? 1 : 0;
}
BENCHMARK(BM_HullCacheHit)->Arg(0)->Arg(1)->ArgName("large")->Unit(benchmark::kMillisecond);

void BM_ClearanceField(benchmark::State& state) {
  const VoxelGrid& g = state.range(0) == 1 ? largeMap() : halfExploredMap();
  for (auto _ : state) {
    const ClearanceField field(g);
    benchmark::DoNotOptimize(field.hasObstacles());
  }
  state.counters["voxels"] = static_cast<double>(g.size());
}
BENCHMARK(BM_ClearanceField)->Arg(0)->Arg(1)->ArgName("large")->Unit(benchmark::kMillisecond);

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
