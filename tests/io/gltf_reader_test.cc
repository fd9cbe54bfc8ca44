// glTF 2.0 through readMesh. The files in tests/data/gltf were written by two independent glTF
// writers (tests/data/gltf/README.md): obj2gltf (from three_boxes.obj, z up, converted to glTF's
// y up) and glTF Transform (quantized, Draco-compressed, and nodes.glb from mk_nodes.mjs). The
// expected coordinates are the OBJ's, or derived by hand from the transforms mk_nodes.mjs sets.

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/mesh_io.h"
#include "mesh_read_test.h"

namespace vantage::io {
namespace {

const std::string kGltf = std::string(VANTAGE_TEST_DATA_DIR) + "/gltf";

// True when p lies within tol of a triangle of m (on its plane, inside its edges).
bool onSurface(const Eigen::Vector3d& p, const TriangleMesh& m, double tol) {
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d a = m.vertices_m[t[0]].cast<double>(),
                          b = m.vertices_m[t[1]].cast<double>(),
                          c = m.vertices_m[t[2]].cast<double>();
    const Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() < 1e-12) continue;
    if (std::abs((p - a).dot(n.normalized())) > tol) continue;
    // Inside: p is on the inner side of every edge (within tol).
    bool inside = true;
    for (int k = 0; k < 3 && inside; ++k) {
      const Eigen::Vector3d u = m.vertices_m[t[k]].cast<double>(),
                            v = m.vertices_m[t[(k + 1) % 3]].cast<double>();
      inside = (v - u).cross(p - u).dot(n.normalized()) >= -tol * (v - u).norm();
    }
    if (inside) return true;
  }
  return false;
}
double area(const TriangleMesh& m) {
  double sum = 0;
  for (const auto& t : m.triangles)
    sum += 0.5 * (m.vertices_m[t[1]] - m.vertices_m[t[0]])
                     .cross(m.vertices_m[t[2]] - m.vertices_m[t[0]])
                     .cast<double>()
                     .norm();
  return sum;
}
// The same surface: equal areas, and every triangle's centroid of each mesh on the other (a
// writer may split a quad along the other diagonal, or order vertices and corners its own way).
void expectSameSurface(const TriangleMesh& a, const TriangleMesh& b, double tol) {
  EXPECT_NEAR(area(a), area(b), tol * area(b));
  for (const auto* pair : {&a, &b}) {
    const TriangleMesh& from = *pair;
    const TriangleMesh& to = pair == &a ? b : a;
    for (std::size_t t = 0; t < from.triangles.size(); ++t) {
      const auto& f = from.triangles[t];
      const Eigen::Vector3d centroid =
          (from.vertices_m[f[0]] + from.vertices_m[f[1]] + from.vertices_m[f[2]]).cast<double>() /
          3.0;
      EXPECT_TRUE(onSurface(centroid, to, tol))
          << "triangle " << t << " centroid " << centroid.transpose();
    }
  }
}

using GltfReader = test_support::MeshReadTest;

TEST_F(GltfReader, ObjToGltfGivesTheObjsTrianglesInEveryPackaging) {
  const TriangleMesh obj = readMesh(kGltf + "/three_boxes.obj");
  ASSERT_EQ(obj.triangles.size(), 36u);
  // Binary .glb, .gltf with a base64 data URI, .gltf with a separate .bin: y up in the file,
  // z up once read, the OBJ's surface (obj2gltf splits each quad along the other diagonal).
  for (const char* name :
       {"three_boxes.glb", "three_boxes_embedded.gltf", "separate/three_boxes.gltf"}) {
    SCOPED_TRACE(name);
    const TriangleMesh m = readMesh(kGltf + "/" + name);
    EXPECT_EQ(m.triangles.size(), 36u);
    expectSameSurface(m, obj, 1e-9);
    EXPECT_EQ(m.boundsMin(), Eigen::Vector3f(0, 0, 0));
    EXPECT_EQ(m.boundsMax(), Eigen::Vector3f(10, 12, 9));
  }
}

TEST_F(GltfReader, QuantizedPositionsGoThroughTheirNodeTransform) {
  // glTF Transform's quantize stores positions as normalised int16 and puts the dequantising
  // scale and offset in the node: 16 bits over 12 m are steps of 12 / 65534 m = 0.18 mm.
  const TriangleMesh m = readMesh(kGltf + "/three_boxes_quantized.glb");
  expectSameSurface(m, readMesh(kGltf + "/three_boxes.obj"), 1e-3);
  EXPECT_LT(m.boundsMin().cwiseAbs().maxCoeff(), 1e-3f);
  EXPECT_LT((m.boundsMax() - Eigen::Vector3f(10, 12, 9)).cwiseAbs().maxCoeff(), 1e-3f);
}

