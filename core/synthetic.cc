#include "core/synthetic.h"

#include <cmath>
#include <limits>

#include <algorithm>
#include <chrono>
#include <random>

#include "core/covariance_intersection.h"
#include "core/depth_uncertainty.h"
#include "core/gain_model.h"
#include "core/map_update.h"
#include "core/metrics.h"
#include "core/octomap_convert.h"
#include "core/rank_one_ci.h"
#include "core/reference_gain.h"

namespace vantage {

namespace {

double rayBox(const Box& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-15) {
      if (o[a] < b.min_m[a] || o[a] > b.max_m[a]) return std::numeric_limits<double>::infinity();
      continue;
    }
    double ta = (b.min_m[a] - o[a]) / d[a], tb = (b.max_m[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return std::numeric_limits<double>::infinity();
  }
  return t0 > 0 ? t0 : std::numeric_limits<double>::infinity();
}

}  // namespace

double castRay(const SyntheticScene& scene, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& b : scene.solids) best = std::min(best, rayBox(b, o, d));
  if (scene.ground && d.z() < 0 && o.z() > scene.ground_z_m) best = std::min(best, (scene.ground_z_m - o.z()) / d.z());
  return best;
}

DepthFrame renderDepthFrame(const SyntheticScene& scene, const Pose& pose, const CameraOptions& camera,
                            int image_size_px) {
  DepthFrame f;
  f.width = f.height = image_size_px;
  f.fx_px = f.fy_px = camera.focalPx(image_size_px);
  f.cx_px = f.cy_px = 0.5 * image_size_px;
  f.T_world_camera = worldFromCamera(pose);
  f.max_range_m = camera.max_range_m;
  f.depth_m.assign(static_cast<std::size_t>(image_size_px) * image_size_px, 0.0f);
  const Eigen::Matrix3d R = f.T_world_camera.linear();
  for (int row = 0; row < image_size_px; ++row) {
    for (int col = 0; col < image_size_px; ++col) {
      const Eigen::Vector3d ray_c((col + 0.5 - f.cx_px) / f.fx_px, (row + 0.5 - f.cy_px) / f.fy_px, 1.0);
      const double n = ray_c.norm();
      const double t = castRay(scene, pose.position_m, R * (ray_c / n));
      if (std::isfinite(t)) f.depth_m[static_cast<std::size_t>(row) * image_size_px + col] = static_cast<float>(t / n);
    }
  }
  return f;
}

Box benchmarkBox() {
  Box b;
  b.min_m = Eigen::Vector3d(-14.5, -16.0, 0.0);
  b.max_m = Eigen::Vector3d(14.5, 16.0, 25.0);
  return b;
}

SyntheticScene benchmarkScene() {
  SyntheticScene s;
  Box main, annex;
  main.min_m = Eigen::Vector3d(-6.0, -8.0, -1.0);
  main.max_m = Eigen::Vector3d(6.0, 8.0, 12.0);
  annex.min_m = Eigen::Vector3d(6.0, -3.0, -1.0);
  annex.max_m = Eigen::Vector3d(10.0, 3.0, 6.0);
  s.solids = {main, annex};
  return s;
}

std::vector<Pose> benchmarkPoses(int n, double start_rad, double span_rad, double mount_pitch_deg) {
  std::vector<Pose> poses;
  const Eigen::Vector2d axis = benchmarkBox().center().head<2>();
  for (int k = 0; k < n; ++k) {
    const double a = start_rad + span_rad * k / std::max(1, n);
    Pose p;
    p.position_m = Eigen::Vector3d(axis.x() + 13.0 * std::cos(a), axis.y() + 13.0 * std::sin(a), 8.0);
    p.yaw_rad = yawTowardsAxis(p.position_m, axis);
    p.pitch_rad = degToRad(mount_pitch_deg);
    poses.push_back(p);
  }
  return poses;
}

