#pragma once
// Triangle meshes from files: PLY (ascii, binary little and big endian), OBJ and glTF 2.0 (.gltf,
// .glb; io/gltf_reader.h) by Vantage's readers, in double; STL (ascii and binary), COLLADA (.dae),
// FBX, 3DS and Draco-compressed glTF through Assimp (io/assimp_reader.h), in float. PLY and OBJ
// polygons are split into triangle fans. PLY, OBJ and STL are read as stored; glTF (y up, metres
// by its specification), COLLADA (<unit>, <up_axis>), FBX (UnitScaleFactor, UpAxis) and 3DS (z
// up) are read in metres, turned to z up, as their files say (docs/formats.md "Mesh input").

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/mesh.h"

namespace vantage::io {

// How a mesh file's coordinates become world coordinates (metres, z up): scaled, turned so that
// the file's up axis is z, then, with `on_ground`, moved so that the x-y centre of its bounds is
// at the origin and its lowest point at z = 0, the simulated ground (the bundled scenes' frame).
// All in double before the vertices are stored as float, so that a mesh in projected coordinates
// (UTM: millions of metres from its origin) keeps its detail (PLY, OBJ, glTF: the formats read
// through Assimp arrive in float).
struct MeshPlacement {
  enum class Up { Z, Y };
  Up up = Up::Z;        // Y: the common OBJ convention; (x, y, z) -> (x, -z, y), +90 deg about x
                        // (glTF, COLLADA, FBX and 3DS are turned by the reader: leave Z)
  double scale = 1.0;   // file units to metres: 0.01 for cm, 0.001 for mm, 0.3048 for feet
  bool on_ground = false;
  // When set, maps each scaled and turned vertex to world coordinates, in double (e.g. a mesh in
  // UTM to the mission's frame: io::utmToWorld), before the move to the ground.
  std::function<Eigen::Vector3d(const Eigen::Vector3d&)> to_world;
  // ConfigError naming `scale_field` unless scale is finite and > 0.
  void validate(const std::string& scale_field = "mesh scale") const;
};
const char* meshUpName(MeshPlacement::Up up);  // "z" or "y"

// Reads a mesh; the format comes from the extension (.ply, .obj, .gltf, .glb, .stl, .dae, .fbx,
// .3ds, any case), placed by `placement`; `moved_by_m` (if given) receives the translation that
// placing added. InputError naming the file for: unknown format, unreadable or truncated file,
// malformed header or line, no triangles, a non-finite coordinate, a vertex index out of range.
TriangleMesh readMesh(const std::string& path, const MeshPlacement& placement = {},
                      Eigen::Vector3d* moved_by_m = nullptr);

// The vertices and header comments of a PLY file (faces ignored; zero vertices allowed).
// InputError as readMesh for malformed, truncated or non-finite data.
struct PlyPoints {
  std::vector<Eigen::Vector3f> points;
  std::vector<std::string> comments;  // text after "comment ", in header order
};
PlyPoints readPlyPoints(const std::string& path);

// Writes a binary little-endian PLY mesh (float x y z; uchar count + int indices), atomically.
void writePlyMesh(const std::string& path, const TriangleMesh& mesh,
                  const std::vector<std::string>& comments = {});

}  // namespace vantage::io
