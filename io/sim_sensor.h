#pragma once
// A SensorSource that renders the scene mesh at the requested pose (Embree, io/sim_camera.h).

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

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
  ~SimulatedSensor() override;
  SimulatedSensor(const SimulatedSensor&) = delete;
  SimulatedSensor& operator=(const SimulatedSensor&) = delete;

  bool frameAt(const Pose& pose, double t_s, DepthFrame& out) override;  // always true

  // With render_ahead (setRenderAhead), the expected poses are rendered on a second thread, at
  // most framesAhead() before they are taken, while the caller integrates the frames before them.
  // Frame n is a function of its pose and n alone, so the frames are the same as without: a call
  // at another pose than the next expected one (the flight replanned) drops the rest of the
  // expectation and renders at that pose. Off by default (a run that scores on one thread).
  void expect(std::vector<Pose> poses) override;
  void setRenderAhead(bool on);
  // kFramesAhead, fewer when they would hold more than kAheadBytes (2 at 2 040 px, 1 at 4 096).
  std::size_t framesAhead() const;
  static constexpr std::size_t kFramesAhead = 4;
  static constexpr std::size_t kAheadBytes = std::size_t{32} << 20;

  const DepthRenderer& renderer() const { return renderer_; }
  std::uint64_t framesRendered() const { return frame_count_; }
  std::uint64_t framesTakenAhead() const { return taken_ahead_; }

 private:
  DepthFrame render(const Pose& pose, std::uint64_t n) const;
  void stopAhead();  // drops the expectation; joins the thread

  DepthRenderer renderer_;
  CameraOptions camera_;
  std::uint64_t seed_;
  std::uint64_t frame_count_ = 0;  // frames taken (the next one's n)
  std::uint64_t taken_ahead_ = 0;  // of them, rendered ahead

  bool render_ahead_ = false;
  std::vector<Pose> ahead_poses_;    // the expectation
  std::uint64_t ahead_first_n_ = 0;  // n of ahead_poses_[0]
  std::size_t ahead_next_ = 0;       // the next of them to be taken
  std::thread ahead_thread_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<DepthFrame> ready_;  // ahead_poses_[ahead_next_ ...], rendered
  bool stop_ = false, ahead_done_ = false;
  std::exception_ptr ahead_failure_;
};

// ConfigError for a start (mission.start_m) that lies inside or under a closed structure of the
// scene (DepthRenderer::enclosedByMesh, tested 0.5 m above it): no vertical take-off can leave it.
void checkStartOutsideScene(const DepthRenderer& renderer, const Eigen::Vector3d& start_m);

}  // namespace vantage::io
