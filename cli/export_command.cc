// `vantage export`: converts a planned mission (DIR/plan.json) to one waypoint format.

#include <iostream>
#include <string>

#include "cli/commands.h"
#include "io/export_all.h"
#include "io/export_common.h"
#include "io/plan_io.h"

namespace vantage::cli {

Command addExportCommand(CLI::App& app) {
  struct Flags {
    std::string plan_dir;
    std::string format;
    std::string out;
    std::string firmware = "px4";
  };
  auto flags = std::make_shared<Flags>();
  CLI::App* sub = app.add_subcommand(
      "export",
      "Convert a planned mission (DIR/plan.json written by 'vantage plan') to a waypoint file:\n"
      "QGroundControl .plan, QGC WPL 110 (Mission Planner/ArduPilot), Litchi CSV (split into\n"
      "_1, _2, ... files beyond 99 waypoints), KML, GeoJSON or DJI WPML KMZ.");
  sub->add_option("--plan", flags->plan_dir, "folder holding plan.json (or the plan.json file)")
      ->required();
  sub->add_option("--format", flags->format, "plan | wpl | litchi | kml | geojson | wpml")
      ->required();
  sub->add_option("--out", flags->out, "output file (written atomically)")->required();
  sub->add_option("--firmware", flags->firmware,
                  "px4 | ardupilot: yaw as waypoint param 4 (PX4) or CONDITION_YAW (ArduPilot); "
                  "used by plan and wpl")
      ->capture_default_str();
  Command command;
  command.app = sub;
  command.run = [flags]() {
    const io::ExportFormat format = io::parseExportFormat(flags->format, "--format");
    const io::Firmware firmware = io::parseFirmware(flags->firmware, "--firmware");
    const mission::MissionPlan plan = io::loadPlan(flags->plan_dir);
    for (const std::string& path : io::exportFormat(plan, format, flags->out, firmware))
      std::cout << "wrote " << path << "\n";
    return 0;
  };
  return command;
}

}  // namespace vantage::cli
