#pragma once
// What each fuzz target does with one input (docs/fuzzing.md), shared by the libFuzzer targets
// (tests/fuzz/fuzz_*.cc) and by tests/io/fuzz_regression_test.cc, which replays saved inputs in
// ctest. Each run* function reads `bytes` as its parsers do and returns when the input was read,
// or throws vantage::Error when it was refused. Any other exception, a crash, a sanitizer report,
// a hang or a leak is a bug. `dir` is a scratch folder of the caller's own (files are written
// there under fixed names, so that inputs that name other files find the same ones).

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <assimp/scene.h>

#include "core/error.h"
#include "core/frame.h"
#include "core/voxel_grid.h"
#include "io/assimp_reader.h"
#include "io/atomic_file.h"
#include "io/config_io.h"
#include "io/flight_area_io.h"
#include "io/frame_io.h"
#include "io/geodetic.h"
#include "io/gltf_reader.h"
#include "io/map_io.h"
#include "io/mesh_io.h"
#include "io/pcd_io.h"
#include "io/plan_io.h"

namespace vantage::fuzz {

// A harness failure (not the parser's): std::logic_error, so that it is never taken for a refusal.
[[noreturn]] inline void harnessBug(const std::string& what) { throw std::logic_error(what); }

// Writes `bytes` to `path` (no fsync: scratch files).
inline std::string writeScratch(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) harnessBug("cannot write the scratch file " + path);
  return path;
}

// A fresh folder under the temporary directory ($TMPDIR or /tmp), made once per process and
// removed at exit.
inline const std::string& scratchFolder() {
  static const std::string dir = [] {
    std::string pattern = (std::filesystem::temp_directory_path() / "vantage-fuzz-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) harnessBug("cannot create a folder like " + pattern);
    return pattern;
  }();
  static const bool removed_at_exit = [] {
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    });
    return true;
  }();
  (void)removed_at_exit;
  return dir;
}

// ---------------------------------------------------------------- mission_yaml

// parseConfig (which validates it, naming the file and line); an accepted file must come back
// unchanged through configToYaml (run.yaml replays a run).
inline void runMissionYaml(const std::string& bytes) {
  const mission::Config config = io::parseConfig(bytes, "fuzz.yaml");
  const std::string written = io::configToYaml(config);
  std::string again;
  try {
    again = io::configToYaml(io::parseConfig(written, "fuzz.yaml (written back)"));
  } catch (const Error& e) {
    harnessBug(std::string("an accepted mission file does not read back once written: ") +
               e.what());
  }
  if (again != written) harnessBug("an accepted mission file changes when written and read back");
}

// ---------------------------------------------------------------- depth_frame

// The frame of the seeds: 6 x 4 pixels, a rotated pose, some no-returns.
inline DepthFrame seedDepthFrame() {
  DepthFrame f;
  f.width = 6;
  f.height = 4;
  f.fx_px = f.fy_px = 5.0;
  f.cx_px = 3.0;
  f.cy_px = 2.0;
  f.max_range_m = 20.0;
  f.T_world_camera = Eigen::Translation3d(1.0, -2.0, 3.0) *
                     Eigen::AngleAxisd(0.5, Eigen::Vector3d(0.0, 0.6, 0.8).normalized());
  for (int i = 0; i < f.width * f.height; ++i)
    f.depth_m.push_back(i % 5 == 0 ? 0.0f : 1.0f + 0.25f * i);
  return f;
}

inline const std::string& pngSignature() {
  static const std::string s("\x89PNG\r\n\x1a\n", 8);
  return s;
}

