#pragma once
// Internal to io/: the triangles of a mesh file read through Assimp (the only translation unit
// that includes it), for readMesh: STL, COLLADA (.dae), FBX, 3DS, and glTF that needs Draco.
// Only geometry is read: every node's meshes under its transform, composed in double (Assimp
// holds vertices and transforms in float: ASSIMP_DOUBLE_PRECISION is off in Debian's build);
// points and lines are dropped, polygons triangulated. docs/formats.md "Mesh input".

#include <string>

#include "io/gltf_reader.h"  // detail::RawMesh

struct aiScene;  // Assimp's, declared only: this header is internal to io/ (and the mesh fuzz target)

namespace vantage::io::detail {

// How the file's frame becomes metres, z up:
// - Stl: as stored (STL has no unit or up axis).
// - Collada: Assimp applies <unit meter> and turns <up_axis> to y up; then y up -> z up.
// - ThreeDs: Assimp turns 3DS's z up to y up; then y up -> z up; the unit as stored.
// - Fbx: GlobalSettings UnitScaleFactor (centimetres per unit) and UpAxis / FrontAxis /
//   CoordAxis with their signs (Assimp leaves both to its caller).
// - Gltf: y up and metres by the specification; y up -> z up.
enum class AssimpFormat { Stl, Collada, ThreeDs, Fbx, Gltf };

// `bytes` holds the file (io::readFile), except for Gltf, which Assimp reads from `path` (its
// buffers may be files beside it). InputError naming `path` for a file Assimp refuses (with
// Assimp's reason), FBX axes or unit that are not a valid axis system, a vertex index out of
// range, a non-finite coordinate ("triangle N", or "mesh M vertex V" for one no triangle uses),
// or no triangles.
RawMesh readWithAssimp(const std::string& path, const std::string& bytes, AssimpFormat format);

// The second half of readWithAssimp: the triangles of a scene Assimp returned (or the mesh fuzz
// target made), placed per `format`, with the same InputErrors. Faces of other than 3 indices
// are skipped; a node naming a mesh the scene does not have is skipped.
RawMesh meshFromAssimpScene(const aiScene& scene, const std::string& path, AssimpFormat format);

}  // namespace vantage::io::detail
