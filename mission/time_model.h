#pragma once
// The mission clock (MODEL 6, docs/model.md 26): each straight leg takes the longer of its
// horizontal run at cruise speed and its climb or descent at the vertical rates (MODEL's 3-D
// length at cruise speed when those are 0), plus a hover per viewpoint.

#include <cstddef>

#include <Eigen/Core>

#include "geometry/path.h"
#include "mission/mission_options.h"

namespace vantage::mission {

// Seconds to fly `path`: the sum of its legs' MissionOptions::legTimeS.
inline double flightTimeS(const geometry::Path& path, const MissionOptions& o) {
  double t = 0;
  for (std::size_t i = 1; i < path.points_m.size(); ++i) t += o.legTimeS(path.points_m[i - 1], path.points_m[i]);
  return t;
}

}  // namespace vantage::mission
