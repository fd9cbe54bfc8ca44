#include "io/flight_area_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <GeographicLib/Geodesic.hpp>
#include <nlohmann/json.hpp>

#include "core/check.h"
#include "core/error.h"
#include "io/atomic_file.h"
#include "io/zip_reader.h"

namespace vantage::io {
namespace {


bool parseNumber(const std::string& token, double& value) {
  if (token.empty()) return false;
  char* end = nullptr;
  value = std::strtod(token.c_str(), &end);
  return end == token.c_str() + token.size() && std::isfinite(value);
}

LatLon checkedLatLon(double lat, double lon, const std::string& origin, std::size_t index) {
  if (!(lat >= -90.0 && lat <= 90.0) || !(lon >= -180.0 && lon <= 180.0))
    throw InputError(origin + ": vertex " + std::to_string(index) + " (lat " + formatValue(lat) +
                     ", lon " + formatValue(lon) +
                     ") is out of range: latitude must be in [-90, 90], longitude in [-180, 180]");
  return {lat, lon};
}

// Position of the tag "<name" or "<prefix:name" (followed by '>', ' ' or '/') from `from`.
std::size_t findTag(const std::string& text, const std::string& name, std::size_t from) {
  for (std::size_t pos = text.find(name, from); pos != std::string::npos;
       pos = text.find(name, pos + 1)) {
    const std::size_t after = pos + name.size();
    if (after >= text.size()) return std::string::npos;
    const char next = text[after];
    if (next != '>' && next != '/' && !std::isspace(static_cast<unsigned char>(next))) continue;
    std::size_t lt = pos;
    while (lt > 0 && (std::isalnum(static_cast<unsigned char>(text[lt - 1])) || text[lt - 1] == ':' ||
                      text[lt - 1] == '_' || text[lt - 1] == '-'))
      --lt;
    if (lt > 0 && text[lt - 1] == '<') {
      const std::string prefix = text.substr(lt, pos - lt);
      if (prefix.empty() || prefix.back() == ':') return lt - 1;
    }
  }
  return std::string::npos;
}

// A ring of number pairs: GeoJSON's [longitude, latitude] positions, or with `lat_first`
// QGroundControl's [latitude, longitude]. InputError naming `origin` (`lat_first`: the member,
// which the index follows).
std::vector<LatLon> ringFromJson(const nlohmann::json& ring, const std::string& origin, bool lat_first = false) {
  if (!ring.is_array())
    throw InputError(origin + (lat_first ? " is not an array of [latitude, longitude]"
                                         : ": polygon ring is not an array of positions"));
  std::vector<LatLon> out;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const nlohmann::json& p = ring[i];
    if (!p.is_array() || p.size() < 2 || !p[0].is_number() || !p[1].is_number())
      throw InputError(lat_first ? origin + "[" + std::to_string(i) + "] is not [latitude, longitude]"
                                 : origin + ": position " + std::to_string(i) +
                                       " of the polygon ring is not [longitude, latitude]");
    const double a = p[0].get<double>(), b = p[1].get<double>();
    out.push_back(lat_first ? checkedLatLon(a, b, origin, i) : checkedLatLon(b, a, origin, i));
  }
  return out;
}

// The member `key` of `j` when it is a string, else "" (absent, or of another type).
std::string stringMember(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
}

// The member `key` of the object `j` as an array (absent: empty). InputError naming `where` when
// it is there and not an array.
nlohmann::json arrayMember(const nlohmann::json& j, const char* key, const std::string& where) {
  const auto it = j.find(key);
  if (it == j.end()) return nlohmann::json::array();
  if (!it->is_array()) throw InputError(where + " is not an array (got " + it->type_name() + ")");
  return *it;
}

// GeoJSON nests geometries at most in a FeatureCollection, a Feature and a GeometryCollection;
// the search recurses, so it stops well before the stack would end.
constexpr int kMaxGeoJsonDepth = 32;

// Depth-first search for the first Polygon / MultiPolygon geometry.
bool findGeoJsonRing(const nlohmann::json& j, const std::string& origin, std::vector<LatLon>& out,
                     int depth = 0) {
  if (!j.is_object()) return false;
  if (depth > kMaxGeoJsonDepth)
    throw InputError(origin + ": Features and collections nested more than " +
                     std::to_string(kMaxGeoJsonDepth) + " deep");
  const auto type = j.find("type");
  if (type == j.end() || !type->is_string()) return false;
  const std::string t = type->get<std::string>();
  if (t == "FeatureCollection") {
    const auto features = j.find("features");
    if (features == j.end() || !features->is_array()) return false;
    for (const auto& f : *features)
      if (findGeoJsonRing(f, origin, out, depth + 1)) return true;
    return false;
  }
  if (t == "Feature") {
    const auto g = j.find("geometry");
    return g != j.end() && findGeoJsonRing(*g, origin, out, depth + 1);
  }
  if (t == "GeometryCollection") {
    const auto gs = j.find("geometries");
    if (gs == j.end() || !gs->is_array()) return false;
    for (const auto& g : *gs)
      if (findGeoJsonRing(g, origin, out, depth + 1)) return true;
    return false;
  }
  const auto coords = j.find("coordinates");
  if (t == "Polygon") {
    if (coords == j.end() || !coords->is_array() || coords->empty())
      throw InputError(origin + ": Polygon has no coordinates");
    out = ringFromJson((*coords)[0], origin);
    return true;
  }
  if (t == "MultiPolygon") {
    if (coords == j.end() || !coords->is_array() || coords->empty() || !(*coords)[0].is_array() ||
        (*coords)[0].empty())
      throw InputError(origin + ": MultiPolygon has no coordinates");
    out = ringFromJson((*coords)[0][0], origin);
    return true;
  }
  return false;
}

// The polygon inscribed in a geodesic circle: 72 vertices on it, so the polygon lies inside.
std::vector<LatLon> inscribedPolygon(const LatLon& centre, double radius_m) {
  constexpr int kVertices = 72;
  std::vector<LatLon> out;
  for (int k = 0; k < kVertices; ++k) {
    double lat = 0, lon = 0;
    GeographicLib::Geodesic::WGS84().Direct(centre.latitude_deg, centre.longitude_deg, -360.0 * k / kVertices,
                                            radius_m, lat, lon);
    out.push_back({lat, lon});
  }
  return out;
}

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

bool onSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
}

