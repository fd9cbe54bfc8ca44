#pragma once
// Every waypoint format of a plan into one folder: mission.plan, mission.waypoints,
// mission_litchi.csv (or mission_litchi_1.csv, _2.csv, ... beyond 99 waypoints), mission.kml,
// mission.geojson, mission.kmz (DJI WPML) and timeline.csv, each written atomically; and the
// planned camera poses for photogrammetry (io/export_photogrammetry.h): geo.txt (OpenDroneMap),
// colmap_images.txt, colmap_positions.txt (COLMAP) and camera_poses.csv (Metashape,
// RealityCapture).

#include <string>
#include <vector>

#include "io/export_common.h"
#include "io/export_photogrammetry.h"
#include "mission/mission_plan.h"

namespace vantage::io {

enum class ExportFormat {
  QgcPlan, Wpl, Litchi, Kml, GeoJson, Wpml, Odm, Colmap, ColmapPositions, Metashape
};

// "plan" | "wpl" | "litchi" | "kml" | "geojson" | "wpml" | "odm" (geo.txt) | "colmap" (images.txt)
// | "colmap-positions" (model_aligner reference) | "metashape" (reference CSV, also for
// RealityCapture) (ConfigError listing them otherwise).
ExportFormat parseExportFormat(const std::string& name, const std::string& field = "--format");

// One format to `path` (Litchi may write split parts beside it). Returns the paths written.
// `photo` names the images of the photogrammetry formats.
std::vector<std::string> exportFormat(const mission::MissionPlan& plan, ExportFormat format,
                                      const std::string& path, Firmware firmware,
                                      const PhotoOptions& photo = {});

// All formats into `dir` (created). Everything is generated before the first file is written, so
// a plan that cannot be exported leaves the folder untouched. Returns the paths written.
std::vector<std::string> exportAll(const mission::MissionPlan& plan, const std::string& dir,
                                   Firmware firmware, const PhotoOptions& photo = {});

}  // namespace vantage::io
