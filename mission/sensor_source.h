#pragma once
// Where the mission loop gets its depth frames: a simulated camera (io/sim_sensor.h) or frames
// recorded to files (io/recorded_sensor.h). One virtual call per frame.

#include "core/camera.h"
#include "core/frame.h"

namespace vantage::mission {

class SensorSource {
 public:
  virtual ~SensorSource() = default;
  // Fills `out` with the frame taken at `pose` at mission time `t_s`. A simulated source renders
  // at the pose; a recorded source returns its next file frame (with its own pose) and returns
  // false when none is left. Throws vantage::Error subclasses on unreadable input.
  virtual bool frameAt(const Pose& pose, double t_s, DepthFrame& out) = 0;
};

}  // namespace vantage::mission