TEST_F(GltfReader, NodeTreeStripsFansAndSparseAccessors) {
  const TriangleMesh m = readMesh(kGltf + "/nodes.glb");
  // Scene order: parent (its child draws the strip), plain (the strip), fan.
  ASSERT_EQ(m.triangles.size(), 5u);
  ASSERT_EQ(m.vertices_m.size(), 4u + 4u + 6u);
  auto corner = [&](int t, int k) { return m.vertices_m[m.triangles[t][k]]; };
  // The child: q -> 2 q + (0, 0, 1), then +90 deg about y ((x, y, z) -> (z, y, -x)), then
  // + (10, 0, 0); then y up -> z up ((x, y, z) -> (x, -z, y)). q = (1, 0, 0): (2, 0, 1) ->
  // (1, 0, -2) -> (11, 0, -2) -> (11, 2, 0).
  const Eigen::Vector3f child[4] = {{11, 0, 0}, {11, 2, 0}, {11, 0, 2}, {11, 2, 2}};
  const Eigen::Vector3f plain[4] = {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}, {1, 0, 1}};
  for (int v = 0; v < 4; ++v) {
    EXPECT_LT((m.vertices_m[v] - child[v]).norm(), 1e-6f) << v;
    EXPECT_LT((m.vertices_m[4 + v] - plain[v]).norm(), 1e-6f) << v;
  }
  // A strip's second triangle covers vertices 1, 2, 3; its first two are swapped, (2, 1, 3), to
  // keep the first's winding (a rotation of the specification's (1, 3, 2)).
  EXPECT_EQ(m.triangles[0], Eigen::Vector3i(0, 1, 2));
  EXPECT_EQ(m.triangles[1], Eigen::Vector3i(2, 1, 3));
  EXPECT_EQ(m.triangles[2], Eigen::Vector3i(4, 5, 6));
  // The fan's positions are zero but for the sparse entries 2 -> (3, 0, 0) and 3 -> (0, 0, -3);
  // its indices (1, 2, 3) give one triangle.
  EXPECT_EQ(m.triangles[4], Eigen::Vector3i(9, 10, 11));
  EXPECT_EQ(corner(4, 0), Eigen::Vector3f(0, 0, 0));
  EXPECT_EQ(corner(4, 1), Eigen::Vector3f(3, 0, 0));
  EXPECT_EQ(corner(4, 2), Eigen::Vector3f(0, 3, 0));
}

TEST_F(GltfReader, GpuInstancesAreEachDrawn) {
  // instances_plain.glb draws one triangle from three nodes (translation, rotation, scale);
  // `gltf-transform instance` made instances.glb from it: one node with EXT_mesh_gpu_instancing
  // (TRANSLATION, ROTATION, SCALE accessors), which the extension's fallback would draw once.
  const TriangleMesh plain = readMesh(kGltf + "/instances_plain.glb");
  const TriangleMesh instanced = readMesh(kGltf + "/instances.glb");
  ASSERT_EQ(plain.triangles.size(), 3u);
  ASSERT_EQ(instanced.triangles.size(), 3u);
  ASSERT_EQ(instanced.vertices_m.size(), plain.vertices_m.size());
  for (std::size_t v = 0; v < plain.vertices_m.size(); ++v)
    EXPECT_LT((instanced.vertices_m[v] - plain.vertices_m[v]).norm(), 1e-6f) << v;
  // Node b by hand: (1, 0, 0) turned +90 deg about y is (0, 0, -1), + (5, 0, 0); z up: (5, 1, 0).
  EXPECT_LT((instanced.vertices_m[4] - Eigen::Vector3f(5, 1, 0)).norm(), 1e-6f);
  // Node c: (0, 1, 0) scaled by (2, 3, 1) is (0, 3, 0), + (0, 2, 5); z up: (0, -5, 5).
  EXPECT_LT((instanced.vertices_m[8] - Eigen::Vector3f(0, -5, 5)).norm(), 1e-6f);
}

TEST_F(GltfReader, MeshPlacementAppliesAfterTheTurnToZUp) {
  MeshPlacement placement;
  placement.scale = 0.5;
  placement.on_ground = true;
  Eigen::Vector3d moved;
  const TriangleMesh m = readMesh(kGltf + "/three_boxes.glb", placement, &moved);
  EXPECT_EQ(m.boundsMin(), Eigen::Vector3f(-2.5f, -3.0f, 0.0f));
  EXPECT_EQ(m.boundsMax(), Eigen::Vector3f(2.5f, 3.0f, 4.5f));
  EXPECT_EQ(moved, Eigen::Vector3d(-2.5, -3.0, 0.0));
}