// Closed segments ab and cd share a point.
bool segmentsIntersect(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                       const Eigen::Vector2d& d) {
  const double d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
    return true;
  if (d1 == 0 && onSegment(c, d, a)) return true;
  if (d2 == 0 && onSegment(c, d, b)) return true;
  if (d3 == 0 && onSegment(a, b, c)) return true;
  if (d4 == 0 && onSegment(a, b, d)) return true;
  return false;
}

}  // namespace

std::vector<LatLon> parseLatLonList(const std::string& text, const std::string& origin) {
  std::string s = text;
  for (char& c : s)
    if (c == ';' || c == '\n' || c == '\r' || c == '\t') c = ' ';
  std::istringstream in(s);
  std::vector<LatLon> out;
  std::string token;
  while (in >> token) {
    const std::size_t comma = token.find(',');
    double lat = 0, lon = 0;
    if (comma == std::string::npos || !parseNumber(token.substr(0, comma), lat) ||
        !parseNumber(token.substr(comma + 1), lon))
      throw InputError(origin + ": vertex " + std::to_string(out.size()) + " \"" + token +
                       "\" is not \"latitude,longitude\" in degrees");
    out.push_back(checkedLatLon(lat, lon, origin, out.size()));
  }
  return out;
}

std::vector<LatLon> parseKmlPolygon(const std::string& text, const std::string& origin) {
  std::size_t start = findTag(text, "Polygon", 0);
  if (start == std::string::npos) start = findTag(text, "LinearRing", 0);
  if (start == std::string::npos)
    throw InputError(origin + ": no <Polygon> or <LinearRing> found: draw the flight area as a "
                              "polygon (Google Earth: Add > Polygon)");
  const std::size_t open = findTag(text, "coordinates", start);
  if (open == std::string::npos)
    throw InputError(origin + ": the polygon has no <coordinates>");
  const std::size_t body = text.find('>', open);
  const std::size_t close = text.find("</", body == std::string::npos ? open : body);
  if (body == std::string::npos || close == std::string::npos)
    throw InputError(origin + ": unterminated <coordinates> element");
  std::istringstream in(text.substr(body + 1, close - body - 1));
  std::vector<LatLon> out;
  std::string tuple;
  while (in >> tuple) {
    double lon = 0, lat = 0;
    const std::size_t c1 = tuple.find(',');
    const std::size_t c2 = c1 == std::string::npos ? c1 : tuple.find(',', c1 + 1);
    if (c1 == std::string::npos || !parseNumber(tuple.substr(0, c1), lon) ||
        !parseNumber(tuple.substr(c1 + 1, c2 == std::string::npos ? std::string::npos : c2 - c1 - 1),
                     lat))
      throw InputError(origin + ": coordinate tuple " + std::to_string(out.size()) + " \"" + tuple +
                       "\" is not \"longitude,latitude[,altitude]\"");
    out.push_back(checkedLatLon(lat, lon, origin, out.size()));
  }
  return out;
}

