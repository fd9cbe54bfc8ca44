#include "io/scene.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/mesh_io.h"

#ifndef VANTAGE_SHARE_DIR
#error "VANTAGE_SHARE_DIR must be defined for vantage_io"
#endif

namespace vantage::io {
namespace {

using nlohmann::json;

Eigen::Vector3d vec3(const json& j, const std::string& path, const std::string& name, const std::string& field) {
  if (!j.contains(field) || !j[field].is_array() || j[field].size() != 3)
    throw InputError(path + ": scene \"" + name + "\": field \"" + field + "\" must be an array of 3 numbers");
  Eigen::Vector3d v;
  for (int a = 0; a < 3; ++a) {
    if (!j[field][static_cast<std::size_t>(a)].is_number())
      throw InputError(path + ": scene \"" + name + "\": field \"" + field + "\" must be an array of 3 numbers");
    v[a] = j[field][static_cast<std::size_t>(a)].get<double>();
  }
  return v;
}

Box marginBox(const Box& bounds) {
  // The mesh bounds grown by 2 m on every side and above; the ground stays the floor.
  Box b;
  b.min_m = bounds.min_m - Eigen::Vector3d(2.0, 2.0, 0.0);
  b.max_m = bounds.max_m + Eigen::Vector3d(2.0, 2.0, 2.0);
  b.min_m.z() = std::min(bounds.min_m.z(), 0.0);
  return b;
}

}  // namespace

std::string shareDir() {
  const char* env = std::getenv("VANTAGE_SHARE");
  if (env && *env) return env;
  return VANTAGE_SHARE_DIR;
}

std::vector<BundledScene> bundledScenes() {
  const std::string dir = (std::filesystem::path(shareDir()) / "scenes").string();
  const std::string path = (std::filesystem::path(dir) / "scenes.json").string();
  const std::string text = readFile(path);
  json root;
  try {
    root = json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(path + ": not valid JSON: " + e.what());
  }
  if (!root.is_object()) throw InputError(path + ": must be an object of scenes by name");
  std::vector<BundledScene> out;
  for (auto it = root.begin(); it != root.end(); ++it) {
    const json& j = it.value();
    BundledScene s;
    s.name = it.key();
    s.path = (std::filesystem::path(dir) / (s.name + ".ply")).string();
    if (!j.is_object() || !j.contains("triangles") || !j["triangles"].is_number_integer())
      throw InputError(path + ": scene \"" + s.name + "\": field \"triangles\" must be an integer");
    s.triangles = j["triangles"].get<int>();
    s.extents_m = vec3(j, path, s.name, "extents");
    s.suggested_box.min_m = vec3(j, path, s.name, "suggested_explore_bbox_min");
    s.suggested_box.max_m = vec3(j, path, s.name, "suggested_explore_bbox_max");
    out.push_back(s);
  }
  std::sort(out.begin(), out.end(), [](const BundledScene& a, const BundledScene& b) { return a.name < b.name; });
  return out;
}

std::string defaultSceneName() { return "gz_house_1"; }

Scene loadScene(const std::string& name_or_file, const MeshPlacement& placement) {
  Scene scene;
  scene.name = name_or_file;
  bool bundled = false;
  std::string names;
  std::error_code ec;
  const bool is_file = std::filesystem::is_regular_file(name_or_file, ec);
  if (!is_file) {
    for (const auto& s : bundledScenes()) {
      names += (names.empty() ? "" : ", ") + s.name;
      if (s.name == name_or_file) {
        if (placement.up != MeshPlacement::Up::Z || placement.scale != 1.0 || placement.to_world)
          throw ConfigError("mesh placement", "scene \"" + s.name +
                                                  "\" is bundled: a mesh scale, up axis or georeference applies to "
                                                  "mesh files only (the bundled scenes are in metres, z up, on the "
                                                  "ground)");
        scene.mesh = readMesh(s.path);
        scene.default_box = s.suggested_box;
        bundled = true;
      }
    }
    if (!bundled)
      throw InputError("scene \"" + name_or_file + "\": neither a bundled scene (" + names +
                       ") nor a mesh file (.ply, .obj, .stl, .gltf, .glb)");
  } else {
    scene.mesh = readMesh(name_or_file, placement, &scene.moved_by_m);
    scene.placement = placement;
  }
  scene.bundled = bundled;
  scene.mesh_bounds.min_m = scene.mesh.boundsMin().cast<double>();
  scene.mesh_bounds.max_m = scene.mesh.boundsMax().cast<double>();
  if (!bundled) scene.default_box = marginBox(scene.mesh_bounds);
  return scene;
}

std::vector<std::int64_t> groundTruthSurfaceVoxels(const TriangleMesh& mesh, const VoxelGrid& grid) {
  // Sample every triangle on a barycentric lattice whose spacing along both edges is at most
  // s/4; vertices and edges are included, so each voxel the surface crosses by more than s/4 is
  // hit. No inside/outside test: open and mixed-orientation meshes are fine.
  const double step = grid.voxelSize() / 4.0;
  std::vector<std::uint8_t> hit(static_cast<std::size_t>(grid.size()), 0);
  const Eigen::Vector3d lo = grid.box().min_m, hi = grid.box().max_m;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices_m[static_cast<std::size_t>(t.x())].cast<double>();
    const Eigen::Vector3d b = mesh.vertices_m[static_cast<std::size_t>(t.y())].cast<double>();
    const Eigen::Vector3d c = mesh.vertices_m[static_cast<std::size_t>(t.z())].cast<double>();
    // Skip triangles entirely outside the grid box.
    const Eigen::Vector3d tmin = a.cwiseMin(b).cwiseMin(c), tmax = a.cwiseMax(b).cwiseMax(c);
    if ((tmax.array() < lo.array()).any() || (tmin.array() > hi.array()).any()) continue;
    const double longest = std::max({(b - a).norm(), (c - a).norm(), (c - b).norm()});
    const int n = std::max(1, static_cast<int>(std::ceil(longest / step)));
    const Eigen::Vector3d e1 = (b - a) / n, e2 = (c - a) / n;
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; i + j <= n; ++j) {
        const Eigen::Vector3d p = a + e1 * i + e2 * j;
        const Eigen::Vector3i k = grid.keyOf(p);
        if (grid.inside(k)) hit[static_cast<std::size_t>(grid.index(k.x(), k.y(), k.z()))] = 1;
      }
    }
  }
  std::vector<std::int64_t> out;
  for (std::int64_t i = 0; i < grid.size(); ++i)
    if (hit[static_cast<std::size_t>(i)] && !grid.isGround(i)) out.push_back(i);
  return out;
}

}  // namespace vantage::io
