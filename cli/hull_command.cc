// vantage hull: the flight envelope of a map or a scene (MODEL.md section 7), for an operator to
// look at: the alpha-wrapped hull, the candidate viewpoints on it and the wrapped points.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/sim_setup.h"
#include "core/camera.h"
#include "core/error.h"
#include "core/flight_area.h"
#include "core/voxel_grid.h"
#include "geometry/candidates.h"
#include "geometry/clearance.h"
#include "geometry/hull.h"
#include "io/atomic_file.h"
#include "io/map_io.h"
#include "io/mesh_io.h"
#include "io/scene.h"
#include "io/visible_surface.h"

namespace vantage::cli {
namespace {

struct HullArgs {
  std::string map;
  std::string scene;
  MeshFlags mesh;
  std::vector<double> box;
  geometry::HullOptions hull;
  geometry::CandidateOptions candidates;
  std::uint64_t seed = 1;
  std::string out_dir;
};

std::string pointsPly(const std::vector<Eigen::Vector3d>& points) {
  std::ostringstream out;
  out << "ply\nformat ascii 1.0\ncomment vantage hull: centres of the wrapped boundary voxels (m, ENU)\n"
      << "element vertex " << points.size() << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "end_header\n";
  char line[96];
  for (const Eigen::Vector3d& p : points) {
    std::snprintf(line, sizeof line, "%.4f %.4f %.4f\n", p.x(), p.y(), p.z());
    out << line;
  }
  return out.str();
}

std::string candidatesCsv(const std::vector<geometry::Candidate>& candidates) {
  std::string out = "x_m,y_m,z_m,yaw_deg,pitch_deg,clearance_m\n";
  char line[160];
  for (const geometry::Candidate& c : candidates) {
    const Eigen::Vector3d& p = c.pose.position_m;
    std::snprintf(line, sizeof line, "%.4f,%.4f,%.4f,%.3f,%.3f,%.3f\n", p.x(), p.y(), p.z(),
                  radToDeg(c.pose.yaw_rad), radToDeg(c.pose.pitch_rad), c.clearance_m);
    out += line;
  }
  return out;
}

int runHull(const HullArgs& args) {
  if (args.map.empty() == args.scene.empty())
    throw ConfigError("--map", "give exactly one of --map MAP and --scene NAME|FILE");
  args.hull.validate();
  args.candidates.validate();
  std::string source;
  std::unique_ptr<VoxelGrid> grid;
  if (!args.map.empty()) {
    if (!args.box.empty())
      throw ConfigError("--box", "--box applies to --scene only: a map has its own box");
    grid = std::make_unique<VoxelGrid>(io::loadMap(args.map));
    source = "map " + args.map;
  } else {
    const io::Scene scene = io::loadScene(args.scene, meshPlacement(args.mesh));
    if (const std::string note = placementNote(scene); !note.empty()) std::fprintf(stderr, "%s\n", note.c_str());
    const Box box = args.box.empty() ? scene.default_box : parseBox(args.box);
    grid = std::make_unique<VoxelGrid>(io::groundTruthMap(scene.mesh, box, MapOptions{}));
    source = "scene " + scene.name + " (fully observed)";
  }
  const geometry::Hull hull = geometry::buildHull(*grid, args.hull);
  const geometry::ClearanceField clearance(*grid);
  std::mt19937_64 rng(args.seed);
  const std::vector<geometry::Candidate> candidates = geometry::sampleCandidates(
      hull, clearance, FlightArea{}, grid->box(), args.candidates, CameraOptions{}, rng);

  io::makeDirectories(args.out_dir);
  TriangleMesh mesh;
  mesh.vertices_m.reserve(hull.vertices.size());
  for (const Eigen::Vector3d& v : hull.vertices) mesh.vertices_m.push_back(v.cast<float>());
  mesh.triangles = hull.triangles;
  const std::string hull_path = args.out_dir + "/hull.ply";
  const std::string csv_path = args.out_dir + "/candidates.csv";
  const std::string points_path = args.out_dir + "/input_points.ply";
  io::writePlyMesh(hull_path, mesh,
                   {"vantage hull: alpha wrap, offset " + formatValue(args.hull.offset_m) +
                    " m, alpha " + formatValue(args.hull.alpha_m) + " m, of " + source});
  io::writeFileAtomic(csv_path, candidatesCsv(candidates));
  io::writeFileAtomic(points_path, pointsPly(hull.input_points));

  std::printf("%s: box %s .. %s, %zu boundary voxels wrapped\n", source.c_str(),
              formatValue(grid->box().min_m).c_str(), formatValue(grid->box().max_m).c_str(),
              hull.input_points.size());
  std::printf("hull: %zu vertices, %zu triangles, %.0f m^2 (offset %g m, alpha %g m)\n",
              hull.vertices.size(), hull.triangles.size(), hull.areaM2(), args.hull.offset_m,
              args.hull.alpha_m);
  std::printf("candidates: %zu of %d requested (altitude >= %g m, clearance >= %g m, seed %llu)\n",
              candidates.size(), args.candidates.count, FlightArea{}.min_altitude_m,
              args.candidates.clearance_m, static_cast<unsigned long long>(args.seed));
  std::printf("wrote %s\n      %s\n      %s\n", hull_path.c_str(), csv_path.c_str(), points_path.c_str());
  return 0;
}

}  // namespace

Command addHullCommand(CLI::App& app) {
  auto args = std::make_shared<HullArgs>();
  CLI::App* sub = app.add_subcommand(
      "hull",
      "Build the flight envelope: the alpha-wrapped hull around the occupied and unknown voxels,\n"
      "the candidate viewpoints sampled on it, and the wrapped points.\n"
      "With --scene the map is the scene's ground truth as a FULLY OBSERVED map: every voxel the\n"
      "mesh passes through and the ground layer occupied, the rest of the box free.");
  sub->add_option("--map", args->map, "saved map (stem, .ot or .vmap)");
  sub->add_option("--scene", args->scene, "bundled scene name or mesh file (.ply, .obj, .stl, .gltf, .glb)");
  addMeshFlags(sub, args->mesh);
  sub->add_option("--box", args->box,
                  "with --scene: exploration box xmin,ymin,zmin,xmax,ymax,zmax (m); default the "
                  "scene's suggested box")
      ->delimiter(',')
      ->expected(6);
  sub->add_option("--alpha", args->hull.alpha_m, "alpha of the wrap (m)")->capture_default_str();
  sub->add_option("--offset", args->hull.offset_m, "distance of the hull from the voxels (m)")
      ->capture_default_str();
  sub->add_option("--count", args->candidates.count, "candidate viewpoints to sample")
      ->capture_default_str();
  sub->add_option("--seed", args->seed, "candidate sampling seed")->capture_default_str();
  sub->add_option("--out", args->out_dir,
                  "output folder (created): hull.ply, candidates.csv, input_points.ply")
      ->required();
  return {sub, [args] { return runHull(*args); }};
}

}  // namespace vantage::cli
