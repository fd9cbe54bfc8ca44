// fuzz_seeds DIR: writes seed inputs made by this build's own writers into DIR/<target>/ (see
// docs/fuzzing.md): the default mission file, a depth frame, a mesh, point clouds and a map, in
// the formats of the sources it was built from. `make fuzz` runs it before fuzzing, so that the
// map seed follows the .vmap format version.
#include <cstdio>
#include <filesystem>
#include <string>

#include "io/config_io.h"
#include "io/frame_io.h"
#include "io/map_io.h"
#include "io/mesh_io.h"
#include "io/pcd_io.h"
#include "tests/fuzz/fuzz_inputs.h"

namespace {

using namespace vantage;

// A small map with occupied, free and unknown voxels, surface voxels that hold views, and
// no-return counts.
VoxelGrid seedMap() {
  Box box;
  box.min_m = Eigen::Vector3d(-2.0, -2.0, 0.0);
  box.max_m = Eigen::Vector3d(2.0, 2.0, 2.0);
  VoxelGrid grid(box, MapOptions{});
  for (std::int64_t i = 0; i < grid.size(); i += 3) grid.setLogOdds(i, i % 2 == 0 ? 2.0f : -1.5f);
  for (std::int64_t i = 0; i < grid.size(); i += 17) {
    const std::int32_t s = grid.ensureSlot(i);
    grid.setCovariance(s, Eigen::Matrix3d::Identity() * (0.1 + 0.01 * static_cast<double>(i)));
    grid.setSurfacePoint(s, grid.center(i).cast<float>());
    for (int k = 0; k < 1 + s % 3; ++k) grid.addView(s, Eigen::Vector3f(3.0f, 1.0f * k, 1.5f));
  }
  for (std::int64_t i = 1; i < grid.size(); i += 11)  // no-return counts (format version 4)
    for (std::int64_t k = 0; k <= i % 3; ++k) grid.addNoReturnFrame(i);
  return grid;
}

void write(const std::filesystem::path& path, const std::string& bytes) {
  vantage::fuzz::writeScratch(path.string(), bytes);
  std::printf("%s\n", path.string().c_str());
}

void run(const std::filesystem::path& out) {
  namespace fs = std::filesystem;
  for (const char* t : {"mission_yaml", "depth_frame", "mesh", "point_cloud", "map", "flight_area"})
    fs::create_directories(out / t);
  const fs::path scratch = vantage::fuzz::scratchFolder();

  write(out / "mission_yaml" / "gen_defaults.yaml", io::configToYaml(mission::Config{}, true));
  write(out / "mission_yaml" / "gen_defaults_bare.yaml",
        io::configToYaml(mission::Config{}, false));

  const DepthFrame frame = vantage::fuzz::seedDepthFrame();
  io::writeDepthPng((scratch / "depth.png").string(), frame);
  io::writeDepthJson((scratch / "depth.json").string(), frame, "depth.png", "cloud.ply");
  const std::string png = io::readFile((scratch / "depth.png").string());
  const std::string json = io::readFile((scratch / "depth.json").string());
  write(out / "depth_frame" / "gen_depth.png", png);
  write(out / "depth_frame" / "gen_depth.json", json);
  write(out / "depth_frame" / "gen_depth_json_png", json + png);

  TriangleMesh mesh;
  mesh.vertices_m = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  io::writePlyMesh((scratch / "tetra.ply").string(), mesh, {"vantage fuzz seed"});
  write(out / "mesh" / "gen_tetra_binary.ply",
        "p" + io::readFile((scratch / "tetra.ply").string()));

  const PointCloudFrame cloud = io::depthFrameToCloud(frame);
  io::writePointCloudPly((scratch / "cloud.ply").string(), cloud);
  io::writePointCloudPcd((scratch / "cloud.pcd").string(), cloud);
  write(out / "point_cloud" / "gen_cloud.ply", io::readFile((scratch / "cloud.ply").string()));
  write(out / "point_cloud" / "gen_cloud_binary.pcd",
        io::readFile((scratch / "cloud.pcd").string()));

  io::saveMap(seedMap(), (scratch / "map").string());
  write(out / "map" / "gen_map.vmap", io::readFile((scratch / "map.vmap").string()));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_seeds DIR\n");
    return 2;
  }
  try {
    run(argv[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_seeds: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
