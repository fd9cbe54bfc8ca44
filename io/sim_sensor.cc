#include "io/sim_sensor.h"

#include "core/check.h"
#include "core/error.h"

namespace vantage::io {
namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

SimulatedSensor::SimulatedSensor(const TriangleMesh& mesh, const CameraOptions& camera,
                                 std::uint64_t seed, bool ground_plane)
    : renderer_(mesh, ground_plane), camera_(camera), seed_(seed) {
  camera_.validate();
}

bool SimulatedSensor::frameAt(const Pose& pose, double /*t_s*/, DepthFrame& out) {
  out = renderer_.render(pose, camera_, camera_.render_image_size_px, splitmix64(seed_ + frame_count_));
  ++frame_count_;
  return true;
}

void checkStartOutsideScene(const DepthRenderer& renderer, const Eigen::Vector3d& start_m) {
  if (renderer.enclosedByMesh(start_m + Eigen::Vector3d(0, 0, 0.5)))
    throw ConfigError("mission.start_m",
                      "mission.start_m = " + formatValue(start_m) +
                          ": the start lies inside (or under) a closed structure of the scene: every "
                          "ray from it upwards and sideways meets the mesh; put the start outside");
}

}  // namespace vantage::io
