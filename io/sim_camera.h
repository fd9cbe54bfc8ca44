#pragma once
// The simulated depth camera: Embree 3 ray casting of a triangle mesh (MODEL.md section 1).
// Both faces of every triangle are hit. Camera model and pose convention: core/camera.h.

#include <cstdint>
#include <memory>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/frame.h"
#include "core/mesh.h"

namespace vantage::io {

class DepthRenderer {
 public:
  // Copies the mesh into an Embree scene; `ground_plane` adds z = 0 as two triangles reaching
  // 10 km beyond the mesh bounds. InputError for an index out of range or a non-finite vertex.
  explicit DepthRenderer(const TriangleMesh& mesh, bool ground_plane = true);
  ~DepthRenderer();
  DepthRenderer(const DepthRenderer&) = delete;
  DepthRenderer& operator=(const DepthRenderer&) = delete;

  // A size_px x size_px frame at `pose` (camera.fov_deg; principal point at the image centre):
  // depth_m = z-depth along the optical axis of the first hit whose Euclidean range is at most
  // camera.max_range_m, else 0. With camera.depth_noise, Gaussian noise of std
  // depth_noise_coeff_per_m * z^2 is added (depths kept > 0), drawn from std::mt19937_64
  // seeded with `noise_seed` in row-major pixel order: the same seed gives the same frame.
  // Thread-safe (const); sets flush-to-zero / denormals-are-zero on the calling thread while
  // it runs. ConfigError for size_px outside [1, 8192].
  DepthFrame render(const Pose& pose, const CameraOptions& camera, int size_px,
                    std::uint64_t noise_seed) const;

  // Euclidean distance from `p` to the closest point of the mesh triangles (the ground plane is
  // not part of it); +infinity for a mesh without triangles.
  double distanceToMesh(const Eigen::Vector3d& p) const;

  // True when every one of 17 rays from `p` (straight up, and 8 azimuths at 0 and 45 degrees of
  // elevation) meets a mesh triangle (ground excluded) at any distance: the point is inside or
  // under a closed structure, with no way out sideways or up.
  bool enclosedByMesh(const Eigen::Vector3d& p) const;
  int numTriangles() const;  // mesh triangles, ground excluded

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vantage::io
