// What Assimp 5.2 (Debian 12) gets wrong where Vantage keeps its own readers (PLY, OBJ, glTF;
// docs/formats.md "Mesh input"): each test reads one file with Assimp directly and with readMesh.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Core>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>

#include "input_error_test.h"
#include "io/assimp_reader.h"
#include "io/mesh_io.h"
#include "mesh_read_test.h"

namespace vantage::io {
namespace {

const std::string kData = VANTAGE_TEST_DATA_DIR;

using AssimpFindings = test_support::MeshReadTest;

// Assimp's vertices (placed by PreTransformVertices) and triangles, or an empty result with
// `error` set.
struct AssimpMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::size_t triangles = 0;
  std::string error;
  Eigen::Vector3d lo() const {
    Eigen::Vector3d l = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    for (const auto& v : vertices) l = l.cwiseMin(v);
    return l;
  }
  Eigen::Vector3d hi() const {
    Eigen::Vector3d h = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
    for (const auto& v : vertices) h = h.cwiseMax(v);
    return h;
  }
};

AssimpMesh readWithAssimp(const std::string& path) {
  Assimp::Importer importer;
  const aiScene* s = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_PreTransformVertices);
  AssimpMesh out;
  if (s == nullptr) {
    out.error = importer.GetErrorString();
    return out;
  }
  for (unsigned m = 0; m < s->mNumMeshes; ++m) {
    const aiMesh& mesh = *s->mMeshes[m];
    for (unsigned v = 0; v < mesh.mNumVertices; ++v)
      out.vertices.emplace_back(mesh.mVertices[v].x, mesh.mVertices[v].y, mesh.mVertices[v].z);
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) out.triangles += mesh.mFaces[f].mNumIndices == 3;
  }
  return out;
}

// A box 1.234 x 2.345 x 3 m whose corner is at (512345.678, 5612345.678, 100) m: UTM 32U, as a
// photogrammetry tool writes it.
const double kX = 512345.678, kY = 5612345.678, kZ = 100.0, kDx = 1.234, kDy = 2.345, kDz = 3.0;

std::string utmBoxObj() {
  std::string obj;
  for (int c = 0; c < 8; ++c) {
    char line[128];
    std::snprintf(line, sizeof line, "v %.3f %.3f %.3f\n", kX + ((c & 1) ? kDx : 0), kY + ((c & 2) ? kDy : 0),
                  kZ + ((c & 4) ? kDz : 0));
    obj += line;
  }
  return obj + "f 1 2 4 3\nf 5 6 8 7\nf 1 2 6 5\nf 3 4 8 7\nf 1 3 7 5\nf 2 4 8 6\n";
}

std::string utmBoxPly() {
  std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 8\nproperty double x\nproperty double y\nproperty double z\n"
      "element face 6\nproperty list uchar int vertex_indices\nend_header\n";
  for (int c = 0; c < 8; ++c) {
    char line[128];
    std::snprintf(line, sizeof line, "%.3f %.3f %.3f\n", kX + ((c & 1) ? kDx : 0), kY + ((c & 2) ? kDy : 0),
                  kZ + ((c & 4) ? kDz : 0));
    ply += line;
  }
  return ply + "4 0 1 3 2\n4 4 5 7 6\n4 0 1 5 4\n4 2 3 7 6\n4 0 2 6 4\n4 1 3 7 5\n";
}

