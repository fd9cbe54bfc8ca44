#pragma once
// Triangle meshes from files: PLY (ascii, binary little and big endian), OBJ, STL (ascii and
// binary). Metres, z up, as stored. Polygons are split into triangle fans.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/mesh.h"

namespace vantage::io {

// Reads a mesh; the format comes from the extension (.ply, .obj, .stl, any case). InputError
// naming the file for: unknown format, unreadable or truncated file, malformed header or line,
// no triangles, a non-finite coordinate, a vertex index out of range.
TriangleMesh readMesh(const std::string& path);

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
