#pragma once
// Reference frame gain that walks the OctoMap tree itself, the way the peer code the paper
// compared with does: computeRayKeys per ray, OcTree::search per voxel, a KeySet for "once per
// frame", surface data in a hash map keyed by OcTreeKey. The yardstick of the benchmark and a
// cross-check of the dense engine (gain_model.h): same rays, same voxels, same value.
// Needs a map whose box min corner is a multiple of the voxel size (InputError otherwise).

#include <array>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>
#include <octomap/OcTree.h>

#include "core/camera.h"
#include "core/depth_uncertainty.h"
#include "core/gain_options.h"
#include "core/rank_one_ci.h"
#include "core/voxel_grid.h"

namespace vantage {

struct ReferenceSideData {
  struct Surface {
    std::array<double, kInformationEigenSize> information{};  // VoxelGrid::surfaceInformationArray's
    std::vector<Eigen::Vector3f> views;
  };
  std::unordered_map<octomap::OcTreeKey, Surface, octomap::OcTreeKey::KeyHash> surfaces;
  // VoxelGrid::noReturnFrames of the voxels where it is not 0.
  std::unordered_map<octomap::OcTreeKey, int, octomap::OcTreeKey::KeyHash> no_return_frames;
  Eigen::Vector3i key_min = Eigen::Vector3i::Zero();  // world keys floor(c / s) of the box, inclusive
  Eigen::Vector3i key_max = Eigen::Vector3i::Zero();
  double sigma_max_sq_m2 = 1e7;
  float occupied_threshold_log_odds = 0.0f;
};

// Side data of `grid` (surface voxels and no-return counts by OcTreeKey, box extent). InputError for an unaligned box.
ReferenceSideData makeReferenceSideData(const VoxelGrid& grid);

class ReferenceGain {
 public:
  // ConfigError on bad options (an unknown model lists the valid names).
  ReferenceGain(const GainOptions& gain, const CameraOptions& camera, const MapOptions& map);
  double frameGain(const octomap::OcTree& tree, const ReferenceSideData& side, const Pose& view) const;
  std::int64_t voxelSteps() const { return voxel_steps_; }

 private:
  GainOptions gain_;
  CameraOptions camera_;
  MapOptions map_;
  DepthModel depth_;  // the camera constants, computed once
  std::vector<Eigen::Vector3d> rays_;
  mutable std::int64_t voxel_steps_ = 0;
};

// One-shot form of ReferenceGain::frameGain.
double referenceFrameGain(const octomap::OcTree& tree, const ReferenceSideData& side,
                          const GainOptions& gain, const CameraOptions& camera, const MapOptions& map,
                          const Pose& view);

}  // namespace vantage
