#pragma once
// Scenes for simulation: the bundled meshes in share/scenes (by name) or any mesh file, and the
// ground truth derived from a mesh.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/box.h"
#include "core/mesh.h"
#include "core/voxel_grid.h"
#include "io/mesh_io.h"

namespace vantage::io {

struct BundledScene {
  std::string name;            // e.g. "gz_house_1"
  std::string path;            // absolute path of the mesh file
  int triangles = 0;
  Eigen::Vector3d extents_m = Eigen::Vector3d::Zero();
  Box suggested_box;           // building + 2 m on each side and above the roof
};

// The folder holding the bundled data (share/); VANTAGE_SHARE env var overrides the built-in one.
std::string shareDir();
// The scenes listed in share/scenes/scenes.json, in name order. InputError when unreadable.
std::vector<BundledScene> bundledScenes();
// The default scene of `make demo` and of commands given no --scene.
std::string defaultSceneName();

struct Scene {
  std::string name;  // bundled name or file path
  bool bundled = false;
  TriangleMesh mesh;
  Box mesh_bounds;
  Box default_box;   // the suggested box (bundled), else mesh bounds + 2 m on every side and above
  MeshPlacement placement;                            // how a mesh file was placed (bundled: none)
  Eigen::Vector3d moved_by_m = Eigen::Vector3d::Zero();  // world = file (scaled, turned) + this
};

// `name_or_file`: a bundled scene name, or a path to a PLY/OBJ/STL/glTF file, read with `placement`.
// The bundled scenes are already in the frame that on_ground gives (metres, z up, on the ground,
// centred): a placement other than the default or on_ground alone is a ConfigError for them.
// InputError when neither a name nor a readable mesh.
Scene loadScene(const std::string& name_or_file, const MeshPlacement& placement = {});

// Voxel indices of `grid` that the mesh surface passes through (dense surface sampling, no
// inside/outside test), ground voxels excluded. Sorted, unique.
std::vector<std::int64_t> groundTruthSurfaceVoxels(const TriangleMesh& mesh, const VoxelGrid& grid);

}  // namespace vantage::io