// An input that starts with the PNG signature is a depth PNG (readDepthPng). Otherwise it is a
// depth.json (readDepthFrame) followed, from the PNG signature on, by the depth.png it names;
// without one, the PNG of seedDepthFrame() is beside it.
inline void runDepthFrame(const std::string& bytes, const std::string& dir) {
  const std::string png = dir + "/depth.png";
  if (bytes.compare(0, pngSignature().size(), pngSignature()) == 0) {
    DepthFrame frame;
    io::readDepthPng(writeScratch(png, bytes), frame);
    if (frame.depth_m.size() != static_cast<std::size_t>(frame.width) * frame.height)
      harnessBug("readDepthPng returned a frame whose size disagrees with its depths");
    return;
  }
  static const std::string seed_png = [&] {
    io::writeDepthPng(dir + "/seed.png", seedDepthFrame());
    return io::readFile(dir + "/seed.png");
  }();
  const std::size_t at = bytes.find(pngSignature());
  writeScratch(png, at == std::string::npos ? seed_png : bytes.substr(at));
  const DepthFrame frame =
      io::readDepthFrame(writeScratch(dir + "/depth.json", bytes.substr(0, at)));
  io::depthFrameToCloud(frame);
}

// ---------------------------------------------------------------- mesh

// Assimp (STL, COLLADA, FBX, 3DS, Draco glTF) is third-party: fuzzed, it leaks within seconds
// (docs/fuzzing.md). The mesh target therefore runs Vantage's code only: its readers (PLY, OBJ,
// glTF) and what it does with a scene Assimp returns (detail::meshFromAssimpScene), on scenes
// made from the input by assimpScene() below.

// Reads the input's bytes in order; zeros past its end.
class ByteStream {
 public:
  explicit ByteStream(const std::string& b, std::size_t at = 0) : b_(b), at_(at) {}
  unsigned u8() { return at_ < b_.size() ? static_cast<unsigned char>(b_[at_++]) : 0u; }
  float f32() {
    unsigned char c[4];
    for (unsigned char& x : c) x = static_cast<unsigned char>(u8());
    float f;
    std::memcpy(&f, c, 4);
    return f;
  }

 private:
  const std::string& b_;
  std::size_t at_;
};

// A scene as Assimp's importers return one, from `bytes` from byte 1 on: the FBX settings
// (UpAxis ... UnitScaleFactor, each int32 or float) when byte 1 is odd; up to 3 meshes of up to
// 15 vertices (float x y z) and 15 faces of 0-4 indices (any value); a tree of 1-8 nodes, each
// under an earlier one, with a matrix or none and up to 2 mesh numbers (any value).
inline std::unique_ptr<aiScene> assimpScene(const std::string& bytes) {
  ByteStream in(bytes, 2);
  auto scene = std::make_unique<aiScene>();
  if (static_cast<unsigned char>(bytes.size() > 1 ? bytes[1] : 0) & 1u) {
    static const char* const kKeys[] = {"UpAxis",        "UpAxisSign", "FrontAxis",      "FrontAxisSign",
                                        "CoordAxis", "CoordAxisSign", "UnitScaleFactor"};
    scene->mMetaData = aiMetadata::Alloc(7);
    for (unsigned k = 0; k < 7; ++k) {
      if (in.u8() & 1u)
        scene->mMetaData->Set(k, kKeys[k], in.f32());
      else
        scene->mMetaData->Set(k, kKeys[k], static_cast<std::int32_t>(static_cast<signed char>(in.u8())));
    }
  }
  scene->mNumMeshes = in.u8() % 4;
  scene->mMeshes = new aiMesh*[scene->mNumMeshes];
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    aiMesh* mesh = scene->mMeshes[m] = new aiMesh;
    mesh->mNumVertices = in.u8() % 16;
    mesh->mVertices = new aiVector3D[mesh->mNumVertices];
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const float x = in.f32(), y = in.f32(), z = in.f32();
      mesh->mVertices[v] = aiVector3D(x, y, z);
    }
    mesh->mNumFaces = in.u8() % 16;
    mesh->mFaces = new aiFace[mesh->mNumFaces];
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      aiFace& face = mesh->mFaces[f];
      face.mNumIndices = in.u8() % 5;
      face.mIndices = new unsigned[face.mNumIndices];
      for (unsigned j = 0; j < face.mNumIndices; ++j) face.mIndices[j] = in.u8();
    }
  }
  const unsigned n = 1 + in.u8() % 8;
  std::vector<aiNode*> nodes;
  std::vector<std::vector<aiNode*>> children(n);
  for (unsigned k = 0; k < n; ++k) {
    aiNode* node = new aiNode;
    if (k > 0) children[in.u8() % k].push_back(node);
    if (in.u8() & 1u)
      for (unsigned r = 0; r < 4; ++r)
        for (unsigned c = 0; c < 4; ++c) node->mTransformation[r][c] = in.f32();
    node->mNumMeshes = in.u8() % 3;
    node->mMeshes = new unsigned[node->mNumMeshes];
    for (unsigned j = 0; j < node->mNumMeshes; ++j) node->mMeshes[j] = in.u8();
    nodes.push_back(node);
  }
  for (unsigned k = 0; k < n; ++k) {
    nodes[k]->mNumChildren = static_cast<unsigned>(children[k].size());
    nodes[k]->mChildren = new aiNode*[children[k].size()];
    for (std::size_t j = 0; j < children[k].size(); ++j) {
      nodes[k]->mChildren[j] = children[k][j];
      children[k][j]->mParent = nodes[k];
    }
  }
  scene->mRootNode = nodes[0];
  return scene;
}

