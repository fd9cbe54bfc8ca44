// `vantage export`: converts a planned mission (DIR/plan.json) to one waypoint format.

#include <iostream>
#include <string>

#include "cli/commands.h"
#include "io/export_all.h"
#include "io/export_common.h"
#include "io/export_photogrammetry.h"
#include "io/plan_io.h"

namespace vantage::cli {

Command addExportCommand(CLI::App& app) {
  struct Flags {
    std::string plan_dir;
    std::string format;
    std::string out;
    std::string firmware = "px4";
    io::PhotoOptions photo;
  };
  auto flags = std::make_shared<Flags>();
  CLI::App* sub = app.add_subcommand(
      "export",
      "Convert a planned mission (DIR/plan.json written by 'vantage plan') to a waypoint file:\n"
      "QGroundControl .plan, QGC WPL 110 (Mission Planner/ArduPilot), Litchi CSV (split into\n"
      "_1, _2, ... files beyond 99 waypoints), KML, GeoJSON or DJI WPML KMZ; or to the planned\n"
      "camera poses for photogrammetry (a photo per camera-trigger view, plus every frame along\n"
      "the legs when camera.record_legs was set): OpenDroneMap geo.txt, COLMAP images.txt and\n"
      "model_aligner positions (local ENU at home), Metashape/RealityCapture reference CSV.\n"
      "Images are named <prefix><number><suffix> in capture order (docs/formats.md).");
  sub->add_option("--plan", flags->plan_dir, "folder holding plan.json (or the plan.json file)")
      ->required();
  sub->add_option("--format", flags->format,
                  "plan | wpl | litchi | kml | geojson | wpml | odm (geo.txt) | colmap "
                  "(images.txt) | colmap-positions (model_aligner --ref_images_path) | "
                  "metashape (reference CSV, also RealityCapture)")
      ->required();
  sub->add_option("--out", flags->out, "output file (written atomically)")->required();
  sub->add_option("--firmware", flags->firmware,
                  "px4 | ardupilot: yaw as waypoint param 4 (PX4) or CONDITION_YAW (ArduPilot); "
                  "used by plan and wpl")
      ->capture_default_str();
  sub->add_option("--image-prefix", flags->photo.image_prefix,
                  "photogrammetry formats: image name before the number")
      ->capture_default_str();
  sub->add_option("--image-suffix", flags->photo.image_suffix,
                  "photogrammetry formats: image name after the number")
      ->capture_default_str();
  sub->add_option("--image-start", flags->photo.first_number,
                  "photogrammetry formats: number of the first image")
      ->capture_default_str();
  sub->add_option("--image-digits", flags->photo.min_digits,
                  "photogrammetry formats: zero-padded width of the number (wider when needed)")
      ->capture_default_str();
  Command command;
  command.app = sub;
  command.run = [flags]() {
    const io::ExportFormat format = io::parseExportFormat(flags->format, "--format");
    const io::Firmware firmware = io::parseFirmware(flags->firmware, "--firmware");
    const mission::MissionPlan plan = io::loadPlan(flags->plan_dir);
    flags->photo.validate();
    for (const std::string& path :
         io::exportFormat(plan, format, flags->out, firmware, flags->photo))
      std::cout << "wrote " << path << "\n";
    return 0;
  };
  return command;
}

}  // namespace vantage::cli
