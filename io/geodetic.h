#pragma once
// The geodetic frame of a mission: WGS84 <-> local ENU metres at the home point
// (GeographicLib::LocalCartesian). Heights: the home altitude is AMSL and is used as the height
// coordinate of the tangent frame, so "up" is metres above home and altitudes come back AMSL
// (the geoid undulation is taken as constant over the mission area; see docs/formats.md).

#include <memory>

#include <Eigen/Core>

#include "mission/mission_options.h"

namespace vantage::io {

struct GeodeticPoint {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double altitude_amsl_m = 0.0;
};

class GeodeticFrame {
 public:
  // ConfigError (home.latitude_deg ...) when the home point is out of range or not finite.
  GeodeticFrame(double latitude_deg, double longitude_deg, double altitude_amsl_m);
  explicit GeodeticFrame(const mission::HomeOptions& home);

  // ENU metres relative to home (x east, y north, z up).
  Eigen::Vector3d toLocal(double latitude_deg, double longitude_deg, double altitude_amsl_m) const;
  GeodeticPoint toGeodetic(const Eigen::Vector3d& enu_m) const;

  const GeodeticPoint& home() const { return home_; }

 private:
  struct Impl;
  GeodeticPoint home_;
  std::shared_ptr<const Impl> impl_;  // immutable, so copies share it
};

}  // namespace vantage::io