inline void checkMesh(const std::vector<Eigen::Vector3i>& triangles, std::size_t vertices, const char* who) {
  for (const Eigen::Vector3i& t : triangles)
    for (int j = 0; j < 3; ++j)
      if (t[j] < 0 || static_cast<std::size_t>(t[j]) >= vertices)
        harnessBug(std::string(who) + " returned a triangle with a vertex index out of range");
}

// The first byte picks what reads the rest: 'p' PLY, 'o' OBJ (readMesh, placed on the ground),
// 'g' glTF, 'b' GLB (detail::readGltf; one that needs Draco stops before Assimp), 'a' a scene as Assimp returns one
// (assimpScene; the next byte modulo 5 picks the format whose frame it is read in: STL,
// COLLADA, 3DS, FBX, glTF). Any other byte: its value modulo 5 in that order.
inline void runMesh(const std::string& bytes, const std::string& dir) {
  if (bytes.empty()) return;
  static const char* const kExtensions[] = {".ply", ".obj", ".gltf", ".glb"};
  const std::string kLetters = "pogba";
  std::size_t format = kLetters.find(bytes[0]);
  if (format == std::string::npos) format = static_cast<unsigned char>(bytes[0]) % 5;
  if (format == 4) {
    const std::unique_ptr<aiScene> scene = assimpScene(bytes);
    const auto frame =
        static_cast<io::detail::AssimpFormat>(bytes.size() > 1 ? static_cast<unsigned char>(bytes[1]) % 5 : 0);
    const io::detail::RawMesh mesh = io::detail::meshFromAssimpScene(*scene, dir + "/m.scene", frame);
    checkMesh(mesh.triangles, mesh.vertices.size(), "meshFromAssimpScene");
    for (const Eigen::Vector3d& v : mesh.vertices)
      if (!v.allFinite()) harnessBug("meshFromAssimpScene returned a non-finite vertex");
    return;
  }
  const std::string path = writeScratch(dir + "/m" + kExtensions[format], bytes.substr(1));
  if (format >= 2) {  // glTF by Vantage's reader alone: one that needs Draco stops before Assimp
    if (const std::optional<io::detail::RawMesh> mesh = io::detail::readGltf(path))
      checkMesh(mesh->triangles, mesh->vertices.size(), "readGltf");
    return;
  }
  io::MeshPlacement placement;
  placement.on_ground = true;
  const TriangleMesh mesh = io::readMesh(path, placement);
  checkMesh(mesh.triangles, mesh.vertices_m.size(), "readMesh");
}

// ---------------------------------------------------------------- point_cloud

