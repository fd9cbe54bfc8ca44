#include "io/export_all.h"

#include <filesystem>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/export_kml.h"
#include "io/export_litchi.h"
#include "io/export_photogrammetry.h"
#include "io/export_qgc.h"
#include "io/export_wpl.h"
#include "io/export_wpml.h"
#include "io/timeline.h"

namespace vantage::io {

ExportFormat parseExportFormat(const std::string& name, const std::string& field) {
  if (name == "plan") return ExportFormat::QgcPlan;
  if (name == "wpl") return ExportFormat::Wpl;
  if (name == "litchi") return ExportFormat::Litchi;
  if (name == "kml") return ExportFormat::Kml;
  if (name == "geojson") return ExportFormat::GeoJson;
  if (name == "wpml") return ExportFormat::Wpml;
  if (name == "odm") return ExportFormat::Odm;
  if (name == "colmap") return ExportFormat::Colmap;
  if (name == "colmap-positions") return ExportFormat::ColmapPositions;
  if (name == "metashape") return ExportFormat::Metashape;
  throw ConfigError(field, field + " = \"" + name +
                               "\": must be one of plan, wpl, litchi, kml, geojson, wpml, odm, "
                               "colmap, colmap-positions, metashape");
}

std::vector<std::string> exportFormat(const mission::MissionPlan& plan, ExportFormat format,
                                      const std::string& path, Firmware firmware,
                                      const PhotoOptions& photo) {
  switch (format) {
    case ExportFormat::QgcPlan: writeQgcPlan(plan, firmware, path); break;
    case ExportFormat::Wpl: writeWpl(plan, firmware, path); break;
    case ExportFormat::Litchi: return writeLitchi(plan, path);
    case ExportFormat::Kml: writeKml(plan, path); break;
    case ExportFormat::GeoJson: writeGeoJson(plan, path); break;
    case ExportFormat::Wpml: writeWpmlKmz(plan, path); break;
    case ExportFormat::Odm: writeFileAtomic(path, odmGeoText(plan, photo)); break;
    case ExportFormat::Colmap: writeFileAtomic(path, colmapImagesText(plan, photo)); break;
    case ExportFormat::ColmapPositions:
      writeFileAtomic(path, colmapPositionsText(plan, photo));
      break;
    case ExportFormat::Metashape: writeFileAtomic(path, photoReferenceCsv(plan, photo)); break;
  }
  return {path};
}

std::vector<std::string> exportAll(const mission::MissionPlan& plan, const std::string& dir,
                                   Firmware firmware, const PhotoOptions& photo) {
  const auto in_dir = [&](const std::string& name) {
    return (std::filesystem::path(dir) / name).string();
  };
  std::vector<std::pair<std::string, std::string>> files = {
      {in_dir("mission.plan"), qgcPlanText(plan, firmware)},
      {in_dir("mission.waypoints"), wplText(plan, firmware)},
      {in_dir("mission.kml"), kmlText(plan)},
      {in_dir("mission.geojson"), geoJsonText(plan)},
      {in_dir("mission.kmz"), wpmlKmz(plan)},
      {in_dir("timeline.csv"), timelineCsv(plan)}};
  const std::vector<std::string> litchi = litchiCsvParts(plan);
  if (litchi.size() == 1) {
    files.emplace_back(in_dir("mission_litchi.csv"), litchi[0]);
  } else {
    for (std::size_t k = 0; k < litchi.size(); ++k)
      files.emplace_back(in_dir("mission_litchi_" + std::to_string(k + 1) + ".csv"), litchi[k]);
  }
  for (auto& [name, content] : photogrammetryFiles(plan, photo))
    files.emplace_back(in_dir(name), std::move(content));
  makeDirectories(dir);
  std::vector<std::string> paths;
  for (const auto& [path, content] : files) {
    writeFileAtomic(path, content);
    paths.push_back(path);
  }
  return paths;
}

}  // namespace vantage::io
