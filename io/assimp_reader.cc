#include "io/assimp_reader.h"

#include <cmath>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <limits>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "core/check.h"
#include "core/error.h"

namespace vantage::io::detail {
namespace {

const char* formatName(AssimpFormat f) {
  switch (f) {
    case AssimpFormat::Stl: return "STL";
    case AssimpFormat::Collada: return "COLLADA";
    case AssimpFormat::ThreeDs: return "3DS";
    case AssimpFormat::Fbx: return "FBX";
    case AssimpFormat::Gltf: return "glTF";
  }
  return "";
}

// The extension Assimp picks its importer by, for a file read from memory.
const char* formatHint(AssimpFormat f) {
  switch (f) {
    case AssimpFormat::Stl: return "stl";
    case AssimpFormat::Collada: return "dae";
    case AssimpFormat::ThreeDs: return "3ds";
    case AssimpFormat::Fbx: return "fbx";
    case AssimpFormat::Gltf: return "gltf";
  }
  return "";
}

Eigen::Matrix4d toEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d e;
  for (unsigned r = 0; r < 4; ++r)
    for (unsigned c = 0; c < 4; ++c) e(r, c) = static_cast<double>(m[r][c]);
  return e;
}

// A number of the scene's metadata (FBX GlobalSettings), whatever type Assimp stored it as.
bool metadataNumber(const aiScene& scene, const char* key, double& out) {
  const aiMetadata* md = scene.mMetaData;
  if (md == nullptr) return false;
  for (unsigned k = 0; k < md->mNumProperties; ++k) {
    if (md->mKeys[k] != aiString(key) || md->mValues[k].mData == nullptr) continue;
    const void* d = md->mValues[k].mData;
    switch (md->mValues[k].mType) {
      case AI_INT32: out = *static_cast<const std::int32_t*>(d); return true;
      case AI_UINT64: out = static_cast<double>(*static_cast<const std::uint64_t*>(d)); return true;
      case AI_FLOAT: out = *static_cast<const float*>(d); return true;
      case AI_DOUBLE: out = *static_cast<const double*>(d); return true;
      default: return false;
    }
  }
  return false;
}

// FBX: file coordinates to metres, z up. The file's axis system names which of its axes is up,
// which is front (towards the viewer) and which is right (CoordAxis), each with a sign; Vantage's
// x is right, y is away from the viewer (-front), z is up. UnitScaleFactor is centimetres per
// file unit.
Eigen::Matrix4d fbxToWorld(const std::string& path, const aiScene& scene) {
  double up = 1, up_sign = 1, front = 2, front_sign = 1, coord = 0, coord_sign = 1, unit_cm = 1;
  metadataNumber(scene, "UpAxis", up);
  metadataNumber(scene, "UpAxisSign", up_sign);
  metadataNumber(scene, "FrontAxis", front);
  metadataNumber(scene, "FrontAxisSign", front_sign);
  metadataNumber(scene, "CoordAxis", coord);
  metadataNumber(scene, "CoordAxisSign", coord_sign);
  metadataNumber(scene, "UnitScaleFactor", unit_cm);
  const std::string where = path + ": FBX GlobalSettings: ";
  auto axis = [&](const char* name, double v) {
    if (!(v == 0 || v == 1 || v == 2))
      throw InputError(where + name + " = " + formatValue(v) + ": must be 0 (x), 1 (y) or 2 (z)");
    return static_cast<int>(v);
  };
  auto sign = [&](const char* name, double v) {
    if (!(v == 1 || v == -1)) throw InputError(where + name + " = " + formatValue(v) + ": must be 1 or -1");
    return v;
  };
  const int u = axis("UpAxis", up), f = axis("FrontAxis", front), c = axis("CoordAxis", coord);
  if (u == f || u == c || f == c)
    throw InputError(where + "UpAxis " + std::to_string(u) + ", FrontAxis " + std::to_string(f) +
                     " and CoordAxis " + std::to_string(c) + ": must be three different axes");
  if (!(std::isfinite(unit_cm) && unit_cm > 0))
    throw InputError(where + "UnitScaleFactor = " + formatValue(unit_cm) +
                     ": must be a finite number > 0 (centimetres per file unit)");
  const double m = unit_cm * 0.01;
  Eigen::Matrix4d t = Eigen::Matrix4d::Zero();
  t(0, c) = sign("CoordAxisSign", coord_sign) * m;
  t(1, f) = -sign("FrontAxisSign", front_sign) * m;
  t(2, u) = sign("UpAxisSign", up_sign) * m;
  t(3, 3) = 1;
  return t;
}

// y up -> z up: (x, y, z) -> (x, -z, y), +90 deg about x.
Eigen::Matrix4d yUpToZUp() {
  Eigen::Matrix4d t;
  t << 1, 0, 0, 0,  //
      0, 0, -1, 0,  //
      0, 1, 0, 0,   //
      0, 0, 0, 1;
  return t;
}

// Assimp's error text with the name it gives a file read from memory replaced by the file's.
std::string assimpReason(const std::string& error, const std::string& path, AssimpFormat format) {
  std::string text = error.empty() ? "no reason given" : error;
  const std::string magic = std::string("$$$___magic___$$$.") + formatHint(format);
  const std::string name = std::filesystem::path(path).filename().string();
  for (std::size_t at = text.find(magic); at != std::string::npos; at = text.find(magic, at + name.size()))
    text.replace(at, magic.size(), name);
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

}  // namespace

RawMesh readWithAssimp(const std::string& path, const std::string& bytes, AssimpFormat format) {
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_NO_SKELETON_MESHES, true);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, false);
  for (const char* key : {AI_CONFIG_IMPORT_FBX_READ_MATERIALS, AI_CONFIG_IMPORT_FBX_READ_TEXTURES,
                          AI_CONFIG_IMPORT_FBX_READ_CAMERAS, AI_CONFIG_IMPORT_FBX_READ_LIGHTS,
                          AI_CONFIG_IMPORT_FBX_READ_ANIMATIONS, AI_CONFIG_IMPORT_FBX_READ_WEIGHTS,
                          AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS})
    importer.SetPropertyBool(key, false);
  // Triangulate only; points and lines are skipped below. Nothing that moves, merges or invents
  // geometry (no PreTransformVertices: the node tree is walked below, in double; no
  // SortByPType: it refuses a mesh without faces instead of leaving it empty).
  const unsigned flags = aiProcess_Triangulate;
  const aiScene* scene = nullptr;
  try {
    scene = format == AssimpFormat::Gltf
                ? importer.ReadFile(path, flags)
                : importer.ReadFileFromMemory(bytes.data(), bytes.size(), flags, formatHint(format));
  } catch (const std::exception& e) {
    throw InputError(path + ": cannot read it as " + formatName(format) + " (Assimp: " + e.what() + ")");
  }
  if (scene == nullptr)
    throw InputError(path + ": cannot read it as " + formatName(format) + " (Assimp: " +
                     assimpReason(importer.GetErrorString(), path, format) + ")");
  return meshFromAssimpScene(*scene, path, format);
}