// An input that starts with "ply" is a PLY cloud (readPointCloudPly), any other a PCD file.
inline void runPointCloud(const std::string& bytes, const std::string& dir) {
  const bool ply = bytes.compare(0, 3, "ply") == 0;
  const std::string path = writeScratch(dir + (ply ? "/c.ply" : "/c.pcd"), bytes);
  const PointCloudFrame cloud = ply ? io::readPointCloudPly(path) : io::readPointCloudPcd(path);
  if (!cloud.origin_m.allFinite()) harnessBug("a cloud was read with a non-finite origin");
}

// ---------------------------------------------------------------- map

// The input is <dir>/m.vmap for loadMap. An accepted map must survive saveMap + loadMap
// unchanged (map_io.h promises it bit for bit).
inline void runMap(const std::string& bytes, const std::string& dir) {
  const VoxelGrid grid = io::loadMap(writeScratch(dir + "/m.vmap", bytes));
  std::error_code ec;
  for (const char* name : {"/r.vmap", "/r.ot", "/r.prev.vmap", "/r.prev.ot"})
    std::filesystem::remove(dir + name, ec);
  io::saveMap(grid, dir + "/r");
  bool same = false;
  try {
    same = io::loadMap(dir + "/r") == grid;
  } catch (const Error& e) {
    harnessBug(std::string("an accepted map does not load once saved again: ") + e.what());
  }
  if (!same) harnessBug("an accepted map changes when saved and loaded again");
}

// ---------------------------------------------------------------- flight_area

// An input that starts with "PK" is a KMZ archive (readPolygonFile on <dir>/f.kmz). Any other is
// given in turn to every text reader of flight areas (KML, GeoJSON, QGroundControl .plan, Mission
// Planner .poly, the inline list) and of mission files (Vantage's plan.json); each polygon read
// goes through polygonToLocal (validatePolygon) and boxFromPolygon at a home on its first vertex,
// as the commands do. A refusal by one reader does not stop the others; when every reader refuses
// the input, the last refusal is rethrown.
inline void runFlightArea(const std::string& bytes, const std::string& dir) {
  auto toLocal = [](const std::vector<io::LatLon>& polygon, const std::string& origin) {
    if (polygon.empty()) return;
    const io::GeodeticFrame frame(polygon[0].latitude_deg, polygon[0].longitude_deg, 0.0);
    io::boxFromPolygon(io::polygonToLocal(polygon, frame, origin), 0.0, 30.0);
  };
  if (bytes.compare(0, 2, "PK") == 0) {
    const std::string path = writeScratch(dir + "/f.kmz", bytes);
    toLocal(io::readPolygonFile(path), path);
    return;
  }
  using Reader = std::vector<io::LatLon> (*)(const std::string&, const std::string&);
  const std::pair<Reader, const char*> readers[] = {{io::parseKmlPolygon, "fuzz.kml"},
                                                    {io::parseGeoJsonPolygon, "fuzz.geojson"},
                                                    {io::parseQgcPlanArea, "fuzz.plan"},
                                                    {io::parseMissionPlannerPoly, "fuzz.poly"},
                                                    {io::parseLatLonList, "fuzz area"}};
  std::string refused;
  bool accepted = false;
  for (const auto& [read, origin] : readers) {
    try {
      toLocal(read(bytes, origin), origin);
      accepted = true;
    } catch (const Error& e) {
      refused = e.what();
    }
  }
  try {
    io::parsePlanJson(bytes, "fuzz/plan.json");
    accepted = true;
  } catch (const Error& e) {
    refused = e.what();
  }
  if (!accepted) throw InputError(refused);
}

// ---------------------------------------------------------------- the table

struct Target {
  const char* name;  // tests/fuzz/fuzz_<name>.cc, tests/fuzz/corpus/<name>/
  std::function<void(const std::string& bytes, const std::string& dir)> run;
};

inline const std::vector<Target>& targets() {
  static const std::vector<Target> all = {
      {"mission_yaml", [](const std::string& b, const std::string&) { runMissionYaml(b); }},
      {"depth_frame", runDepthFrame},
      {"mesh", runMesh},
      {"point_cloud", runPointCloud},
      {"map", runMap},
      {"flight_area", runFlightArea},
  };
  return all;
}

}  // namespace vantage::fuzz
