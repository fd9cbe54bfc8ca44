#include "io/geodetic.h"

#include <cctype>
#include <cmath>
#include <cstdio>

#include <GeographicLib/Constants.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <GeographicLib/UTMUPS.hpp>

#include "core/check.h"
#include "core/error.h"

namespace vantage::io {

struct GeodeticFrame::Impl {
  GeographicLib::LocalCartesian cartesian;
};

GeodeticFrame::GeodeticFrame(double latitude_deg, double longitude_deg, double altitude_amsl_m) {
  mission::HomeOptions home;
  home.latitude_deg = latitude_deg;
  home.longitude_deg = longitude_deg;
  home.altitude_amsl_m = altitude_amsl_m;
  home.validate();
  home_ = {latitude_deg, longitude_deg, altitude_amsl_m};
  auto impl = std::make_shared<Impl>();
  impl->cartesian.Reset(latitude_deg, longitude_deg, altitude_amsl_m);
  impl_ = std::move(impl);
}

GeodeticFrame::GeodeticFrame(const mission::HomeOptions& home)
    : GeodeticFrame(home.latitude_deg, home.longitude_deg, home.altitude_amsl_m) {}

Eigen::Vector3d GeodeticFrame::toLocal(double latitude_deg, double longitude_deg,
                                       double altitude_amsl_m) const {
  Eigen::Vector3d enu;
  impl_->cartesian.Forward(latitude_deg, longitude_deg, altitude_amsl_m, enu.x(), enu.y(), enu.z());
  return enu;
}

GeodeticPoint GeodeticFrame::toGeodetic(const Eigen::Vector3d& enu_m) const {
  GeodeticPoint p;
  impl_->cartesian.Reverse(enu_m.x(), enu_m.y(), enu_m.z(), p.latitude_deg, p.longitude_deg,
                           p.altitude_amsl_m);
  return p;
}

std::string UtmZone::name() const { return std::to_string(zone) + (north ? "N" : "S"); }

UtmZone parseUtmZone(const std::string& text, const std::string& field) {
  std::string t;
  for (char c : text) t.push_back(static_cast<char>(std::toupper(static_cast<unsigned char>(c))));
  UtmZone z;
  std::size_t used = 0;
  int value = -1;
  try {
    value = std::stoi(t.rfind("EPSG:", 0) == 0 ? t.substr(5) : t, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (t.rfind("EPSG:", 0) == 0 && used + 5 == t.size() && value >= 32601 && value <= 32760 &&
      value % 100 >= 1 && value % 100 <= 60) {
    z.zone = value % 100;
    z.north = value / 100 == 326;
    return z;
  }
  if (used > 0 && used + 1 == t.size() && (t.back() == 'N' || t.back() == 'S') && value >= 1 && value <= 60) {
    z.zone = value;
    z.north = t.back() == 'N';
    return z;
  }
  throw ConfigError(field, field + " = \"" + text +
                               "\": must be a UTM zone of WGS84, 1-60 with N or S (\"32N\"), or EPSG:326zz (north) "
                               "/ EPSG:327zz (south)");
}

std::function<Eigen::Vector3d(const Eigen::Vector3d&)> utmToWorld(const GeodeticFrame& frame, const UtmZone& zone,
                                                                  const Eigen::Vector3d& offset_m,
                                                                  const Eigen::Vector2d& home_xy_m,
                                                                  const std::string& origin) {
  return [frame, zone, offset_m, home_xy_m, origin](const Eigen::Vector3d& p) {
    const Eigen::Vector3d utm = p + offset_m;
    double lat = 0, lon = 0;
    try {
      GeographicLib::UTMUPS::Reverse(zone.zone, zone.north, utm.x(), utm.y(), lat, lon);
    } catch (const GeographicLib::GeographicErr&) {
      char where[96];
      std::snprintf(where, sizeof where, "easting %.1f m, northing %.1f m", utm.x(), utm.y());
      throw InputError(origin + ": " + where + " is outside UTM zone " + zone.name() +
                       " (eastings 0-1000 km, northings 0-10000 km in the hemisphere)");
    }
    Eigen::Vector3d w = frame.toLocal(lat, lon, utm.z());
    w.head<2>() += home_xy_m;
    return w;
  };
}

}  // namespace vantage::io
