#pragma once
// Integration of sensor frames into the dense map (MODEL.md sections 2-4).
//
// Occupancy follows octomap::OccupancyOcTreeBase::insertPointCloud(..., discretize = true): end
// points are discretised to voxel centres, every voxel on a ray from the sensor origin to a
// centre is free, the end voxel is occupied (occupied wins), each voxel is updated once per frame
// with OctoMap's log-odds sensor model and clamping, and returns beyond the frame's max range
// clear free space up to it. One exception, the surface rule (MapOptions::protect_surface,
// docs/model.md 19): a ray is not a miss for an occupied voxel holding a surface estimate unless
// it passes within s/4 of the voxel's centre (and, at the upper clamp, of its surface point: the
// mean of the last hits in it; docs/model.md 29) and ends more than
// MapOptions::protectDistanceM() from it, and a confirmed voxel (it reached the upper clamp and
// has not been free since) takes at most one miss per voxel size of camera motion
// (MapOptions::spaced_misses, docs/model.md 30); with protect_surface = false the map equals
// OctoMap's voxel for voxel. Then every voxel hit in this frame that is occupied gets one pair
// estimate (Eq. 6-12, MODEL 4) per stored view (a single-view covariance when it has none), the
// current covariance and the estimates are fused by covariance intersection (closed-form seed,
// Ceres refinement), and the view centre is stored when at least s from the stored ones (K max).
// Last, for a depth frame, the no-return evidence (docs/model.md, decision 27): the frame's
// no-return pixels, sampled every floor(f s / max range) pixels on each axis (adjacent rays are
// then at most a voxel apart at the frame's range), are walked from the camera up to that range
// or the first occupied voxel, and each unknown voxel met counts the frame once
// (VoxelGrid::noReturnFrames). Occupancy is not changed by it. A point cloud carries no
// no-returns (they are dropped as non-finite points), so it adds none.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/depth_uncertainty.h"
#include "core/frame.h"
#include "core/voxel_grid.h"

namespace vantage {

struct IntegrationStats {
  std::int64_t endpoints = 0;          // distinct discretised end points
  std::int64_t free_updates = 0;       // voxels updated as free
  std::int64_t occupied_updates = 0;   // voxels updated as occupied
  std::int64_t surface_updates = 0;    // covariance fusions
  std::int64_t ci_refined = 0;         // fusions improved by the Ceres refinement
  std::int64_t views_stored = 0;
  std::int64_t protected_misses = 0;   // misses not applied by the surface rule (per ray)
  std::int64_t spaced_misses = 0;      // misses not applied by the spacing rule (per voxel)
  std::int64_t no_return_rays = 0;     // sampled no-return pixels (depth frames)
  std::int64_t no_return_voxels = 0;   // unknown voxels that counted this frame's no-return
};

class MapUpdater {
 public:
  // ConfigError when the options break their rules.
  MapUpdater(const MapOptions& map, const CameraOptions& camera);

  // InputError on a bad frame (sizes, non-finite intrinsics or pose, max range <= 0). Pixels with
  // depth <= 0 or not finite are "no return" and change nothing.
  void integrate(VoxelGrid& grid, const DepthFrame& frame);
  // Points in the world frame; non-finite points are skipped. InputError on a bad origin/range.
  void integrate(VoxelGrid& grid, const PointCloudFrame& cloud);

  const IntegrationStats& lastStats() const { return stats_; }

 private:
  void integratePoints(VoxelGrid& grid, const Eigen::Vector3d& origin_m, double max_range_m);
  void updateSurface(VoxelGrid& grid, std::int64_t i, const Eigen::Vector3d& c_k);
  void countNoReturns(VoxelGrid& grid, const DepthFrame& frame);

  MapOptions map_;
  CameraOptions camera_;
  double focal_px_;
  DepthModel depth_model_;  // Eq. 6-12's constants of this camera, once (not per pair)
  float hit_log_odds_, miss_log_odds_, clamp_min_, clamp_max_;

  // Scratch, reused across frames (sized to the grid on first use).
  std::uint32_t frame_stamp_ = 0;
  std::vector<std::uint32_t> endpoint_stamp_, free_stamp_, occupied_stamp_;
  std::vector<Eigen::Vector3f> points_;        // world points of the current frame
  std::vector<Eigen::Vector3i> endpoint_keys_;  // distinct end-point world keys
  std::vector<Eigen::Vector3f> endpoint_sum_;   // in the grid: the sum of the key's points (world)
  std::vector<std::int32_t> endpoint_count_;    // and their number
  std::vector<std::int32_t> endpoint_pos_;      // voxel -> its position in endpoint_keys_
  std::vector<std::uint64_t> outside_keys_;  // packed end-point keys outside the grid
  std::vector<std::uint64_t> outside_set_;   // their hash set (kNoKey: empty)
  static constexpr std::uint64_t kNoKey = ~std::uint64_t{0};  // no packed key (63 bits)
  std::vector<std::int64_t> free_list_, occupied_list_;
  std::vector<Eigen::Matrix3d> infos_;
  IntegrationStats stats_;
};

}  // namespace vantage
