#pragma once
// The mission clock (MODEL 6): time is distance flown at cruise speed (climb and descent too)
// plus a hover per viewpoint.

#include <Eigen/Core>

#include "geometry/path.h"
#include "mission/mission_options.h"

namespace vantage::mission {

// Seconds to fly `path` at cruise speed.
inline double flightTimeS(const geometry::Path& path, const MissionOptions& o) {
  return path.lengthM() / o.cruise_speed_mps;
}

// Seconds to fly the planned return path (ending above the start) and descend to the ground.
inline double returnTimeS(const geometry::Path& return_path, const MissionOptions& o) {
  const double descent_m = return_path.points_m.empty()
                               ? 0.0
                               : std::max(0.0, return_path.points_m.back().z() - o.start_m.z());
  return (return_path.lengthM() + descent_m) / o.cruise_speed_mps;
}

}  // namespace vantage::mission