// Assimp holds coordinates in float (ASSIMP_DOUBLE_PRECISION is off): from 2^22 m on, floats are
// 0.5 m apart, so the box's y extent, 5612345.678 to 5612348.023, becomes 5612345.5 to
// 5612348.0: 2.5 m instead of 2.345. readMesh reads PLY and OBJ in double and moves the box to
// the ground before storing float.
TEST_F(AssimpFindings, ObjAndPlyInUtmLoseDetailInAssimpsFloat) {
  MeshPlacement ground;
  ground.on_ground = true;
  for (const std::string& path : {write("utm.obj", utmBoxObj()), write("utm.ply", utmBoxPly())}) {
    SCOPED_TRACE(path);
    const AssimpMesh theirs = readWithAssimp(path);
    ASSERT_EQ(theirs.error, "");
    EXPECT_EQ(theirs.lo().y(), 5612345.5);
    EXPECT_EQ(theirs.hi().y(), 5612348.0);
    EXPECT_EQ(theirs.lo().x(), 512345.6875);  // 1/16 m apart from 2^19 m on
    const TriangleMesh ours = readMesh(path, ground);
    const Eigen::Vector3f extent = ours.boundsMax() - ours.boundsMin();
    EXPECT_NEAR(extent.x(), kDx, 1e-6);
    EXPECT_NEAR(extent.y(), kDy, 1e-6);
    EXPECT_NEAR(extent.z(), kDz, 1e-6);
  }
}

// Assimp's PLY reader never returns for a header without end_header (it loops): the child
// process below is still reading after 2 s. readMesh refuses it at once.
TEST_F(AssimpFindings, PlyWithoutEndHeaderHangsAssimp) {
  const std::string path =
      write("noend.ply", "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n");
  EXPECT_EQ(errorOf(path), path + ": PLY header has no end_header line (truncated file?)");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    Assimp::Importer importer;
    importer.ReadFile(path, 0);
    ::_exit(0);
  }
  int status = 0;
  pid_t done = 0;
  for (int k = 0; k < 20 && done == 0; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    done = ::waitpid(child, &status, WNOHANG);
  }
  EXPECT_EQ(done, 0) << "Assimp returned: the hang is fixed; PLY could go through Assimp";
  if (done == 0) {
    ::kill(child, SIGKILL);
    ::waitpid(child, &status, 0);
  }
}

