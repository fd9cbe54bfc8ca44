#include "io/sim_sensor.h"

#include <algorithm>
#include <system_error>
#include <utility>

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

SimulatedSensor::~SimulatedSensor() { stopAhead(); }

DepthFrame SimulatedSensor::render(const Pose& pose, std::uint64_t n) const {
  return renderer_.render(pose, camera_, camera_.render_image_size_px, splitmix64(seed_ + n));
}

std::size_t SimulatedSensor::framesAhead() const {
  const auto px = static_cast<std::size_t>(camera_.render_image_size_px);
  return std::max<std::size_t>(1, std::min(kFramesAhead, kAheadBytes / (px * px * sizeof(float))));
}

void SimulatedSensor::setRenderAhead(bool on) {
  if (!on) stopAhead();
  render_ahead_ = on;
}

void SimulatedSensor::stopAhead() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  if (ahead_thread_.joinable()) ahead_thread_.join();
  ahead_poses_.clear();
  ready_.clear();
  ahead_next_ = 0;
  stop_ = ahead_done_ = false;
  ahead_failure_ = nullptr;
}

void SimulatedSensor::expect(std::vector<Pose> poses) {
  stopAhead();
  if (!render_ahead_ || poses.empty()) return;
  ahead_poses_ = std::move(poses);
  ahead_first_n_ = frame_count_;
  try {
    ahead_thread_ = std::thread([this, limit = framesAhead()] {
      try {
        for (std::size_t k = 0; k < ahead_poses_.size(); ++k) {
          {
            std::unique_lock<std::mutex> lock(mutex_);
            changed_.wait(lock, [&] { return stop_ || ready_.size() < limit; });
            if (stop_) return;
          }
          DepthFrame f = render(ahead_poses_[k], ahead_first_n_ + k);
          {
            const std::lock_guard<std::mutex> lock(mutex_);
            ready_.push_back(std::move(f));
          }
          changed_.notify_all();
        }
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex_);
        ahead_failure_ = std::current_exception();
      }
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        ahead_done_ = true;
      }
      changed_.notify_all();
    });
  } catch (const std::system_error&) {  // no thread to be had: each frame rendered when taken
    ahead_poses_.clear();
  }
}

bool SimulatedSensor::frameAt(const Pose& pose, double /*t_s*/, DepthFrame& out) {
  const bool expected = ahead_next_ < ahead_poses_.size() &&
                        frame_count_ == ahead_first_n_ + ahead_next_ &&
                        pose.position_m == ahead_poses_[ahead_next_].position_m &&
                        pose.yaw_rad == ahead_poses_[ahead_next_].yaw_rad &&
                        pose.pitch_rad == ahead_poses_[ahead_next_].pitch_rad;
  if (expected) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return !ready_.empty() || ahead_done_; });
    if (!ready_.empty()) {
      out = std::move(ready_.front());
      ready_.pop_front();
      lock.unlock();
      changed_.notify_all();
      ++ahead_next_;
      ++frame_count_;
      ++taken_ahead_;
      return true;
    }
    const std::exception_ptr failure = ahead_failure_;
    lock.unlock();
    stopAhead();
    if (failure) std::rethrow_exception(failure);
  } else if (!ahead_poses_.empty()) {
    stopAhead();  // the flight changed its plan: the frames rendered ahead are not taken
  }
  out = render(pose, frame_count_);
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