std::vector<LatLon> parseGeoJsonPolygon(const std::string& text, const std::string& origin) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, out_of_range (1e999)
    throw InputError(origin + ": not valid JSON: " + e.what());
  }
  std::vector<LatLon> out;
  if (!findGeoJsonRing(j, origin, out))
    throw InputError(origin + ": no Polygon or MultiPolygon geometry found");
  return out;
}

std::vector<LatLon> parseQgcPlanArea(const std::string& text, const std::string& origin) {
  using nlohmann::json;
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, out_of_range (1e999)
    throw InputError(origin + ": not valid JSON: " + e.what());
  }
  if (!j.is_object() || stringMember(j, "fileType") != "Plan")
    throw InputError(origin + ": not a QGroundControl plan (fileType is not \"Plan\")");
  // The geofence: inclusion polygons and circles; an exclusion zone cannot be kept.
  std::vector<std::pair<std::string, std::vector<LatLon>>> fences;
  const json fence = j.value("geoFence", json::object());
  for (const char* kind : {"polygons", "circles"}) {
    const json list =
        fence.is_object() ? arrayMember(fence, kind, origin + ": geoFence." + kind) : json::array();
    for (std::size_t k = 0; k < list.size(); ++k) {
      const std::string where = origin + ": geoFence." + kind + "[" + std::to_string(k) + "]";
      const json& f = list[k];
      if (!f.is_object() || !f.contains("inclusion") || !f.at("inclusion").is_boolean())
        throw InputError(where + " has no boolean \"inclusion\"");
      if (!f.at("inclusion").get<bool>())
        throw InputError(where + " is an exclusion zone, which Vantage cannot keep out of: draw the flight area "
                                 "as one inclusion polygon without exclusion zones");
      if (std::string(kind) == "polygons") {
        fences.emplace_back(where, ringFromJson(f.value("polygon", json()), where + ".polygon", true));
        continue;
      }
      const json c = f.value("circle", json());
      const json centre = c.is_object() ? c.value("center", json()) : json();
      const json radius = c.is_object() ? c.value("radius", json()) : json();
      if (!radius.is_number() || !(radius.get<double>() > 0) || !std::isfinite(radius.get<double>()))
        throw InputError(where + ".circle.radius must be a number > 0 (metres)");
      const std::vector<LatLon> at = ringFromJson(json::array({centre}), where + ".circle.center", true);
      fences.emplace_back(where, inscribedPolygon(at[0], radius.get<double>()));
    }
  }
  // QGC's legacy geoFence v1: one inclusion polygon, "polygon" beside "version".
  if (fence.is_object() && fence.contains("polygon") && !fence.at("polygon").empty())
    fences.emplace_back(origin + ": geoFence", ringFromJson(fence.at("polygon"), origin + ": geoFence.polygon", true));
  if (fences.size() > 1)
    throw InputError(origin + ": the geofence has " + std::to_string(fences.size()) +
                     " inclusion zones; Vantage flies inside one: keep one polygon or circle");
  if (fences.size() == 1) return fences[0].second;
  // No geofence: the area of the plan's one survey or structure scan.
  std::vector<std::vector<LatLon>> areas;
  const json mission = j.value("mission", json::object());
  const json items = mission.is_object() ? arrayMember(mission, "items", origin + ": mission.items")
                                         : json::array();
  for (std::size_t k = 0; k < items.size(); ++k)
    if (items[k].is_object() && stringMember(items[k], "type") == "ComplexItem" &&
        items[k].contains("polygon"))
      areas.push_back(ringFromJson(items[k].at("polygon"),
                                   origin + ": mission.items[" + std::to_string(k) + "].polygon", true));
  if (areas.size() > 1)
    throw InputError(origin + ": no geofence, and " + std::to_string(areas.size()) +
                     " survey or structure-scan polygons: draw the flight area as a geofence polygon");
  if (areas.empty())
    throw InputError(origin + ": no geofence inclusion polygon or circle, and no survey or structure-scan "
                              "polygon: draw the flight area in QGroundControl's GeoFence tab");
  return areas[0];
}

