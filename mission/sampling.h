#pragma once
// Camera poses along a flight path at the frame rate (MODEL.md sections 1 and 6).

#include <vector>

#include <Eigen/Core>

#include "core/camera.h"
#include "geometry/path.h"
#include "mission/mission_options.h"

namespace vantage::mission {

struct TimedPose {
  double t_s = 0.0;
  Pose pose;
  double arc_m = 0.0;  // samplePath: the distance along the sampled path from its start
};

// Poses every 1/rate_hz seconds from t0_s, flying the polyline leg by leg at a constant speed
// each, a leg taking speeds.legTimeS (docs/model.md 26; with MODEL's speeds, sample k is at arc
// length k * cruise speed / rate). The last pose is always the path's end (at t0 + the path's
// flight time), even when that is closer than one frame to the previous sample. Yaw towards the
// vertical axis through `axis_xy` (paper 3.2), pitch fixed (below horizontal positive), roll 0.
// An empty path gives no pose, a single point one pose at t0. ConfigError for a cruise speed or
// rate <= 0 or not finite.
std::vector<TimedPose> samplePath(const geometry::Path& path, const MissionOptions& speeds, double rate_hz,
                                  double t0_s, const Eigen::Vector2d& axis_xy, double pitch_rad);

}  // namespace vantage::mission
