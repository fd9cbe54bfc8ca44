// vantage render: one simulated depth frame of a scene, written as frame files (docs/frames.md).

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/sim_setup.h"
#include "core/camera.h"
#include "core/error.h"
#include "io/frame_io.h"
#include "io/scene.h"
#include "io/sim_camera.h"

namespace vantage::cli {
namespace {

struct RenderArgs {
  std::string scene;
  MeshFlags mesh;
  std::string pose;
  double pitch_deg = CameraOptions{}.mount_pitch_deg;
  int size_px = CameraOptions{}.render_image_size_px;
  bool noise = false;
  std::uint64_t seed = 1;
  bool no_ground = false;
  std::string out_dir;
};

// "x,y,z,yaw_deg" -> four finite numbers; ConfigError naming the flag otherwise.
std::vector<double> parsePose(const std::string& text) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    char* stop = nullptr;
    const double d = std::strtod(item.c_str(), &stop);
    if (item.empty() || *stop != '\0' || !std::isfinite(d)) {
      v.clear();
      break;
    }
    v.push_back(d);
  }
  if (v.size() != 4)
    throw ConfigError("--pose", "--pose = \"" + text + "\": must be four finite numbers x,y,z,yaw_deg");
  return v;
}

int runRender(const RenderArgs& args) {
  const std::vector<double> p = parsePose(args.pose);
  CameraOptions camera;
  camera.depth_noise = args.noise;
  requireRange("--pitch-deg", args.pitch_deg, -90.0, 90.0);
  requireRange("--size", args.size_px, 1, 8192);
  camera.render_image_size_px = args.size_px;
  camera.validate();

  const io::Scene scene =
      io::loadScene(args.scene.empty() ? io::defaultSceneName() : args.scene, meshPlacement(args.mesh));
  if (const std::string note = placementNote(scene); !note.empty()) std::fprintf(stderr, "%s\n", note.c_str());
  const io::DepthRenderer renderer(scene.mesh, !args.no_ground);
  Pose pose;
  pose.position_m = Eigen::Vector3d(p[0], p[1], p[2]);
  pose.yaw_rad = degToRad(p[3]);
  pose.pitch_rad = degToRad(args.pitch_deg);
  const DepthFrame frame = renderer.render(pose, camera, args.size_px, args.seed);
  const io::FrameFiles files = io::writeFrameFiles(args.out_dir, frame);

  std::size_t returns = 0;
  for (float d : frame.depth_m) returns += d > 0 ? 1 : 0;
  std::printf("%s: %dx%d depth frame, %zu of %zu pixels with a return (range %.1f m)\n", scene.name.c_str(),
              frame.width, frame.height, returns, frame.depth_m.size(), camera.max_range_m);
  std::printf("wrote %s\n      %s\n      %s\n", files.png.c_str(), files.json.c_str(), files.cloud.c_str());
  return 0;
}

}  // namespace

Command addRenderCommand(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* sub = app.add_subcommand(
      "render", "Render one simulated depth frame of a scene: depth PNG (mm), JSON, world point cloud (PLY)");
  sub->add_option("--scene", args->scene, "bundled scene name or mesh file (.ply, .obj, .stl, .gltf, .glb); default " +
                                              io::defaultSceneName());
  addMeshFlags(sub, args->mesh);
  sub->add_option("--pose", args->pose, "camera position and heading: x,y,z,yaw_deg (ENU m; yaw 0 = east, CCW)")
      ->required();
  sub->add_option("--pitch-deg", args->pitch_deg, "camera pitch below horizontal, degrees")->capture_default_str();
  sub->add_option("--size", args->size_px, "image width = height in pixels")->capture_default_str();
  sub->add_flag("--noise", args->noise, "add stereo-like depth noise (std = 0.001 * z^2 m)");
  sub->add_option("--seed", args->seed, "noise seed")->capture_default_str();
  sub->add_flag("--no-ground", args->no_ground, "do not add the ground plane z = 0");
  sub->add_option("--out", args->out_dir, "output folder (created): depth.png, depth.json, cloud.ply")->required();
  return {sub, [args] { return runRender(*args); }};
}

}  // namespace vantage::cli
