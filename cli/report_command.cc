// `vantage report RUN_DIR`: rebuilds report.html from the files of an output folder.

#include <cstdint>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "cli/commands.h"
#include "core/check.h"
#include "core/error.h"
#include "io/map_io.h"
#include "io/report_html.h"

namespace vantage::cli {

namespace {

constexpr int kExitInput = 3;  // main.cc: a file missing (here libjs-three's three.js)

}  // namespace

Command addReportCommand(CLI::App& app) {
  struct Flags {
    std::string dir, map;
    std::int64_t max_voxels = 200000, max_frontier = 100000;
  };
  auto flags = std::make_shared<Flags>();
  CLI::App* sub = app.add_subcommand(
      "report",
      "Rebuild RUN_DIR/report.html, the page with the 3-D view of the map, the hull, the\n"
      "candidates and the path, the summary and the plots, from the files of an output folder of\n"
      "simulate, plan, next --out, compare or a live --report folder (docs/report.md). Opens\n"
      "offline in any browser; three.js comes from Debian's libjs-three at the time of writing.\n"
      "Exit 3 when a file the page needs is missing or malformed, and when three.js is missing\n"
      "(the page is then written without its 3-D view, saying so).");
  sub->add_option("RUN_DIR", flags->dir, "the output folder")->required();
  sub->add_option(
      "--map", flags->map,
      "map stem or file (MAP.vmap) to draw when the folder holds none (plan, next --out, "
      "live folders); default: RUN_DIR/map.vmap when there");
  sub->add_option("--max-voxels", flags->max_voxels,
                  "the most surface voxels drawn (beyond: every k-th in index order)")
      ->capture_default_str();
  sub->add_option("--max-frontier", flags->max_frontier,
                  "the most frontier voxels drawn (beyond: every k-th in index order)")
      ->capture_default_str();
  Command command;
  command.app = sub;
  command.run = [flags]() {
    if (flags->max_voxels < 1)
      failOption("--max-voxels", static_cast<double>(flags->max_voxels), "must be >= 1");
    if (flags->max_frontier < 1)
      failOption("--max-frontier", static_cast<double>(flags->max_frontier), "must be >= 1");
    std::optional<VoxelGrid> map;
    io::ReportOptions options;
    options.max_surface_voxels = flags->max_voxels;
    options.max_frontier_voxels = flags->max_frontier;
    if (!flags->map.empty()) {
      map.emplace(io::loadMap(flags->map));
      options.map = &*map;
      options.map_name = io::mapStem(flags->map);
    }
    const io::ReportWritten r = io::writeReport(flags->dir, options);
    std::cout << "report: " << r.html_path << " (" << r.kind << ", " << r.html_bytes / 1024
              << " KiB; " << r.surface_voxels_drawn << " surface voxels, "
              << r.frontier_voxels_drawn << " frontier voxels, " << r.waypoints << " waypoints, "
              << r.candidates << " candidates of the newest decision)\n";
    if (!r.warning.empty()) {
      std::cerr << "vantage: error: " << r.warning << "\n";
      return kExitInput;
    }
    return 0;
  };
  return command;
}

}  // namespace vantage::cli
