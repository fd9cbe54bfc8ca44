#pragma once
// Synthetic analytic scenes and a standard generated map state, for tests and for timing
// (`vantage bench`, bench/core_bench.cc). No Embree: boxes and a ground plane are ray-cast
// analytically. Deterministic.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/box.h"
#include "core/camera.h"
#include "core/frame.h"
#include "core/voxel_grid.h"

namespace vantage {

struct SyntheticScene {
  std::vector<Box> solids;  // axis-aligned boxes (buildings)
  bool ground = true;       // the plane z = ground_z_m
  double ground_z_m = 0.0;
};

// Distance along the unit ray (origin, dir) to the first surface, or +inf.
double castRay(const SyntheticScene& scene, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir);

// A square z-depth frame rendered from `pose` (camera.h convention) with the camera's field of
// view; pixels without a hit are 0 (no return). max_range_m is the camera's.
DepthFrame renderDepthFrame(const SyntheticScene& scene, const Pose& pose, const CameraOptions& camera,
                            int image_size_px);

// The benchmark setting of the issue: a 29 x 32 x 25 m box (min corner (-14.5, -16, 0)) around a
// box building (12 x 16 x 12 m with a 4 x 6 x 6 m annex) on the ground.
Box benchmarkBox();
SyntheticScene benchmarkScene();
// n poses on a circle of radius 13 m at 8 m height, yaw towards the box axis, mount pitch,
// starting at angle start_rad and covering span_rad.
std::vector<Pose> benchmarkPoses(int n, double start_rad = 0.0, double span_rad = 2.0 * kPi,
                                 double mount_pitch_deg = 45.0);
// Views that build the benchmark state (8 on the first half of the circle at each of 4, 12 and
// 20 m height) and of the gain benchmark (16 on the whole circle at 10 m height: half of them
// face mapped surfaces, half unexplored ones).
std::vector<Pose> benchmarkIntegrationPoses();
std::vector<Pose> benchmarkGainPoses();
// The standard half-explored state: the benchmark scene integrated from
// benchmarkIntegrationPoses() with `image_size_px` frames, in `box`.
VoxelGrid makeBenchmarkState(const MapOptions& map = MapOptions{}, const CameraOptions& camera = CameraOptions{},
                             int image_size_px = 128, const Box& box = benchmarkBox());
// A 104 x 64 x 52 m box (15 times the benchmark box's voxels, the size of docs/performance.md's
// 100 x 60 x 50 m site) with the benchmark box's centre in x and y, on the ground: for how the
// costs over the whole grid grow with the site.
Box largeBenchmarkBox();

// The inputs of the covariance intersections of `voxels` surface voxels, each seen from
// `views_per_voxel` views one after the other (centres 5-15 m away, above it), as the map update
// makes them (MODEL 4): the voxel's information, then the single-view or one pair estimate per
// stored view; the voxel's information follows each fusion's result.
std::vector<std::vector<Eigen::Matrix3d>> syntheticSurfaceFusions(int voxels, int views_per_voxel,
                                                                  std::uint64_t seed);

// Wall-clock figures of the core operations on the standard state, for `vantage bench` (one
// core, steady clock, medians over `repeats`). Keys as in the issue.
struct CoreTimingOptions {
  int repeats = 5;               // timed repetitions (median)
  int state_image_size_px = 128;  // frames that build the benchmark state
  int gain_rays_per_axis = 64;
  bool include_1020 = true;      // also time a 1020 x 1020 frame integration
};
struct CoreTimings {
  double integrate_ms_256 = 0;           // one 256 x 256 depth frame into the half-explored map
  double integrate_ms_1020 = 0;          // one 1020 x 1020 frame (0 when not measured)
  double gain_ms_per_frame_dense = 0;    // expected_uncertainty, R x R rays
  double gain_ms_per_frame_reference = 0;  // the OctoMap reference on the same map and rays
  double gain_speedup = 0;               // reference / dense
  double ns_per_voxel_step_dense = 0;
  double ns_per_voxel_step_reference = 0;
  double voxel_steps_per_frame = 0;
  double ci_closed_form_ns = 0;          // two-input 3x3 closed-form weight
  double ci_ceres_us = 0;                // n-input trace refinement (seed + Ceres), 4 inputs
  double explored_fraction = 0;          // of the benchmark state
  std::int64_t surface_voxels = 0;
};
CoreTimings timeCoreOperations(const CoreTimingOptions& options = CoreTimingOptions{});

}  // namespace vantage
