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

// Which voxels a gain's walk passes without a call to the gain's logic (docs/model.md 28): those
// whose visit could change nothing but the fact that the ray passed a voxel.
enum class PassRule : std::uint8_t {
  None,               // every voxel is visited (the entropy baselines read every occupancy)
  FreeState,          // free, or unknown and expected empty (the paper's gain, docs/model.md 27)
  BelowOccupiedBand,  // occupancy <= 0.8 (proximity count, up to the first occupied voxel)
  FreeBand,           // occupancy < 0.2 (Vasquez-Gomez, up to the voxel that classes the ray)
};

// Per-thread scratch of the gain engine: a visited bit per voxel so that a voxel counts once per
// frame (n / 8 bytes, small enough to stay in the first-level caches where a stamp per voxel would
// not). Sized on first use; no allocation per call afterwards.
struct GainScratch {
  std::vector<std::uint64_t> visited;
  // Up to 256 of a frame's rays that reach the box, set up before they are walked (denseFrameGain).
  struct RayStart {
    float dir[3];
    double inv[3];
    double t_from;
  };
  std::vector<RayStart> ray_starts;
  std::int64_t voxel_steps = 0;  // voxels fed to the gain logic since construction (statistics)
  // Starts a frame over n voxels: clears the visited bits.
  void beginFrame(std::int64_t n);
  // The free-space fields of `grid`, one per octant of ray directions (8 x n bytes; octant o =
  // (sx < 0) + 2 (sy < 0) + 4 (sz < 0)): for each voxel v, 0 if it is not passable, otherwise the
  // largest E <= 255 such that the cube of E^3 voxels v + (i sx, j sy, k sz), 0 <= i, j, k < E, is
  // passable (voxels outside the grid count as passable). Passable by `rule`: FreeState with
  // no_return_frames (0: off; > 0: unknown voxels with at least that many no-return frames
  // count), the band rules with unknown voxels at occupancy `unknown_occupancy` (MODEL 9). Cached:
  // recomputed when the grid object, its states, occupancies or counts, or the rule changed. The
  // gains use them to skip the space they pass through without a value (same value, fewer steps).
  const std::uint8_t* octantDistance(const VoxelGrid& grid, PassRule rule, int no_return_frames,
                                     double unknown_occupancy);
  const std::uint8_t* octantDistance(const VoxelGrid& grid, int no_return_frames = 0) {
    return octantDistance(grid, PassRule::FreeState, no_return_frames, 0.5);
  }
  // Shares the fields `other` holds (read only: a recomputation makes fields of its own).
  void shareOctantFields(const GainScratch& other) {
    octant_distance = other.octant_distance;
    octant_key = other.octant_key;
  }
  using OctantFields = std::vector<std::uint8_t, LargeBufferAllocator<std::uint8_t>>;
  std::shared_ptr<OctantFields> octant_distance;
  struct OctantKey {
    std::uint64_t grid = 0, revision = 0;
    PassRule rule = PassRule::None;
    int no_return_frames = 0;
    double unknown_occupancy = 0.0;
    bool operator==(const OctantKey& o) const {
      return grid == o.grid && revision == o.revision && rule == o.rule && no_return_frames == o.no_return_frames &&
             unknown_occupancy == o.unknown_occupancy;
    }
  } octant_key;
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
  // Computes in `scratch` what the model derives from the whole grid (its free-space fields,
  // unless its rule is PassRule::None), so that it can be shared with other threads' scratch before scoring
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
