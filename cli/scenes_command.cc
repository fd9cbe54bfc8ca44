// vantage scenes: list the bundled scene meshes.

#include <cstdio>
#include <iostream>

#include "cli/commands.h"
#include "io/scene.h"

namespace vantage::cli {

Command addScenesCommand(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "scenes", "List the bundled scene meshes: name, size, triangles, suggested box");
  return {sub, [] {
            const auto scenes = io::bundledScenes();
            std::printf("%-20s %-22s %9s  %s\n", "name", "size x*y*z (m)", "triangles",
                        "suggested box min..max (m)");
            for (const auto& s : scenes) {
              char size[64];
              std::snprintf(size, sizeof size, "%.1f x %.1f x %.1f", s.extents_m.x(), s.extents_m.y(),
                            s.extents_m.z());
              const auto& b = s.suggested_box;
              std::printf("%-20s %-22s %9d  %.2f,%.2f,%.2f .. %.2f,%.2f,%.2f\n", s.name.c_str(), size,
                          s.triangles, b.min_m.x(), b.min_m.y(), b.min_m.z(), b.max_m.x(), b.max_m.y(),
                          b.max_m.z());
            }
            std::printf("\nDefault scene: %s. Scene files and attribution (CC BY 3.0): %s/scenes/SOURCES.md\n",
                        io::defaultSceneName().c_str(), io::shareDir().c_str());
            return 0;
          }};
}

}  // namespace vantage::cli
