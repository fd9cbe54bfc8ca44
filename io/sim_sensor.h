#pragma once
// A SensorSource that renders the scene mesh at the requested pose (Embree, io/sim_camera.h).

#include <cstdint>

#include "core/camera.h"
#include "core/mesh.h"
#include "io/sim_camera.h"
#include "mission/sensor_source.h"

namespace vantage::io {

class SimulatedSensor : public mission::SensorSource {
 public:
  // Renders camera.render_image_size_px square frames. Frame n (0, 1, ...) uses noise seed
  // splitmix64(seed + n), so a run with the same seed gets the same noisy frames.
  SimulatedSensor(const TriangleMesh& mesh, const CameraOptions& camera, std::uint64_t seed,
                  bool ground_plane = true);

  bool frameAt(const Pose& pose, double t_s, DepthFrame& out) override;  // always true

  const DepthRenderer& renderer() const { return renderer_; }
  std::uint64_t framesRendered() const { return frame_count_; }

 private:
  DepthRenderer renderer_;
  CameraOptions camera_;
  std::uint64_t seed_;
  std::uint64_t frame_count_ = 0;
};

// ConfigError for a start (mission.start_m) that lies inside or under a closed structure of the
// scene (DepthRenderer::enclosedByMesh, tested 0.5 m above it): no vertical take-off can leave it.
void checkStartOutsideScene(const DepthRenderer& renderer, const Eigen::Vector3d& start_m);

}  // namespace vantage::io