std::vector<Pose> benchmarkIntegrationPoses() {
  std::vector<Pose> poses;
  for (double z : {4.0, 12.0, 20.0}) {
    for (Pose p : benchmarkPoses(8, 0.0, kPi)) {
      p.position_m.z() = z;
      poses.push_back(p);
    }
  }
  return poses;
}

std::vector<Pose> benchmarkGainPoses() {
  std::vector<Pose> poses = benchmarkPoses(16, 0.1, 2.0 * kPi);
  for (auto& p : poses) p.position_m.z() = 10.0;
  return poses;
}

Box largeBenchmarkBox() {
  Box b;
  b.min_m = Eigen::Vector3d(-52.0, -32.0, 0.0);
  b.max_m = Eigen::Vector3d(52.0, 32.0, 52.0);
  return b;
}

VoxelGrid makeBenchmarkState(const MapOptions& map, const CameraOptions& camera, int image_size_px, const Box& box) {
  VoxelGrid grid(box, map);
  MapUpdater updater(map, camera);
  const SyntheticScene scene = benchmarkScene();
  for (const Pose& p : benchmarkIntegrationPoses())
    updater.integrate(grid, renderDepthFrame(scene, p, camera, image_size_px));
  return grid;
}

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Integration time per frame, each repetition on a fresh copy of `base` (copy not timed).
double timeIntegration(const VoxelGrid& base, const MapOptions& map, const CameraOptions& camera,
                       int size, int repeats) {
  const SyntheticScene scene = benchmarkScene();
  const std::vector<Pose> poses = benchmarkGainPoses();
  std::vector<DepthFrame> frames;
  for (int k = 0; k < std::min<int>(4, static_cast<int>(poses.size())); ++k)
    frames.push_back(renderDepthFrame(scene, poses[static_cast<std::size_t>(k) * 4 % poses.size()], camera, size));
  MapUpdater updater(map, camera);
  std::vector<double> ms;
  for (int r = 0; r < repeats; ++r) {
    VoxelGrid grid = base;
    const auto t0 = Clock::now();
    for (const auto& f : frames) updater.integrate(grid, f);
    ms.push_back(msSince(t0) / static_cast<double>(frames.size()));
  }
  return median(ms);
}

}  // namespace

