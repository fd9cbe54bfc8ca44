#pragma once
// KML 2.2 (validates against the OGC schema) and GeoJSON (RFC 7946) views of a plan.
// KML: a Document with the flight path as a LineString (altitudeMode absolute, lon,lat,alt AMSL),
// one Placemark per waypoint (Point, absolute altitude, ExtendedData with eta_s, distance_m,
// time_home_s, margin_s, after_critical and the heading/gimbal), and the geofence polygon.
// GeoJSON: a FeatureCollection with the same LineString, Point features (properties hold the
// timing) and the geofence Polygon; positions [lon, lat, alt AMSL]; the top-level member
// "altitude_datum": "amsl" says which height the third coordinate is (RFC 7946 recommends
// ellipsoidal heights; ours are AMSL as given by the home point).

#include <string>

#include "mission/mission_plan.h"

namespace vantage::io {

std::string kmlText(const mission::MissionPlan& plan);
void writeKml(const mission::MissionPlan& plan, const std::string& path);

std::string geoJsonText(const mission::MissionPlan& plan);
void writeGeoJson(const mission::MissionPlan& plan, const std::string& path);

}  // namespace vantage::io
