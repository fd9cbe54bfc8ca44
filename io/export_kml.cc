#include "io/export_kml.h"

#include <algorithm>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/export_common.h"

namespace vantage::io {
namespace {

std::string kmlCoordinate(const GeodeticPoint& p) {
  return formatFixed(p.longitude_deg, 9) + "," + formatFixed(p.latitude_deg, 9) + "," +
         formatFixed(p.altitude_amsl_m, 3);
}

void data(std::ostringstream& out, const std::string& name, const std::string& value) {
  out << "        <Data name=\"" << name << "\"><value>" << value << "</value></Data>\n";
}

std::vector<GeoWaypoint> checkedWaypoints(const mission::MissionPlan& plan) {
  std::vector<GeoWaypoint> geo = geoWaypoints(plan);
  if (geo.empty()) throw InputError("mission plan: has no waypoints to export");
  return geo;
}

}  // namespace

std::string kmlText(const mission::MissionPlan& plan) {
  const std::vector<GeoWaypoint> geo = checkedWaypoints(plan);
  const std::vector<GeodeticPoint> fence = geoFence(plan);
  const GeodeticPoint home = planFrame(plan).home();
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n"
      << "  <Document>\n"
      << "    <name>Vantage mission</name>\n"
      << "    <description>Waypoints in WGS84; altitudes absolute (AMSL as given by the home point "
      << formatFixed(home.altitude_amsl_m, 3) << " m). Time limit "
      << formatFixed(plan.time_limit_s, 1) << " s, t_critical " << formatFixed(plan.t_critical_s, 1)
      << " s.</description>\n"
      << "    <ExtendedData>\n";
  data(out, "time_limit_s", formatFixed(plan.time_limit_s, 3));
  data(out, "t_critical_s", formatFixed(plan.t_critical_s, 3));
  data(out, "cruise_speed_mps", formatFixed(plan.cruise_speed_mps, 3));
  data(out, "altitude_datum", "amsl");
  out << "    </ExtendedData>\n"
      << "    <Placemark>\n"
      << "      <name>Flight path</name>\n"
      << "      <LineString>\n"
      << "        <altitudeMode>absolute</altitudeMode>\n"
      << "        <coordinates>\n";
  for (const GeoWaypoint& g : geo) out << "          " << kmlCoordinate(g.geo) << "\n";
  out << "        </coordinates>\n"
      << "      </LineString>\n"
      << "    </Placemark>\n";
  for (std::size_t i = 0; i < geo.size(); ++i) {
    const GeoWaypoint& g = geo[i];
    const mission::Waypoint& w = *g.source;
    out << "    <Placemark>\n"
        << "      <name>" << i << " " << waypointKindName(w.kind) << "</name>\n"
        << "      <ExtendedData>\n";
    data(out, "index", std::to_string(i));
    data(out, "kind", waypointKindName(w.kind));
    data(out, "eta_s", formatFixed(w.eta_s, 3));
    data(out, "distance_m", formatFixed(w.distance_m, 3));
    data(out, "time_home_s", formatFixed(w.time_home_s, 3));
    data(out, "margin_s", formatFixed(w.margin_s, 3));
    data(out, "after_critical", w.after_critical ? "true" : "false");
    data(out, "heading_deg", formatFixed(g.heading_deg, 3));
    data(out, "gimbal_pitch_deg", formatFixed(g.gimbal_pitch_deg, 3));
    data(out, "relative_altitude_m", formatFixed(g.relative_altitude_m, 3));
    data(out, "trigger_camera", w.trigger_camera ? "true" : "false");
    out << "      </ExtendedData>\n"
        << "      <Point>\n"
        << "        <altitudeMode>absolute</altitudeMode>\n"
        << "        <coordinates>" << kmlCoordinate(g.geo) << "</coordinates>\n"
        << "      </Point>\n"
        << "    </Placemark>\n";
  }
  if (fence.size() >= 3) {
    out << "    <Placemark>\n"
        << "      <name>Flight area</name>\n"
        << "      <Polygon>\n"
        << "        <altitudeMode>clampToGround</altitudeMode>\n"
        << "        <outerBoundaryIs>\n"
        << "          <LinearRing>\n"
        << "            <coordinates>\n";
    for (std::size_t i = 0; i <= fence.size(); ++i) {
      GeodeticPoint p = fence[i % fence.size()];
      p.altitude_amsl_m = home.altitude_amsl_m;
      out << "              " << kmlCoordinate(p) << "\n";
    }
    out << "            </coordinates>\n"
        << "          </LinearRing>\n"
        << "        </outerBoundaryIs>\n"
        << "      </Polygon>\n"
        << "    </Placemark>\n";
  }
  out << "  </Document>\n"
      << "</kml>\n";
  return out.str();
}

void writeKml(const mission::MissionPlan& plan, const std::string& path) {
  writeFileAtomic(path, kmlText(plan));
}

std::string geoJsonText(const mission::MissionPlan& plan) {
  using nlohmann::json;
  const std::vector<GeoWaypoint> geo = checkedWaypoints(plan);
  const std::vector<GeodeticPoint> fence = geoFence(plan);
  const GeodeticPoint home = planFrame(plan).home();
  auto position = [](const GeodeticPoint& p) {
    return json::array({p.longitude_deg, p.latitude_deg, p.altitude_amsl_m});
  };
  json features = json::array();
  json line = json::array();
  for (const GeoWaypoint& g : geo) line.push_back(position(g.geo));
  features.push_back({{"type", "Feature"},
                      {"geometry", {{"type", "LineString"}, {"coordinates", line}}},
                      {"properties", {{"name", "flight path"}}}});
  for (std::size_t i = 0; i < geo.size(); ++i) {
    const GeoWaypoint& g = geo[i];
    const mission::Waypoint& w = *g.source;
    json props = {{"index", i},
                  {"kind", waypointKindName(w.kind)},
                  {"eta_s", w.eta_s},
                  {"distance_m", w.distance_m},
                  {"time_home_s", w.time_home_s},
                  {"margin_s", w.margin_s},
                  {"after_critical", w.after_critical},
                  {"trigger_camera", w.trigger_camera},
                  {"heading_deg", g.heading_deg},
                  {"gimbal_pitch_deg", g.gimbal_pitch_deg},
                  {"relative_altitude_m", g.relative_altitude_m}};
    features.push_back({{"type", "Feature"},
                        {"geometry", {{"type", "Point"}, {"coordinates", position(g.geo)}}},
                        {"properties", props}});
  }
  if (fence.size() >= 3) {
    // RFC 7946 3.1.6: exterior rings counterclockwise. Signed area in local metres decides.
    double area2 = 0.0;
    for (std::size_t i = 0, j = plan.geofence_m.size() - 1; i < plan.geofence_m.size(); j = i++)
      area2 += plan.geofence_m[j].x() * plan.geofence_m[i].y() -
               plan.geofence_m[i].x() * plan.geofence_m[j].y();
    std::vector<GeodeticPoint> ring = fence;
    if (area2 < 0) std::reverse(ring.begin(), ring.end());
    json coords = json::array();
    for (std::size_t i = 0; i <= ring.size(); ++i) {
      const GeodeticPoint& p = ring[i % ring.size()];
      coords.push_back(json::array({p.longitude_deg, p.latitude_deg}));
    }
    features.push_back({{"type", "Feature"},
                        {"geometry", {{"type", "Polygon"}, {"coordinates", json::array({coords})}}},
                        {"properties", {{"name", "flight area"}}}});
  }
  json root = {{"type", "FeatureCollection"},
               {"altitude_datum", "amsl"},
               {"home", {{"latitude_deg", home.latitude_deg},
                         {"longitude_deg", home.longitude_deg},
                         {"altitude_amsl_m", home.altitude_amsl_m}}},
               {"time_limit_s", plan.time_limit_s},
               {"t_critical_s", plan.t_critical_s},
               {"features", features}};
  return root.dump(2) + "\n";
}

void writeGeoJson(const mission::MissionPlan& plan, const std::string& path) {
  writeFileAtomic(path, geoJsonText(plan));
}

}  // namespace vantage::io
