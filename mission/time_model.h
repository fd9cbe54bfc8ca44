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

}  // namespace vantage::mission
