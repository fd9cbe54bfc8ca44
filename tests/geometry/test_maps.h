#pragma once
// Map fixtures and brute-force references for the geometry tests.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/voxel_grid.h"

namespace vantage::geometry::testing {

inline void setOccupied(VoxelGrid& g, std::int64_t i) {
  g.setLogOdds(i, g.occupiedThresholdLogOdds() + 1.0f);
}
inline void setFree(VoxelGrid& g, std::int64_t i) {
  g.setLogOdds(i, g.occupiedThresholdLogOdds() - 1.0f);
}

inline Box makeBox(double x0, double y0, double z0, double x1, double y1, double z1) {
  Box b;
  b.min_m = {x0, y0, z0};
  b.max_m = {x1, y1, z1};
  return b;
}

// Sets every voxel by its centre: 0 unknown, 1 free, 2 occupied.
template <class F>
VoxelGrid makeMap(const Box& box, F state_of, double voxel_m = 0.5) {
  MapOptions options;
  options.voxel_size_m = voxel_m;
  VoxelGrid g(box, options);
  for (std::int64_t i = 0; i < g.size(); ++i) {
    const int s = state_of(g.center(i));
    if (s == 1) setFree(g, i);
    if (s == 2) setOccupied(g, i);
  }
  return g;
}

inline bool inBox(const Eigen::Vector3d& p, double x0, double y0, double z0, double x1, double y1,
                  double z1) {
  return p.x() > x0 && p.x() < x1 && p.y() > y0 && p.y() < y1 && p.z() > z0 && p.z() < z1;
}

// A fully observed box building [-4,4]x[-3,3]x[0,8] in box [-10,10]^2 x [0,12]: walls and roof
// occupied (one voxel thick), interior unknown, ground layer occupied, the rest free. With
// `half_explored`, the quadrant x > 2, y > 1 below 6 m stays unknown as well.
inline VoxelGrid boxBuildingMap(bool half_explored) {
  return makeMap(makeBox(-10, -10, 0, 10, 10, 12), [&](const Eigen::Vector3d& c) {
    if (c.z() < 0.5) return 2;
    if (inBox(c, -4, -3, 0, 4, 3, 8)) return inBox(c, -3.5, -2.5, 0, 3.5, 2.5, 7.5) ? 0 : 2;
    if (half_explored && inBox(c, 2, 1, 0, 10, 10, 6)) return 0;
    return 1;
  });
}

// An L-shaped building: [-8,8]x[-8,0] union [-8,0]x[0,8], 9 m high, in box [-14,14]^2 x [0,12];
// concave corner at (0, 0). Solid occupied, ground occupied, the rest free.
inline VoxelGrid lBuildingMap() {
  return makeMap(makeBox(-14, -14, 0, 14, 14, 12), [&](const Eigen::Vector3d& c) {
    if (c.z() < 0.5) return 2;
    if (inBox(c, -8, -8, 0, 8, 0, 9) || inBox(c, -8, 0, 0, 0, 8, 9)) return 2;
    return 1;
  });
}

// Exact distance from p to the nearest non-free voxel cube (brute force); +inf when none.
// Only cubes with a free (or outside) 6-neighbour are kept: the nearest point of the union from
// outside lies on its boundary, and among the voxels around that point a face-adjacent walk from
// a non-free to a free one crosses such a cube.
class BruteDistance {
 public:
  explicit BruteDistance(const VoxelGrid& g) : half_(0.5 * g.voxelSize()) {
    auto free_at = [&](Eigen::Vector3i k) {
      return !g.inside(k) || g.state(g.index(k.x(), k.y(), k.z())) == VoxelState::Free;
    };
    for (std::int64_t i = 0; i < g.size(); ++i) {
      if (g.state(i) == VoxelState::Free) continue;
      const Eigen::Vector3i k = g.key(i);
      bool boundary = false;
      for (int a = 0; a < 3; ++a)
        for (int s : {-1, 1}) {
          Eigen::Vector3i n = k;
          n[a] += s;
          boundary |= free_at(n);
        }
      if (boundary) centres_.push_back(g.center(i));
    }
  }
  double operator()(const Eigen::Vector3d& p) const {
    double best = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& c : centres_) {
      const Eigen::Vector3d d = ((p - c).cwiseAbs().array() - half_).max(0.0).matrix();
      best = std::min(best, d.squaredNorm());
    }
    return std::sqrt(best);
  }

 private:
  double half_;
  std::vector<Eigen::Vector3d> centres_;
};

// Distance from p to a point set (brute force).
inline double nearestPointM(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& q : points) best = std::min(best, (p - q).squaredNorm());
  return std::sqrt(best);
}

}  // namespace vantage::geometry::testing