TEST_F(GltfReader, DracoGoesThroughAssimp) {
  // glTF Transform's draco quantises positions to 14 bits over the 12 m extent: steps of
  // 12 / 16383 m = 0.73 mm, so within 0.4 mm of the OBJ.
  const TriangleMesh m = readMesh(kGltf + "/three_boxes_draco.glb");
  EXPECT_EQ(m.triangles.size(), 36u);
  expectSameSurface(m, readMesh(kGltf + "/three_boxes.obj"), 1e-3);
  EXPECT_LT(m.boundsMin().cwiseAbs().maxCoeff(), 1e-3f);
  EXPECT_LT((m.boundsMax() - Eigen::Vector3f(10, 12, 9)).cwiseAbs().maxCoeff(), 1e-3f);
  // Assimp misreads quantized positions and ignores instancing: Draco with either is refused.
  std::string glb = readFile(kGltf + "/three_boxes_draco.glb");
  const std::string used = "\"extensionsUsed\":[\"KHR_draco_mesh_compression\"]";
  const auto at = glb.find(used);
  ASSERT_NE(at, std::string::npos);
  std::string instanced = "\"extensionsUsed\":[\"EXT_mesh_gpu_instancing\"]";
  instanced.resize(used.size(), ' ');  // the JSON chunk keeps its length
  glb.replace(at, used.size(), instanced);
  const std::string both = write("both.glb", glb);
  EXPECT_EQ(errorOf(both),
            both + ": extensionsUsed: the file uses KHR_draco_mesh_compression with EXT_mesh_gpu_instancing: "
                   "Vantage reads Draco through Assimp, which misreads EXT_mesh_gpu_instancing (write the "
                   "file without Draco, e.g. gltf-transform copy)");
}

TEST_F(GltfReader, CompressedAndMalformedFilesAreNamed) {
  std::string compressed = readFile(kGltf + "/three_boxes_embedded.gltf");
  compressed.replace(compressed.find("\"asset\""), 7,
                     "\"extensionsRequired\": [\"EXT_meshopt_compression\"], \"asset\"");
  const std::string meshopt = write("meshopt.gltf", compressed);
  EXPECT_EQ(errorOf(meshopt),
            meshopt +
                ": extensionsRequired: the file needs EXT_meshopt_compression, which Vantage "
                "does not read (write the file uncompressed, e.g. gltf-transform copy)");

  const std::string glb = readFile(kGltf + "/three_boxes.glb");
  const std::string cut = write("cut.glb", glb.substr(0, glb.size() - 100));
  EXPECT_EQ(errorOf(cut),
            cut + ": truncated GLB: the header announces 1512 bytes, the file has 1412");
  const std::string foreign = write("foreign.glb", "solid cube\n");
  EXPECT_EQ(errorOf(foreign), foreign + ": not a binary glTF file (no \"glTF\" magic)");

  const std::string text = readFile(kGltf + "/three_boxes_embedded.gltf");
  auto edited = [&](const std::string& name, const std::string& from, const std::string& to) {
    return writeEdited(name, text, from, to);
  };
  const std::string v1 = edited("v1.gltf", "\"version\": \"2.0\"", "\"version\": \"1.0\"");
  EXPECT_EQ(errorOf(v1), v1 + ": asset.version: \"1.0\": only glTF 2.0 is read");
  const std::string count = edited("count.gltf", "\"count\": 24", "\"count\": 240");
  EXPECT_EQ(errorOf(count),
            count +
                ": accessors[0]: 240 elements of 12 bytes from byte 0 do not fit in their "
                "bufferView (288 bytes)");
  const std::string index = edited("index.gltf", "\"POSITION\": 0", "\"POSITION\": 7");
  EXPECT_EQ(errorOf(index),
            index + ": meshes[0].primitives[0].attributes.POSITION: 7 is not an integer in [0, 1]");
  const std::string json = write("broken.gltf", text.substr(0, text.size() / 2));
  EXPECT_NE(errorOf(json).find(json + ": the glTF JSON does not parse: "), std::string::npos)
      << errorOf(json);
  const std::string lines = edited("lines.gltf", "\"mode\": 4", "\"mode\": 1");
  EXPECT_EQ(
      errorOf(lines),
      lines + ": the default scene has no triangles (1 primitives of points or lines skipped)");
}

TEST_F(GltfReader, IndicesBeyondThePositionsAreNamed) {
  // obj2gltf's index buffer holds uint16 indices; a POSITION accessor of 20 of its 24 vertices
  // leaves indices 20-23 pointing past it.
  std::string s = readFile(kGltf + "/three_boxes_embedded.gltf");
  s.replace(s.find("\"count\": 24"), 11, "\"count\": 20");
  const std::string p = write("short.gltf", s);
  EXPECT_NE(errorOf(p).find(p + ": meshes[0].primitives[0].indices: index 2"), std::string::npos)
      << errorOf(p);
  EXPECT_NE(errorOf(p).find(", but POSITION has 20 vertices"), std::string::npos) << errorOf(p);
}

}  // namespace
}  // namespace vantage::io
