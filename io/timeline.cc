#include "io/timeline.h"

#include <sstream>

#include "io/atomic_file.h"
#include "io/export_common.h"

namespace vantage::io {

const std::string& timelineHeader() {
  static const std::string header =
      "index,kind,x_m,y_m,z_m,lat_deg,lon_deg,alt_amsl_m,heading_deg,gimbal_pitch_deg,eta_s,"
      "distance_m,time_home_s,margin_s,after_critical";
  return header;
}

std::string timelineCsv(const mission::MissionPlan& plan) {
  std::ostringstream out;
  out << timelineHeader() << "\n";
  const std::vector<GeoWaypoint> geo = geoWaypoints(plan);
  for (std::size_t i = 0; i < geo.size(); ++i) {
    const GeoWaypoint& g = geo[i];
    const mission::Waypoint& w = *g.source;
    out << i << ',' << waypointKindName(w.kind) << ',' << formatFixed(w.position_m.x(), 3) << ','
        << formatFixed(w.position_m.y(), 3) << ',' << formatFixed(w.position_m.z(), 3) << ','
        << formatFixed(g.geo.latitude_deg, 9) << ',' << formatFixed(g.geo.longitude_deg, 9) << ','
        << formatFixed(g.geo.altitude_amsl_m, 3) << ',' << formatFixed(g.heading_deg, 3) << ','
        << formatFixed(g.gimbal_pitch_deg, 3) << ',' << formatFixed(w.eta_s, 3) << ','
        << formatFixed(w.distance_m, 3) << ',' << formatFixed(w.time_home_s, 3) << ','
        << formatFixed(w.margin_s, 3) << ',' << (w.after_critical ? 1 : 0) << "\n";
  }
  return out.str();
}

void writeTimeline(const mission::MissionPlan& plan, const std::string& path) {
  writeFileAtomic(path, timelineCsv(plan));
}

}  // namespace vantage::io
