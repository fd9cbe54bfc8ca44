#pragma once
// The ground-truth surface a camera of the flight envelope can see: the honest denominator of
// surface coverage in simulation. io::groundTruthSurfaceVoxels counts every voxel the mesh passes
// through, including interiors, undersides and faces on the ground that no pose can see.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/box.h"
#include "core/mesh.h"
#include "core/voxel_grid.h"
#include "mission/config.h"

namespace vantage::io {

// The scene's ground-truth occupancy as a fully observed map over `box`: the voxels the mesh
// passes through (groundTruthSurfaceVoxels) and the ground layer occupied, every other voxel free.
// InputError for a box the grid cannot hold (VoxelGrid).
VoxelGrid groundTruthMap(const TriangleMesh& mesh, const Box& box, const MapOptions& map_options,
                         GridAlignment alignment = GridAlignment::FromOptions);

struct VisibleSurfaceOptions {
  double spacing_m = 1.0;  // mean spacing of the viewpoint samples on the usable hull shell
  int size_px = 0;         // square frame size; 0 = a voxel at max range spans >= 2 pixels
  int threads = 0;         // rendering threads; 0 = all cores
  // Flight area polygon (local ENU metres, as Explorer::setGeofence); empty = none, as `simulate`.
  std::vector<Eigen::Vector2d> geofence_m;
  std::uint64_t seed = 0;  // viewpoint sampling (std::mt19937_64): same seed, same result

  // ConfigError naming the field (visible_surface.spacing_m, ...).
  void validate() const;
};

struct VisibleSurface {
  std::vector<std::int64_t> voxels;  // sorted unique subset of the truth voxels seen from some pose
  std::vector<std::int64_t> truth;   // the truth set (groundTruthSurfaceVoxels), sorted unique
  std::int64_t truth_voxels = 0;     // its size
  int viewpoints = 0;                // poses rendered
  int size_px = 0;                   // frame size used
  double hull_area_m2 = 0;           // the whole hull, usable or not
};

// Frame size for which a voxel of `voxel_size_m` at camera.max_range_m spans at least 2 pixels at
// the image centre (where pixels subtend the widest angle): 4 R tan(FOV/2) / s, within [1, 8192].
int visibleSurfaceSizePx(const CameraOptions& camera, double voxel_size_m);

// The ground-truth surface voxels of `grid` (its box and map options; normally the mission's
// truth grid) that config.camera, depth noise off, sees from at least one pose of the flight
// envelope. Poses: points uniform by area on the hull config.hull builds around the fully observed
// scene (groundTruthMap), hull area / spacing_m^2 draws, kept inside the altitude band
// (config.mission), the geofence and config.candidates.clearance_m from the true map (rejected
// draws are not redrawn, so spacing_m holds on the kept part), oriented like the planner's
// candidates (yaw towards the box centroid's vertical axis, mount pitch). A voxel is seen when a
// rendered pixel's end point lies in it and its centre is within max range of the camera (the
// map update's rule for marking an end point occupied). The ground plane occludes.
// Deterministic for options.seed whatever the thread count. ConfigError for bad options;
// InputError from the hull when the map holds no occupied voxel.
VisibleSurface visibleSurfaceVoxels(const TriangleMesh& mesh, const VoxelGrid& grid,
                                    const mission::Config& config, const VisibleSurfaceOptions& options = {});

}  // namespace vantage::io
