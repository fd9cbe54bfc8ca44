// vantage_generate_scene: writes a procedural building (examples/scene_generator.h) as a PLY
// mesh that `vantage simulate --scene FILE.ply` and the other commands read.
//
//   build/bin/vantage_generate_scene --shape courtyard --wing-m 8 --out courtyard.ply
//
// Exit codes: 0 ok; 2 usage or configuration error; 3 the file could not be written or read back.

#include <cstdio>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "core/error.h"
#include "examples/scene_generator.h"
#include "io/mesh_io.h"
#include "io/scene.h"

namespace {

constexpr int kExitUsage = 2;
constexpr int kExitInput = 3;

std::string shapeList() {
  std::string names;
  for (const auto& s : vantage::scenegen::knownShapes()) names += (names.empty() ? "" : ", ") + s;
  return names;
}

void addOptions(CLI::App& app, vantage::scenegen::SceneSpec& spec, std::string& out) {
  app.add_option("--shape", spec.shape, "building shape: " + shapeList())->capture_default_str();
  app.add_option("--length-m", spec.length_m, "footprint extent along x (m)")
      ->capture_default_str();
  app.add_option("--width-m", spec.width_m, "footprint extent along y (m)")->capture_default_str();
  app.add_option("--height-m", spec.height_m,
                 "roof height above the ground (m); for tower, the podium's roof")
      ->capture_default_str();
  app.add_option("--wing-m", spec.wing_m,
                 "wing thickness (m) of l_shape, courtyard, u_shape; side of the tower's square "
                 "footprint for tower; thickness of each pier along x for bridge; unused by box, "
                 "gable, cylinder")
      ->capture_default_str();
  app.add_option("--tower-height-m", spec.tower_height_m,
                 "tower only: height of the tower's top above the ground (m), > --height-m")
      ->capture_default_str();
  app.add_option("--ridge-height-m", spec.ridge_height_m,
                 "gable only: height of the roof's ridge above the ground (m), > --height-m")
      ->capture_default_str();
  app.add_option("--passage-height-m", spec.passage_height_m,
                 "bridge only: clear height of the passage under the deck (m), < --height-m")
      ->capture_default_str();
  app.add_option("--out", out, "output mesh, binary little-endian PLY (written atomically)")
      ->required();
}

// Writes the scene, reads it back as the planner would and prints one line about what it read.
int run(const vantage::scenegen::SceneSpec& spec, const std::string& out) {
  using namespace vantage;
  const TriangleMesh mesh = scenegen::makeScene(spec);
  io::writePlyMesh(out, mesh,
                   {"vantage_generate_scene shape " + spec.shape,
                    "metres, z up, on the ground at z = 0, centred on x = y = 0"});
  const io::Scene scene = io::loadScene(out);
  if (scene.mesh.triangles.size() != mesh.triangles.size())
    throw InputError(out + ": wrote " + std::to_string(mesh.triangles.size()) +
                     " triangles but read back " + std::to_string(scene.mesh.triangles.size()));
  const Eigen::Vector3d size_m = scene.mesh_bounds.max_m - scene.mesh_bounds.min_m;
  std::printf("%s: %.3f x %.3f x %.3f m, %zu triangles, %s\n", spec.shape.c_str(), size_m.x(),
              size_m.y(), size_m.z(), scene.mesh.triangles.size(), out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Writes a procedural building as a closed triangle mesh (PLY), standing on z = 0 and "
      "centred on x = y = 0, in metres, z up. Shapes: box, l_shape, courtyard, u_shape, tower "
      "(rectilinear blocks), gable (a pitched roof, ridge along x), cylinder (a round tower, "
      "axes --length-m and --width-m), bridge (a deck over a passage between two piers).",
      "vantage_generate_scene"};
  vantage::scenegen::SceneSpec spec;
  std::string out;
  addOptions(app, spec, out);
  app.footer(
      "Exit codes: 0 ok, 2 usage or configuration error, 3 the file could not be written or read "
      "back.");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);  // 0
  } catch (const CLI::ParseError& e) {
    app.exit(e);  // prints CLI11's message
    return kExitUsage;
  }
  try {
    return run(spec, out);
  } catch (const vantage::ConfigError& e) {
    std::cerr << "vantage_generate_scene: error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const vantage::Error& e) {
    std::cerr << "vantage_generate_scene: error: " << e.what() << "\n";
    return kExitInput;
  }
}
