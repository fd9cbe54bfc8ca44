#pragma once
// Camera poses along a flight path at the frame rate (MODEL.md sections 1 and 6).

#include <vector>

#include <Eigen/Core>

#include "core/camera.h"
#include "geometry/path.h"

namespace vantage::mission {

struct TimedPose {
  double t_s = 0.0;
  Pose pose;
};

// Poses every 1/rate_hz seconds from t0_s, flying the polyline at speed_mps: sample k is at arc
// length k * speed / rate. The last pose is always the path's end (at t0 + length / speed), even
// when that is closer than one frame to the previous sample. Yaw towards the vertical axis
// through `axis_xy` (paper 3.2), pitch fixed (below horizontal positive), roll 0. An empty path
// gives no pose, a single point one pose at t0. ConfigError for speed or rate <= 0 or not finite.
std::vector<TimedPose> samplePath(const geometry::Path& path, double speed_mps, double rate_hz, double t0_s,
                                  const Eigen::Vector2d& axis_xy, double pitch_rad);

}  // namespace vantage::mission
