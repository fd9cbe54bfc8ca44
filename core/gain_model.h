#pragma once
// Information gain of predicted views (MODEL.md sections 5 and 9): the paper's expected
// uncertainty reduction and the baselines of Isler et al., behind one interface chosen by name.
// Rays: an R x R grid over the full field of view of a Pose (camera.h convention), walked with
// Amanatides-Woo on the dense grid inside the box up to the sensor range. Gains in nats (the
// paper's) or in the baselines' own units.

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/gain_options.h"
#include "core/large_buffer.h"
#include "core/voxel_grid.h"

namespace vantage {

// Per-thread scratch of the gain engine: a visited bit per voxel so that a voxel counts once per
// frame (n / 8 bytes, small enough to stay in the first-level caches where a stamp per voxel would
// not). Sized on first use; no allocation per call afterwards.
struct GainScratch {
  std::vector<std::uint64_t> visited;
  std::int64_t voxel_steps = 0;  // voxels fed to the gain logic since construction (statistics)
  // Starts a frame over n voxels: clears the visited bits.
  void beginFrame(std::int64_t n);
  // The free-space fields of `grid`, one per octant of ray directions (8 x n bytes; octant o =
  // (sx < 0) + 2 (sy < 0) + 4 (sz < 0)): for each voxel v, 0 if it is not passable, otherwise the
  // largest E <= 255 such that the cube of E^3 voxels v + (i sx, j sy, k sz), 0 <= i, j, k < E, is
  // passable (voxels outside the grid count as passable). Passable: free, or, when
  // no_return_frames > 0, unknown with at least that many no-return frames (expected empty,
  // docs/model.md 27). Recomputed when the grid object, its states or counts, or the threshold
  // changed. The paper's gain uses them to skip the space it passes through without a gain (same
  // value, fewer steps).
  const std::uint8_t* octantDistance(const VoxelGrid& grid, int no_return_frames = 0);
  // Shares the fields `other` holds (read only: a recomputation makes fields of its own).
  void shareOctantFields(const GainScratch& other) {
    octant_distance = other.octant_distance;
    octant_distance_grid = other.octant_distance_grid;
    octant_distance_revision = other.octant_distance_revision;
    octant_distance_no_return = other.octant_distance_no_return;
  }
  using OctantFields = std::vector<std::uint8_t, LargeBufferAllocator<std::uint8_t>>;
  std::shared_ptr<OctantFields> octant_distance;
  std::uint64_t octant_distance_grid = 0, octant_distance_revision = 0;
  int octant_distance_no_return = 0;
};

class GainModel {
 public:
  virtual ~GainModel() = default;
  virtual const char* name() const = 0;
  // Sum of frame gains of `views` against `grid` (MODEL 5 / 9), one virtual call per candidate.
  virtual double expectedGain(const VoxelGrid& grid, const std::vector<Pose>& views,
                              GainScratch& scratch) const = 0;
  // expectedGain over the screen's rays (GainOptions::evaluation): every screen_ray_stride-th row
  // and column of the R x R grid, from row and column stride / 2 (stride 1: every ray).
  virtual double screenGain(const VoxelGrid& grid, const std::vector<Pose>& views, GainScratch& scratch) const = 0;
  // Gain of one frame.
  virtual double frameGain(const VoxelGrid& grid, const Pose& view, GainScratch& scratch) const = 0;
  // Computes in `scratch` what the model derives from the whole grid (the paper's gain: its
  // free-space fields), so that it can be shared with other threads' scratch before scoring
  // (GainScratch::shareOctantFields). Optional: the gains compute it on first use.
  virtual void prepare(const VoxelGrid& grid, GainScratch& scratch) const = 0;
  // true for the baselines: utility = gain normalised over the candidates, no cost (MODEL 9).
  virtual bool isBaseline() const = 0;
};

// ConfigError when an option breaks its rule; an unknown model name lists the valid names.
std::unique_ptr<GainModel> makeGainModel(const GainOptions& gain, const CameraOptions& camera,
                                         const MapOptions& map);

// The expected-uncertainty gain (nats) of a frame each of whose R x R rays meets one unknown
// voxel at `range_m` and ends there: R^2 ln(sigma_max^2 / sigma_lat^2), sigma_lat = range_m
// sigma_img / f (MODEL 5). The unit of GainOptions::worth_fraction.
double newSurfaceFrameGain(const GainOptions& gain, const CameraOptions& camera, const MapOptions& map,
                           double range_m);

// Unit ray directions in the camera frame (optical: z forward, x right, y down), row-major over
// an R x R image with the camera's field of view (pixel centres).
std::vector<Eigen::Vector3d> gainRayDirections(int rays_per_axis, double fov_deg);

}  // namespace vantage