CoreTimings timeCoreOperations(const CoreTimingOptions& o) {
  CoreTimings t;
  const MapOptions map;
  const CameraOptions camera;
  const int repeats = std::max(1, o.repeats);
  const VoxelGrid grid = makeBenchmarkState(map, camera, o.state_image_size_px);
  t.explored_fraction = static_cast<double>(exploredVoxels(grid)) / static_cast<double>(grid.size());
  t.surface_voxels = grid.numSlots();
  t.integrate_ms_256 = timeIntegration(grid, map, camera, 256, repeats);
  if (o.include_1020) t.integrate_ms_1020 = timeIntegration(grid, map, camera, 1020, std::max(1, repeats / 2));

  GainOptions gain;
  gain.rays_per_axis = o.gain_rays_per_axis;
  const auto dense = makeGainModel(gain, camera, map);
  const ReferenceGain reference(gain, camera, map);
  const auto tree = toOcTree(grid);
  const ReferenceSideData side = makeReferenceSideData(grid);
  const std::vector<Pose> poses = benchmarkGainPoses();
  GainScratch scratch;
  dense->frameGain(grid, poses[0], scratch);  // warm-up (sizes the scratch)
  std::vector<double> dense_ms, ref_ms;
  std::int64_t dense_steps = 0, ref_steps = 0;
  double sink = 0;
  for (int r = 0; r < repeats; ++r) {
    const std::int64_t s0 = scratch.voxel_steps;
    auto t0 = Clock::now();
    for (const auto& p : poses) sink += dense->frameGain(grid, p, scratch);
    dense_ms.push_back(msSince(t0) / static_cast<double>(poses.size()));
    dense_steps = scratch.voxel_steps - s0;
    const std::int64_t r0 = reference.voxelSteps();
    t0 = Clock::now();
    for (const auto& p : poses) sink -= reference.frameGain(*tree, side, p);
    ref_ms.push_back(msSince(t0) / static_cast<double>(poses.size()));
    ref_steps = reference.voxelSteps() - r0;
  }
  t.gain_ms_per_frame_dense = median(dense_ms);
  t.gain_ms_per_frame_reference = median(ref_ms);
  t.gain_speedup = t.gain_ms_per_frame_reference / std::max(1e-12, t.gain_ms_per_frame_dense);
  t.voxel_steps_per_frame = static_cast<double>(dense_steps) / static_cast<double>(poses.size());
  t.ns_per_voxel_step_dense = 1e6 * t.gain_ms_per_frame_dense / std::max(1.0, t.voxel_steps_per_frame);
  t.ns_per_voxel_step_reference =
      1e6 * t.gain_ms_per_frame_reference / std::max(1.0, static_cast<double>(ref_steps) / poses.size());

  // CI: a current covariance and pair estimates as the map produces them.
  const Eigen::Vector3d x(0, 0, 0);
  std::vector<Eigen::Matrix3d> infos = {
      pairInformation(x, {10, 0, 8}, {9, 3, 8}, 1.0, camera.modelFocalPx(), map.sigma_max_sq_m2),
      pairInformation(x, {0, 10, 8}, {-4, 9, 8}, 1.0, camera.modelFocalPx(), map.sigma_max_sq_m2),
      pairInformation(x, {-10, 0, 8}, {-9, -4, 8}, 1.0, camera.modelFocalPx(), map.sigma_max_sq_m2),
      pairInformation(x, {0, -10, 8}, {5, -9, 8}, 1.0, camera.modelFocalPx(), map.sigma_max_sq_m2)};
  const int n_cf = 200000;
  auto t0 = Clock::now();
  for (int k = 0; k < n_cf; ++k) sink += closedFormCiWeight(infos[k & 3], infos[(k + 1) & 3]);
  t.ci_closed_form_ns = 1e6 * msSince(t0) / n_cf;
  const int n_ceres = 2000;
  t0 = Clock::now();
  for (int k = 0; k < n_ceres; ++k) sink += fuseCovarianceIntersectionInfo(infos).trace;
  t.ci_ceres_us = 1e3 * msSince(t0) / n_ceres;
  if (sink == 12345.678) t.gain_speedup += 0;  // keep the loops
  return t;
}

std::vector<std::vector<Eigen::Matrix3d>> syntheticSurfaceFusions(int voxels, int views_per_voxel,
                                                                  std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), range(5.0, 15.0);
  const DepthModel m(1.0, CameraOptions{}.modelFocalPx(), MapOptions{}.sigma_max_sq_m2);
  const Eigen::Vector3d x(0, 0, 0);
  std::vector<std::vector<Eigen::Matrix3d>> fusions;
  for (int voxel = 0; voxel < voxels; ++voxel) {
    Eigen::Matrix3d info = Eigen::Matrix3d::Identity() / m.sigma_max_sq;
    std::vector<Eigen::Vector3d> views;
    for (int k = 0; k < views_per_voxel; ++k) {
      const Eigen::Vector3d dir(u(rng), u(rng), std::abs(u(rng)) + 0.2);
      const Eigen::Vector3d c = x + range(rng) * dir.normalized();
      std::vector<Eigen::Matrix3d> infos{info};
      if (views.empty()) infos.push_back(singleViewInformation(x, c, m));
      for (const auto& ci : views) infos.push_back(pairInformation(x, ci, c, m));
      double eigen[kInformationEigenSize];  // as the grid keeps it (docs/model.md, decision 15)
      informationEigen(fuseCovarianceIntersectionInfo(infos).covariance, eigen);
      info = informationMatrix(eigen);
      fusions.push_back(std::move(infos));
      views.push_back(c);
    }
  }
  return fusions;
}

}  // namespace vantage
