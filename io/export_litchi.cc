#include "io/export_litchi.h"

#include <algorithm>
#include <sstream>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/export_common.h"

namespace vantage::io {
namespace {

std::string litchiRow(const GeoWaypoint& g, double speed_mps) {
  std::ostringstream row;
  row << formatFixed(g.geo.latitude_deg, 8) << ',' << formatFixed(g.geo.longitude_deg, 8) << ','
      << formatFixed(g.relative_altitude_m, 2) << ',' << formatFixed(g.heading_deg, 2) << ','
      << "0.0,0,2," << formatFixed(g.gimbal_pitch_deg, 2);
  int actions = 0;
  if (g.source->trigger_camera && g.source->kind == mission::WaypointKind::View) {
    row << ",0,1500,1,0";  // stay 1500 ms, take photo
    actions = 2;
  }
  for (int a = actions; a < 15; ++a) row << ",-1,0";
  row << ",0," << formatFixed(speed_mps, 1) << ",0.0,0.0,0.0,0,-1.0,-1.0";
  return row.str();
}

}  // namespace

const std::string& litchiHeader() {
  static const std::string header = [] {
    std::string h =
        "latitude,longitude,altitude(m),heading(deg),curvesize(m),rotationdir,gimbalmode,"
        "gimbalpitchangle";
    for (int a = 1; a <= 15; ++a)
      h += ",actiontype" + std::to_string(a) + ",actionparam" + std::to_string(a);
    h += ",altitudemode,speed(m/s),poi_latitude,poi_longitude,poi_altitude(m),poi_altitudemode,"
         "photo_timeinterval,photo_distinterval";
    return h;
  }();
  return header;
}

std::vector<std::string> litchiCsvParts(const mission::MissionPlan& plan) {
  std::vector<std::string> rows;
  for (const GeoWaypoint& g : geoWaypoints(plan))
    if (g.source->kind != mission::WaypointKind::Land) rows.push_back(litchiRow(g, plan.cruise_speed_mps));
  if (rows.empty()) throw InputError("mission plan: has no waypoints to export to Litchi");
  std::vector<std::string> parts;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t end = std::min(rows.size(), begin + kLitchiMaxWaypoints);
    std::string text = litchiHeader() + "\n";
    for (std::size_t i = begin; i < end; ++i) text += rows[i] + "\n";
    parts.push_back(std::move(text));
    if (end == rows.size()) break;
    begin = end - 1;  // the next part starts where this one ended
  }
  return parts;
}

std::vector<std::string> writeLitchi(const mission::MissionPlan& plan, const std::string& path) {
  const std::vector<std::string> parts = litchiCsvParts(plan);
  std::vector<std::string> paths;
  if (parts.size() == 1) {
    paths.push_back(path);
  } else {
    std::string stem = path;
    std::string ext;
    const std::size_t dot = path.rfind('.');
    const std::size_t slash = path.rfind('/');
    if (dot != std::string::npos && (slash == std::string::npos || dot > slash)) {
      stem = path.substr(0, dot);
      ext = path.substr(dot);
    }
    for (std::size_t k = 0; k < parts.size(); ++k)
      paths.push_back(stem + "_" + std::to_string(k + 1) + ext);
  }
  std::vector<std::pair<std::string, std::string>> files;
  for (std::size_t k = 0; k < parts.size(); ++k) files.emplace_back(paths[k], parts[k]);
  writeFilesAtomic(files);  // the parts as one set
  return paths;
}

}  // namespace vantage::io