// A truncated ascii PLY: the last face lists 2 of its 3 indices. Assimp returns two triangles
// made of whatever it found; readMesh refuses the file.
TEST_F(AssimpFindings, TruncatedAsciiPlyIsAcceptedByAssimp) {
  const std::string path = write(
      "cut.ply",
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1\n");
  const AssimpMesh theirs = readWithAssimp(path);
  EXPECT_EQ(theirs.error, "");
  EXPECT_GT(theirs.triangles, 0u);
  EXPECT_EQ(errorOf(path), path + ": truncated: the file ends inside element face 0");
}

// KHR_mesh_quantization (int16 normalised positions): Assimp takes the integers' bytes for
// floats; its coordinates are nowhere near the 10 x 12 x 9 m boxes readMesh finds.
TEST_F(AssimpFindings, QuantizedGltfPositionsAreMisreadByAssimp) {
  const std::string path = kData + "/gltf/three_boxes_quantized.glb";
  const AssimpMesh theirs = readWithAssimp(path);
  ASSERT_EQ(theirs.error, "");
  EXPECT_GT((theirs.hi() - theirs.lo()).maxCoeff(), 1e6);
  const TriangleMesh ours = readMesh(path);
  EXPECT_LT((ours.boundsMax() - ours.boundsMin() - Eigen::Vector3f(10, 12, 9)).cwiseAbs().maxCoeff(), 1e-3f);
}

// EXT_mesh_gpu_instancing: one node draws its triangle three times; Assimp draws it once.
TEST_F(AssimpFindings, GpuInstancesAreDrawnOnceByAssimp) {
  const std::string path = kData + "/gltf/instances.glb";
  const AssimpMesh theirs = readWithAssimp(path);
  ASSERT_EQ(theirs.error, "");
  EXPECT_EQ(theirs.triangles, 1u);
  EXPECT_EQ(readMesh(path).triangles.size(), 3u);
}

// A scene as Assimp returns one: one mesh of 4 vertices (x = 0, 1, 2, 3 on the x axis, or `nan`
// at vertex `bad`), faces (0 1 2) and `second`; a root node with a child translated by (0, 0, 5)
// that draws mesh 0, and mesh 7, which the scene does not have.
std::unique_ptr<aiScene> scene(int bad, std::vector<unsigned> second) {
  auto s = std::make_unique<aiScene>();
  s->mNumMeshes = 1;
  s->mMeshes = new aiMesh*[1];
  aiMesh* mesh = s->mMeshes[0] = new aiMesh;
  mesh->mNumVertices = 4;
  mesh->mVertices = new aiVector3D[4];
  for (int v = 0; v < 4; ++v)
    mesh->mVertices[v] = aiVector3D(v == bad ? std::numeric_limits<float>::quiet_NaN() : static_cast<float>(v), v % 2, 0);
  mesh->mNumFaces = 2;
  mesh->mFaces = new aiFace[2];
  for (unsigned f = 0; f < 2; ++f) {
    const std::vector<unsigned> idx = f == 0 ? std::vector<unsigned>{0, 1, 2} : second;
    mesh->mFaces[f].mNumIndices = static_cast<unsigned>(idx.size());
    mesh->mFaces[f].mIndices = new unsigned[idx.size()];
    for (std::size_t j = 0; j < idx.size(); ++j) mesh->mFaces[f].mIndices[j] = idx[j];
  }
  s->mRootNode = new aiNode;
  aiNode* child = new aiNode;
  child->mTransformation = aiMatrix4x4(1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 5, 0, 0, 0, 1);
  child->mNumMeshes = 2;
  child->mMeshes = new unsigned[2]{0, 7};
  child->mParent = s->mRootNode;
  s->mRootNode->mNumChildren = 1;
  s->mRootNode->mChildren = new aiNode*[1]{child};
  return s;
}

TEST(AssimpScene, ValidatedAndPlacedByVantage) {
  using detail::AssimpFormat;
  using detail::meshFromAssimpScene;
  // The line (1 3) is skipped; STL's frame is the file's: vertex 2 is (2, 0, 0) + (0, 0, 5).
  detail::RawMesh m = meshFromAssimpScene(*scene(-1, {1, 3}), "s", AssimpFormat::Stl);
  ASSERT_EQ(m.triangles.size(), 1u);
  EXPECT_EQ(m.vertices[2], Eigen::Vector3d(2, 0, 5));
  // COLLADA's frame is y up (Assimp's): (x, y, z) -> (x, -z, y), vertex 1 (1, 1, 5) -> (1, -5, 1).
  m = meshFromAssimpScene(*scene(-1, {1, 2, 3}), "s", AssimpFormat::Collada);
  ASSERT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(m.vertices[1], Eigen::Vector3d(1, -5, 1));
  using test_support::inputErrorOf;
  EXPECT_EQ(inputErrorOf([] { meshFromAssimpScene(*scene(-1, {1, 2, 7}), "s", AssimpFormat::Stl); }),
            "s: mesh 0 face 1 uses vertex index 7, but the mesh has 4 vertices");
  EXPECT_EQ(inputErrorOf([] { meshFromAssimpScene(*scene(1, {1, 3}), "s", AssimpFormat::Stl); }),
            "s: triangle 0 has a non-finite coordinate");
  // A vertex no triangle uses (found by the mesh fuzz target: readMesh would have called it
  // "beyond float range after scaling").
  EXPECT_EQ(inputErrorOf([] { meshFromAssimpScene(*scene(3, {1, 3}), "s", AssimpFormat::Stl); }),
            "s: mesh 0 vertex 3 has a non-finite coordinate");
  // FBX without GlobalSettings: FBX's defaults, y up (front +z), 1 cm a unit: (2, 0, 5) ->
  // (0.02, -0.05, 0).
  m = meshFromAssimpScene(*scene(-1, {1, 3}), "s", AssimpFormat::Fbx);
  EXPECT_LT((m.vertices[2] - Eigen::Vector3d(0.02, -0.05, 0)).norm(), 1e-12);
  EXPECT_EQ(inputErrorOf([] { meshFromAssimpScene(aiScene(), "s", AssimpFormat::Stl); }),
            "s: the mesh has no triangles");
}

}  // namespace
}  // namespace vantage::io
