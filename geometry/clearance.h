#pragma once
// Distance from a point to the occupied and unknown voxels of a map (MODEL.md section 7).
//
// Distances are measured to the voxel's CUBE, not its centre, so a clearance also holds against
// the surface anywhere inside the voxel. Space outside the grid is free.
//
// Method: an exact Euclidean distance transform (Felzenszwalb-Huttenlocher, separable) on the
// lattice of half-voxel points (voxel corners, edge midpoints, face centres and centres; 2n+1 per
// axis, plus 2 m of free padding around the grid). The nearest point of a union of closed cubes to a lattice point is itself a lattice point
// (per-axis clamping of a lattice coordinate onto a cube's lattice interval), so the transform is
// exact there. Between lattice points distanceM() returns the best 1-Lipschitz lower bound from
// the 8 surrounding lattice points, which is never above the true distance (at most
// sqrt(3)/2 voxel below it, typically far less). Beyond the padding it returns
// sqrt(D(q)^2 + |p - q|^2), q the nearest lattice point, again a lower bound.
// Hence a query that passes is safe; one that fails may be pessimistic.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/large_buffer.h"
#include "core/voxel_grid.h"

namespace vantage::geometry {

class ClearanceField {
 public:
  // Builds the field from the grid's current states (unknown and occupied are obstacles).
  explicit ClearanceField(const VoxelGrid& grid);

  // Lower bound (m) on the distance from p (world) to the nearest non-free voxel cube; exact at
  // half-voxel lattice points; 0 inside a non-free cube; +infinity when the map has no non-free
  // voxel.
  double distanceM(const Eigen::Vector3d& p) const;

  // True when every point of the segment a-b is at least clearance_m from every non-free cube.
  // Sphere tracing on distanceM() with steps of at most step_m (> 0): every step stays inside a
  // ball known to be clear, so the answer is rigorous; a segment that grazes the clearance within
  // 1 mm counts as blocked.
  bool segmentClear(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double clearance_m,
                    double step_m) const;

  bool hasObstacles() const { return has_obstacles_; }
  double voxelSize() const { return voxel_size_m_; }

 private:
  double latticeLowerBound(const Eigen::Vector3d& u) const;  // u in lattice units, inside

  Eigen::Vector3d origin_;
  double voxel_size_m_ = 0.0;
  double h_ = 0.0;  // lattice spacing = voxel_size / 2
  int lx_ = 0, ly_ = 0, lz_ = 0;
  bool has_obstacles_ = false;
  std::vector<float, LargeBufferAllocator<float>> dist_;  // metres at each lattice point, x fastest
};

}  // namespace vantage::geometry