RawMesh meshFromAssimpScene(const aiScene& scene, const std::string& path, AssimpFormat format) {
  Eigen::Matrix4d to_world = Eigen::Matrix4d::Identity();
  if (format == AssimpFormat::Fbx) to_world = fbxToWorld(path, scene);
  if (format == AssimpFormat::Collada || format == AssimpFormat::ThreeDs || format == AssimpFormat::Gltf)
    to_world = yUpToZUp();

  // The nodes with their world transforms, then room for all their meshes at once.
  std::vector<std::pair<const aiNode*, Eigen::Matrix4d>> nodes, stack;
  if (scene.mRootNode != nullptr) stack.emplace_back(scene.mRootNode, to_world);
  std::size_t vertices = 0, faces = 0;
  while (!stack.empty()) {
    const auto [node, parent] = stack.back();
    stack.pop_back();
    nodes.emplace_back(node, parent * toEigen(node->mTransformation));
    for (unsigned k = 0; k < node->mNumMeshes; ++k)
      if (node->mMeshes[k] < scene.mNumMeshes && scene.mMeshes[node->mMeshes[k]] != nullptr) {
        vertices += scene.mMeshes[node->mMeshes[k]]->mNumVertices;
        faces += scene.mMeshes[node->mMeshes[k]]->mNumFaces;
      }
    for (unsigned c = node->mNumChildren; c-- > 0;)
      if (node->mChildren[c] != nullptr) stack.emplace_back(node->mChildren[c], nodes.back().second);
  }
  if (vertices > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw InputError(path + ": the meshes exceed 2^31 vertices");
  RawMesh out;
  out.vertices.reserve(vertices);
  out.triangles.reserve(faces);
  for (const auto& [node, world] : nodes) {
    for (unsigned k = 0; k < node->mNumMeshes; ++k) {
      const unsigned m = node->mMeshes[k];
      if (m >= scene.mNumMeshes || scene.mMeshes[m] == nullptr) continue;
      const aiMesh& mesh = *scene.mMeshes[m];
      if (mesh.mVertices == nullptr || mesh.mFaces == nullptr) continue;
      const auto base = static_cast<std::int64_t>(out.vertices.size());
      for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
        const aiVector3D& p = mesh.mVertices[v];
        out.vertices.push_back((world * Eigen::Vector4d(p.x, p.y, p.z, 1.0)).head<3>());
      }
      for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
        const aiFace& face = mesh.mFaces[f];
        if (face.mNumIndices != 3 || face.mIndices == nullptr) continue;  // a point or a line
        Eigen::Vector3i t;
        for (int j = 0; j < 3; ++j) {
          const unsigned i = face.mIndices[j];
          if (i >= mesh.mNumVertices)
            throw InputError(path + ": mesh " + std::to_string(m) + " face " + std::to_string(f) +
                             " uses vertex index " + std::to_string(i) + ", but the mesh has " +
                             std::to_string(mesh.mNumVertices) + " vertices");
          t[j] = static_cast<int>(base + i);
        }
        for (int j = 0; j < 3; ++j)
          if (!out.vertices[static_cast<std::size_t>(t[j])].allFinite())
            throw InputError(path + ": triangle " + std::to_string(out.triangles.size()) +
                             " has a non-finite coordinate");
        out.triangles.push_back(t);
      }
      for (unsigned v = 0; v < mesh.mNumVertices; ++v)  // one no triangle uses
        if (!out.vertices[static_cast<std::size_t>(base) + v].allFinite())
          throw InputError(path + ": mesh " + std::to_string(m) + " vertex " + std::to_string(v) +
                           " has a non-finite coordinate");
    }
  }
  if (out.triangles.empty()) throw InputError(path + ": the mesh has no triangles");
  return out;
}

}  // namespace vantage::io::detail
