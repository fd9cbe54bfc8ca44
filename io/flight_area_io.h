#pragma once
// The flight area as a lat/lon polygon: an inline list, a KML file (Polygon / LinearRing, e.g.
// drawn in Google Earth; or a KMZ archive of one, Google Earth's default), a GeoJSON file
// (Polygon / MultiPolygon, first ring; Feature, FeatureCollection), a QGroundControl plan (its
// geofence) or a Mission Planner .poly, converted to a local ENU polygon at the home point.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/box.h"
#include "io/geodetic.h"

namespace vantage::io {

struct LatLon {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
};

// "lat,lon; lat,lon; ..." (';' or whitespace between vertices). InputError naming `origin`.
std::vector<LatLon> parseLatLonList(const std::string& text, const std::string& origin);
// The first polygon ring of a KML file (its <coordinates> "lon,lat[,alt]" tuples).
std::vector<LatLon> parseKmlPolygon(const std::string& text, const std::string& origin);
// The first ring of the first Polygon / MultiPolygon of a GeoJSON document ([lon, lat] pairs).
std::vector<LatLon> parseGeoJsonPolygon(const std::string& text, const std::string& origin);
// The flight area of a QGroundControl .plan: its geofence's one inclusion polygon (geoFence v2, or
// the legacy v1 polygon), or its one inclusion circle as the inscribed 72-gon (vertices on the geodesic circle, WGS84); without a
// geofence, the polygon of its one survey or structure scan. InputError for an exclusion zone
// (Vantage cannot keep out of one), several candidates, or none.
std::vector<LatLon> parseQgcPlanArea(const std::string& text, const std::string& origin);
// A Mission Planner polygon (.poly: "#saved by Mission Planner ...", then "lat lng" per line, the
// first vertex repeated at the end; decimal commas of older versions accepted).
std::vector<LatLon> parseMissionPlannerPoly(const std::string& text, const std::string& origin);
// By file extension: .kml, .kmz (its doc.kml, else its first .kml), .geojson / .json, .plan
// (QGroundControl), .poly (Mission Planner). InputError when unreadable or malformed.
std::vector<LatLon> readPolygonFile(const std::string& path);
// A file path (when the file exists or the name ends with .kml/.kmz/.geojson/.json/.plan/.poly),
// else an inline list.
std::vector<LatLon> readPolygonSpec(const std::string& spec);

// Drops a closing vertex equal to the first and consecutive duplicates, converts to local ENU
// metres (x, y) relative to home at `frame` (add (start.x, start.y) for the mission's world frame),
// and validates (see validatePolygon).
std::vector<Eigen::Vector2d> polygonToLocal(const std::vector<LatLon>& polygon,
                                            const GeodeticFrame& frame, const std::string& origin);

// ConfigError (field mission.flight_area) when the polygon has fewer than 3 vertices, a
// non-finite vertex, or two non-adjacent edges that touch or cross (self-intersecting).
void validatePolygon(const std::vector<Eigen::Vector2d>& polygon_m, const std::string& origin);

// The exploration box over the polygon's bounding rectangle, from min to max height above home.
// ConfigError when the heights are not 0 <= min < max.
Box boxFromPolygon(const std::vector<Eigen::Vector2d>& polygon_m, double min_height_m,
                   double max_height_m);

}  // namespace vantage::io
