#include "io/geodetic.h"

#include <GeographicLib/LocalCartesian.hpp>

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

}  // namespace vantage::io
