#pragma once
// The geodetic frame of a mission: WGS84 <-> local ENU metres at the home point
// (GeographicLib::LocalCartesian). Heights: the home altitude is AMSL and is used as the height
// coordinate of the tangent frame, so "up" is metres above home and altitudes come back AMSL
// (the geoid undulation is taken as constant over the mission area; see docs/formats.md).

#include <functional>
#include <memory>
#include <string>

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

// A UTM zone of WGS84: "32N", "33s" (zone 1-60, hemisphere N or S) or "EPSG:32632" (326zz north,
// 327zz south). ConfigError naming `field`, the text and the rule otherwise.
struct UtmZone {
  int zone = 0;
  bool north = true;
  std::string name() const;  // "32N"
};
UtmZone parseUtmZone(const std::string& text, const std::string& field);

// The map from a UTM position (easting, northing in the zone, height in the home altitude's datum)
// plus `offset_m` (a georeferenced model's stored offset, added first) to the mission's world
// frame: ENU metres at the home point of `frame`, shifted so that the home point is at `home_xy_m`
// (the mission's start, as the exports assume). InputError, naming `origin`, for a position
// outside the zone's range.
std::function<Eigen::Vector3d(const Eigen::Vector3d&)> utmToWorld(const GeodeticFrame& frame, const UtmZone& zone,
                                                                  const Eigen::Vector3d& offset_m,
                                                                  const Eigen::Vector2d& home_xy_m,
                                                                  const std::string& origin);

}  // namespace vantage::io
