#pragma once
// The flight envelope: an alpha wrap around the non-free voxels (MODEL.md section 7, paper 3.2).

#include <vector>

#include <Eigen/Core>

#include "core/voxel_grid.h"
#include "geometry/geometry_options.h"

namespace vantage::geometry {

struct Hull {
  std::vector<Eigen::Vector3d> vertices;     // world, metres
  std::vector<Eigen::Vector3i> triangles;    // indices into vertices, outward orientation
  std::vector<Eigen::Vector3d> input_points;  // the wrapped points (boundary voxel centres)

  double areaM2() const;
};

// Centres of the boundary non-free voxels: unknown or occupied voxels with at least one free
// 6-neighbour or on the grid's outer face (space outside the grid counts as free). The unknown
// interior is left out: it cannot change the wrap, which never enters a closed shell of points
// spaced one voxel apart.
std::vector<Eigen::Vector3d> boundaryNonFreeCentres(const VoxelGrid& grid);

// CGAL::alpha_wrap_3 of boundaryNonFreeCentres(grid), offset and alpha from `options`: a closed,
// 2-manifold triangle mesh about offset_m from the points; then, unless
// options.refine_tolerance_m is 0, faces bridging concave creases are split and pulled back onto
// the offset surface (see HullOptions; the refined mesh may fold slightly at triple creases). Before any data (all unknown) it wraps
// the whole box. ConfigError for bad options; InputError when the map has no non-free voxel;
// PlanningError if the wrap comes out empty.
Hull buildHull(const VoxelGrid& grid, const HullOptions& options);

// buildHull with a memory of the last hull: when the boundary points and the options are those
// of the last call, the last hull is returned without a wrap. alpha_wrap_3 and the refinement
// are deterministic functions of the points (in order) and the options, so the result is the
// hull buildHull would build. Points change whenever a voxel of the boundary changes between
// free and non-free; a flight that changes no voxel's state (a short hop that sees nothing new)
// leaves them as they were. Not thread-safe: one caller at a time.
class HullCache {
 public:
  const Hull& build(const VoxelGrid& grid, const HullOptions& options);
  // Whether the last build() returned the kept hull (no wrap).
  bool lastReused() const { return reused_; }

 private:
  bool valid_ = false, reused_ = false;
  HullOptions options_;
  Hull hull_;
};

// True when two non-adjacent triangles of the hull intersect (CGAL), for tests and diagnostics.
bool hullSelfIntersects(const Hull& hull);

}  // namespace vantage::geometry
