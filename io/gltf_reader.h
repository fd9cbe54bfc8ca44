#pragma once
// Internal to io/: the triangles of a glTF 2.0 file (.gltf with its buffers, or binary .glb), for
// readMesh. Only geometry is read: the default scene's node tree, each node's transform (matrix
// or translation, rotation, scale) applied to its mesh's triangle primitives (triangles, strips,
// fans; indexed or not; positions as floats or, with KHR_mesh_quantization, as normalised or
// plain integers; sparse accessors), once per instance with EXT_mesh_gpu_instancing. Materials,
// textures, animation, skins and morph targets are ignored (the rest pose is read). Hand-written
// because Assimp 5.2 reads KHR_mesh_quantization positions wrong and draws an instanced node
// once (docs/formats.md "Mesh input"); Draco-compressed files go to Assimp (io/assimp_reader.h).

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace vantage::io::detail {

// A mesh in double, as read (readMesh places it, then stores it as float).
struct RawMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
};

// glTF is y up and in metres by its specification: the result is turned to z up, (x, y, z) ->
// (x, -z, y), and not scaled. Empty when the file needs KHR_draco_mesh_compression (and neither
// of the two extensions above, which Assimp misreads): read it with Assimp. InputError naming the
// file and the JSON member (accessors[2].count, ...) for a malformed file, a buffer too short for
// its views, an index beyond the positions, another extension it requires that changes geometry
// (meshopt, or Draco with quantization or instancing), or a file without triangles.
std::optional<RawMesh> readGltf(const std::string& path);

}  // namespace vantage::io::detail
