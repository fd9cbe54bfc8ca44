#include <algorithm>
// Core benchmarks (issue 3): frame integration, frame gain (dense engine and OctoMap reference in
// the same run, with their ratio), covariance intersection. Standard state: core/synthetic.h.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <memory>

#include "core/covariance_intersection.h"
#include "core/depth_uncertainty.h"
#include "core/gain_model.h"
#include "core/map_update.h"
#include "core/octomap_convert.h"
#include "core/reference_gain.h"
#include "core/synthetic.h"

namespace vantage {
namespace {

const VoxelGrid& benchState() {
  static const VoxelGrid grid = makeBenchmarkState();
  return grid;
}

// The same views integrated into largeBenchmarkBox(): the same explored part, 15 times the voxels.
const VoxelGrid& largeBenchState() {
  static const VoxelGrid grid = makeBenchmarkState(MapOptions{}, CameraOptions{}, 128, largeBenchmarkBox());
  return grid;
}

void BM_Integrate(benchmark::State& state) {
  const int size = static_cast<int>(state.range(0));
  const MapOptions map;
  const CameraOptions camera;
  const SyntheticScene scene = benchmarkScene();
  std::vector<DepthFrame> frames;
  for (const Pose& p : benchmarkGainPoses()) frames.push_back(renderDepthFrame(scene, p, camera, size));
  VoxelGrid grid = benchState();
  MapUpdater updater(map, camera);
  std::size_t k = 0;
  std::int64_t endpoints = 0, surfaces = 0, refined = 0;
  for (auto _ : state) {
    updater.integrate(grid, frames[k++ % frames.size()]);
    endpoints += updater.lastStats().endpoints;
    surfaces += updater.lastStats().surface_updates;
    refined += updater.lastStats().ci_refined;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["fps"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
  state.counters["endpoints"] = endpoints / n;
  state.counters["surface_updates"] = surfaces / n;
  state.counters["ceres_refined"] = refined / n;
}
BENCHMARK(BM_Integrate)->Arg(256)->Arg(1020)->Unit(benchmark::kMillisecond);

// The no-return evidence at its worst (docs/model.md 27): frames with no return at all, from the
// benchmark poses into the unknown part of a fresh map (every sampled pixel walks its full range).
void BM_IntegrateNoReturn(benchmark::State& state) {
  const int size = static_cast<int>(state.range(0));
  const MapOptions map;
  const CameraOptions camera;
  std::vector<DepthFrame> frames;
  const SyntheticScene scene = benchmarkScene();
  for (const Pose& p : benchmarkGainPoses()) {
    DepthFrame f = renderDepthFrame(scene, p, camera, size);
    std::fill(f.depth_m.begin(), f.depth_m.end(), 0.0f);
    frames.push_back(std::move(f));
  }
  VoxelGrid grid(benchmarkBox(), map);
  MapUpdater updater(map, camera);
  std::size_t k = 0;
  std::int64_t rays = 0, voxels = 0;
  for (auto _ : state) {
    updater.integrate(grid, frames[k++ % frames.size()]);
    rays += updater.lastStats().no_return_rays;
    voxels += updater.lastStats().no_return_voxels;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["no_return_rays"] = rays / n;
  state.counters["voxels_counted"] = voxels / n;
}
BENCHMARK(BM_IntegrateNoReturn)->Arg(256)->Arg(1020)->Unit(benchmark::kMillisecond);

// Arg 0: the dense engine; 1: the OctoMap reference; 2: the dense engine from views 20 m from the
// axis, outside the box (as candidates 5 m off a structure often are: rays are clipped first).
void BM_FrameGain(benchmark::State& state) {
  const bool reference = state.range(0) == 1;
  const MapOptions map;
  const CameraOptions camera;
  GainOptions gain;
  gain.rays_per_axis = 64;
  const VoxelGrid& grid = benchState();
  const auto dense = makeGainModel(gain, camera, map);
  const ReferenceGain ref(gain, camera, map);
  const auto tree = toOcTree(grid);
  const ReferenceSideData side = makeReferenceSideData(grid);
  std::vector<Pose> poses = benchmarkGainPoses();
  if (state.range(0) == 2) {
    const Eigen::Vector2d axis = benchmarkBox().center().head<2>();
    for (Pose& p : poses) {
      const Eigen::Vector2d r = (p.position_m.head<2>() - axis).normalized();
      p.position_m.head<2>() = axis + 20.0 * r;
    }
  }
  GainScratch scratch;
  dense->frameGain(grid, poses[0], scratch);
  const std::int64_t s0 = scratch.voxel_steps, r0 = ref.voxelSteps();
  std::size_t k = 0;
  for (auto _ : state) {
    const Pose& p = poses[k++ % poses.size()];
    benchmark::DoNotOptimize(reference ? ref.frameGain(*tree, side, p) : dense->frameGain(grid, p, scratch));
  }
  const double steps = static_cast<double>(reference ? ref.voxelSteps() - r0 : scratch.voxel_steps - s0);
  state.counters["voxel_steps_per_frame"] = steps / state.iterations();
  state.counters["ns_per_voxel_step"] =
      benchmark::Counter(steps, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel(reference ? "octomap reference" : (state.range(0) == 2 ? "dense, views outside the box" : "dense"));
}
BENCHMARK(BM_FrameGain)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// The baselines compare runs (MODEL 9) on the same state and poses, 64 x 64 rays, dense engine.
// Arg 0: proximity_count; 1: vasquez_gomez.
void BM_BaselineFrameGain(benchmark::State& state) {
  GainOptions gain;
  gain.model = state.range(0) == 0 ? "proximity_count" : "vasquez_gomez";
  gain.rays_per_axis = 64;
  const VoxelGrid& grid = benchState();
  const auto model = makeGainModel(gain, CameraOptions{}, MapOptions{});
  const std::vector<Pose> poses = benchmarkGainPoses();
  GainScratch scratch;
  model->frameGain(grid, poses[0], scratch);
  const std::int64_t s0 = scratch.voxel_steps;
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(model->frameGain(grid, poses[k++ % poses.size()], scratch));
  state.counters["voxel_steps_per_frame"] = static_cast<double>(scratch.voxel_steps - s0) / state.iterations();
}
BENCHMARK(BM_BaselineFrameGain)->ArgName("model")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The octant free-space fields of the gain's walk, rebuilt once per map change (per decision and
// scoring thread).
// A candidate's path gain (MODEL 6, distinct voxels): a 40 m straight path past the half-explored
// state, frames every 1 m looking at the box's axis. Arg 0: exhaustive (every frame and ray);
// arg 1: the screen of gain.evaluation screened (every second frame, a quarter of the rays).
// large 1: the same in largeBenchmarkBox(), 15 times the voxels (the walk's cost should not grow
// with the grid; measured: it does not).
void BM_PathGain(benchmark::State& state) {
  const bool screen = state.range(0) == 1;
  const MapOptions map;
  const CameraOptions camera;
  const GainOptions gain;
  const VoxelGrid& grid = state.range(1) == 1 ? largeBenchState() : benchState();
  const auto model = makeGainModel(gain, camera, map);
  const Box box = benchmarkBox();
  const Eigen::Vector2d axis = box.center().head<2>();
  const Eigen::Vector3d a(box.min_m.x() - 4.0, box.min_m.y() - 4.0, 8.0), b = a + Eigen::Vector3d(40.0, 0, 4.0).normalized() * 40.0;
  std::vector<Pose> views;
  const int stride = screen ? gain.screen_frame_stride : 1;
  for (int k = stride; k <= 40; k += stride) {
    Pose p;
    p.position_m = a + (b - a) * (k / 40.0);
    p.yaw_rad = yawTowardsAxis(p.position_m, axis);
    p.pitch_rad = degToRad(camera.mount_pitch_deg);
    views.push_back(p);
  }
  GainScratch scratch;
  model->expectedGain(grid, views, scratch);  // the octant fields, once
  for (auto _ : state)
    benchmark::DoNotOptimize(screen ? model->screenGain(grid, views, scratch) : model->expectedGain(grid, views, scratch));
  state.counters["frames"] = static_cast<double>(views.size());
}
BENCHMARK(BM_PathGain)->ArgsProduct({{0, 1}, {0, 1}})->ArgNames({"screen", "large"})->Unit(benchmark::kMillisecond);

// rule 0: the paper's gain (free state); 1: Vasquez-Gomez's free band (an occupancy per voxel).
void BM_OctantFields(benchmark::State& state) {
  const VoxelGrid& grid = state.range(0) == 1 ? largeBenchState() : benchState();
  const PassRule rule = state.range(1) == 1 ? PassRule::FreeBand : PassRule::FreeState;
  GainScratch scratch;
  for (auto _ : state) {
    scratch.octant_key.revision = ~std::uint64_t{0};  // force the rebuild
    benchmark::DoNotOptimize(scratch.octantDistance(grid, rule, 0, 0.5));
  }
  state.counters["voxels"] = static_cast<double>(grid.size());
}
BENCHMARK(BM_OctantFields)->ArgsProduct({{0, 1}, {0, 1}})->ArgNames({"large", "rule"})->Unit(benchmark::kMillisecond);

// Both engines timed in one loop on identical rays and map; the counter is the ratio.
void BM_FrameGainSpeedup(benchmark::State& state) {
  CoreTimingOptions o;
  o.repeats = 3;
  o.include_1020 = false;
  for (auto _ : state) {
    const CoreTimings t = timeCoreOperations(o);
    state.counters["dense_ms"] = t.gain_ms_per_frame_dense;
    state.counters["reference_ms"] = t.gain_ms_per_frame_reference;
    state.counters["speedup"] = t.gain_speedup;
    state.counters["ns_step_dense"] = t.ns_per_voxel_step_dense;
    state.counters["ns_step_reference"] = t.ns_per_voxel_step_reference;
    std::printf("gain speedup dense vs octomap reference: %.1fx (%.3f ms vs %.3f ms per frame)\n",
                t.gain_speedup, t.gain_ms_per_frame_dense, t.gain_ms_per_frame_reference);
  }
}
BENCHMARK(BM_FrameGainSpeedup)->Iterations(1)->Unit(benchmark::kMillisecond);

std::vector<Eigen::Matrix3d> ciInputs() {
  const double f = CameraOptions{}.modelFocalPx();
  const Eigen::Vector3d x(0, 0, 0);
  return {pairInformation(x, {10, 0, 8}, {9, 3, 8}, 1.0, f, 1e7), pairInformation(x, {0, 10, 8}, {-4, 9, 8}, 1.0, f, 1e7),
          pairInformation(x, {-10, 0, 8}, {-9, -4, 8}, 1.0, f, 1e7),
          pairInformation(x, {0, -10, 8}, {5, -9, 8}, 1.0, f, 1e7)};
}

void BM_CiClosedForm(benchmark::State& state) {
  const auto in = ciInputs();
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(closedFormCiWeight(in[k & 3], in[(k + 1) & 3]));
    ++k;
  }
}
BENCHMARK(BM_CiClosedForm);

void BM_CiSequentialSeed(benchmark::State& state) {
  const auto in = ciInputs();
  for (auto _ : state) benchmark::DoNotOptimize(fuseSequentialClosedFormInfo(in).trace);
}
BENCHMARK(BM_CiSequentialSeed);

void BM_CiCeres(benchmark::State& state) {
  const auto in = ciInputs();
  bool refined = false;
  for (auto _ : state) {
    const CiResult r = fuseCovarianceIntersectionInfo(in);
    refined = r.refined;
    benchmark::DoNotOptimize(r.trace);
  }
  state.SetLabel(refined ? "refined by Ceres" : "seed kept");
}
BENCHMARK(BM_CiCeres)->Unit(benchmark::kMicrosecond);

// The fusions of the map update, one per voxel and view (core/synthetic.h): the seed, its duality
// gap and, for those the gap does not settle, Ceres. Time per fusion.
void BM_CiMapFusions(benchmark::State& state) {
  const auto fusions = syntheticSurfaceFusions(30, 11, 5);
  std::size_t k = 0;
  int refined = 0;
  for (auto _ : state) {
    const CiResult r = fuseCovarianceIntersectionInfo(fusions[k++ % fusions.size()]);
    refined += r.refined ? 1 : 0;
    benchmark::DoNotOptimize(r.trace);
  }
  state.counters["refined_share"] = static_cast<double>(refined) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_CiMapFusions)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace vantage

BENCHMARK_MAIN();
