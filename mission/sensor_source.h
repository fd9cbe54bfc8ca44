#pragma once
// Where the mission loop gets its depth frames: a simulated camera (io/sim_sensor.h) or frames
// recorded to files (io/recorded_sensor.h). One virtual call per frame.

#include <vector>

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
  // A hint: the next calls of frameAt will be at these poses, in this order, unless the flight
  // changes its plan. A source may prepare them (SimulatedSensor renders them ahead on a second
  // thread); frameAt returns the same frames with or without the hint, at whatever poses it is
  // then called.
  virtual void expect(std::vector<Pose> poses) { (void)poses; }
};

}  // namespace vantage::mission