std::vector<LatLon> parseMissionPlannerPoly(const std::string& text, const std::string& origin) {
  std::istringstream in(text);
  std::string line;
  std::vector<LatLon> out;
  int line_no = 0, named = 0;
  // Older Mission Planner versions wrote numbers in the PC's locale: "50,7258 7,086" is read too.
  auto number = [](std::string t, double& v) {
    if (t.find('.') == std::string::npos && std::count(t.begin(), t.end(), ',') == 1) t[t.find(',')] = '.';
    return parseNumber(t, v);
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string a, b, extra;
    if (!(words >> a) || a[0] == '#') continue;
    if (a.rfind("Name:", 0) == 0) {  // Mission Planner's saved regions: one "Name:" line per polygon
      if (++named > 1)
        throw InputError(origin + ": line " + std::to_string(line_no) +
                         ": a second polygon; the flight area is one polygon");
      continue;
    }
    double lat = 0, lon = 0;
    if (!(words >> b) || (words >> extra) || !number(a, lat) || !number(b, lon))
      throw InputError(origin + ": line " + std::to_string(line_no) + " \"" + line +
                       "\" is not \"latitude longitude\" in degrees");
    out.push_back(checkedLatLon(lat, lon, origin, out.size()));
  }
  return out;
}

namespace {
constexpr const char* kPolygonFileSuffixes[] = {".kml", ".kmz", ".geojson", ".json", ".plan", ".poly"};
bool isPolygonFileName(const std::string& path) {
  for (const char* suffix : kPolygonFileSuffixes)
    if (hasSuffix(path, suffix)) return true;
  return false;
}
}  // namespace

std::vector<LatLon> readPolygonFile(const std::string& path) {
  if (!isPolygonFileName(path)) {
    std::string list;
    for (const char* suffix : kPolygonFileSuffixes) list += std::string(list.empty() ? "" : ", ") + suffix;
    throw InputError(path + ": unknown polygon file type: use " + list);
  }
  const std::string text = readFile(path);
  if (hasSuffix(path, ".kml")) return parseKmlPolygon(text, path);
  if (hasSuffix(path, ".kmz")) {  // Google Earth's default: a ZIP with doc.kml (or another .kml)
    std::string member;
    for (const std::string& name : zipMemberNames(text, path)) {
      if (name == "doc.kml") {
        member = name;
        break;
      }
      if (member.empty() && hasSuffix(name, ".kml")) member = name;
    }
    if (member.empty()) throw InputError(path + ": the KMZ archive holds no .kml file");
    return parseKmlPolygon(zipMember(text, member, path), path + " (" + member + ")");
  }
  if (hasSuffix(path, ".geojson") || hasSuffix(path, ".json")) return parseGeoJsonPolygon(text, path);
  if (hasSuffix(path, ".plan")) return parseQgcPlanArea(text, path);
  return parseMissionPlannerPoly(text, path);  // .poly
}

std::vector<LatLon> readPolygonSpec(const std::string& spec) {
  std::error_code ec;
  if (isPolygonFileName(spec) || std::filesystem::is_regular_file(spec, ec))
    return readPolygonFile(spec);
  return parseLatLonList(spec, "flight area \"" + spec + "\"");
}

std::vector<Eigen::Vector2d> polygonToLocal(const std::vector<LatLon>& polygon,
                                            const GeodeticFrame& frame, const std::string& origin) {
  std::vector<LatLon> ring;
  for (const LatLon& p : polygon) {
    if (!ring.empty() && ring.back().latitude_deg == p.latitude_deg &&
        ring.back().longitude_deg == p.longitude_deg)
      continue;
    ring.push_back(p);
  }
  if (ring.size() > 1 && ring.front().latitude_deg == ring.back().latitude_deg &&
      ring.front().longitude_deg == ring.back().longitude_deg)
    ring.pop_back();
  std::vector<Eigen::Vector2d> out;
  out.reserve(ring.size());
  for (const LatLon& p : ring) {
    const Eigen::Vector3d enu =
        frame.toLocal(p.latitude_deg, p.longitude_deg, frame.home().altitude_amsl_m);
    out.emplace_back(enu.x(), enu.y());
  }
  validatePolygon(out, origin);
  return out;
}

void validatePolygon(const std::vector<Eigen::Vector2d>& polygon_m, const std::string& origin) {
  const std::string field = "mission.flight_area";
  const std::size_t n = polygon_m.size();
  if (n < 3)
    throw ConfigError(field, "flight area " + origin + ": has " + std::to_string(n) +
                                 " distinct vertices: a polygon needs at least 3");
  for (std::size_t i = 0; i < n; ++i)
    if (!polygon_m[i].allFinite())
      throw ConfigError(field, "flight area " + origin + ": vertex " + std::to_string(i) +
                                   " is not finite");
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      if (j == i + 1 || (i == 0 && j == n - 1)) continue;  // adjacent edges share a vertex
      if (segmentsIntersect(polygon_m[i], polygon_m[(i + 1) % n], polygon_m[j],
                            polygon_m[(j + 1) % n]))
        throw ConfigError(field, "flight area " + origin + ": edge " + std::to_string(i) + "-" +
                                     std::to_string((i + 1) % n) + " crosses edge " +
                                     std::to_string(j) + "-" + std::to_string((j + 1) % n) +
                                     ": the polygon must not intersect itself");
    }
  }
  // Adjacent edges folding back onto each other are also a degenerate (self-touching) polygon.
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = polygon_m[(i + n - 1) % n];
    const Eigen::Vector2d& b = polygon_m[i];
    const Eigen::Vector2d& c = polygon_m[(i + 1) % n];
    if (cross(a, b, c) == 0 && (a - b).dot(c - b) > 0)
      throw ConfigError(field, "flight area " + origin + ": edges at vertex " + std::to_string(i) +
                                   " fold back onto each other: the polygon must not intersect "
                                   "itself");
  }
}

Box boxFromPolygon(const std::vector<Eigen::Vector2d>& polygon_m, double min_height_m,
                   double max_height_m) {
  requireNonNegative("mission.flight_area.min_height_m", min_height_m);
  requireFinite("mission.flight_area.max_height_m", max_height_m);
  if (!(max_height_m > min_height_m))
    failOption("mission.flight_area.max_height_m", max_height_m,
               "must be > mission.flight_area.min_height_m (" + formatValue(min_height_m) + ")");
  if (polygon_m.empty())
    throw ConfigError("mission.flight_area", "flight area: empty polygon, cannot make a box");
  Box box;
  box.min_m = Eigen::Vector3d(polygon_m[0].x(), polygon_m[0].y(), min_height_m);
  box.max_m = Eigen::Vector3d(polygon_m[0].x(), polygon_m[0].y(), max_height_m);
  for (const Eigen::Vector2d& p : polygon_m) {
    box.min_m.x() = std::min(box.min_m.x(), p.x());
    box.min_m.y() = std::min(box.min_m.y(), p.y());
    box.max_m.x() = std::max(box.max_m.x(), p.x());
    box.max_m.y() = std::max(box.max_m.y(), p.y());
  }
  box.validate("mission.box");
  return box;
}

}  // namespace vantage::io
