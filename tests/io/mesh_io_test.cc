#include "io/mesh_io.h"

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/error.h"
#include "mesh_read_test.h"

namespace vantage::io {
namespace {

namespace fs = std::filesystem;

const std::string kData = VANTAGE_TEST_DATA_DIR;

using MeshIoTest = test_support::MeshReadTest;

double area(const TriangleMesh& m) {
  double a = 0;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d p = m.vertices_m[t.x()].cast<double>(), q = m.vertices_m[t.y()].cast<double>(),
                          r = m.vertices_m[t.z()].cast<double>();
    a += 0.5 * (q - p).cross(r - p).norm();
  }
  return a;
}

const float kCube[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
const int kQuads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};

template <class T>
void put(std::string& out, T v, bool big_endian) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big_endian)
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  out.append(reinterpret_cast<const char*>(b), sizeof(T));
}

// The unit cube as binary PLY with extra properties of several types around x y z (double).
std::string binaryCubePly(bool big_endian) {
  std::string s = std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
                  " 1.0\ncomment made by mesh_io_test\nelement vertex 8\nproperty uchar red\n"
                  "property double x\nproperty double y\nproperty double z\nproperty short extra\n"
                  "element face 6\nproperty uint flags\nproperty list uchar uint vertex_indices\n"
                  "element edge 1\nproperty int a\nproperty int b\nend_header\n";
  for (const auto& v : kCube) {
    put<std::uint8_t>(s, 200, big_endian);
    for (float c : v) put<double>(s, c, big_endian);
    put<std::int16_t>(s, -7, big_endian);
  }
  for (const auto& q : kQuads) {
    put<std::uint32_t>(s, 0xDEADBEEF, big_endian);
    put<std::uint8_t>(s, 4, big_endian);
    for (int i : q) put<std::uint32_t>(s, static_cast<std::uint32_t>(i), big_endian);
  }
  put<std::int32_t>(s, 0, big_endian);
  put<std::int32_t>(s, 1, big_endian);
  return s;
}

std::string binaryCubeStl(std::uint32_t announced, int written) {
  std::string s(80, ' ');
  put<std::uint32_t>(s, announced, false);
  int t = 0;
  for (const auto& q : kQuads) {
    const int tris[2][3] = {{q[0], q[1], q[2]}, {q[0], q[2], q[3]}};
    for (const auto& tri : tris) {
      if (t++ >= written) break;
      for (int k = 0; k < 3; ++k) put<float>(s, 0.0f, false);
      for (int k = 0; k < 3; ++k)
        for (int a = 0; a < 3; ++a) put<float>(s, kCube[tri[k]][a], false);
      put<std::uint16_t>(s, 0, false);
    }
  }
  return s;
}

void expectUnitCube(const TriangleMesh& m, std::size_t vertices) {
  EXPECT_EQ(m.vertices_m.size(), vertices);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_NEAR(area(m), 6.0, 1e-6);
  EXPECT_TRUE(m.boundsMin().isApprox(Eigen::Vector3f(0, 0, 0)));
  EXPECT_TRUE(m.boundsMax().isApprox(Eigen::Vector3f(1, 1, 1)));
}

TEST_F(MeshIoTest, ReadsAsciiPlyAndSplitsQuadsIntoFans) {
  const TriangleMesh m = readMesh(kData + "/unit_cube.ply");
  expectUnitCube(m, 8);
  // Quad (0 3 2 1) becomes (0 3 2) and (0 2 1).
  EXPECT_EQ(m.triangles[0], Eigen::Vector3i(0, 3, 2));
  EXPECT_EQ(m.triangles[1], Eigen::Vector3i(0, 2, 1));
}

TEST_F(MeshIoTest, ReadsBinaryPlyBothEndiannessesWithExtraProperties) {
  const TriangleMesh ascii = readMesh(kData + "/unit_cube.ply");
  for (bool big : {false, true}) {
    const TriangleMesh m = readMesh(write(big ? "be.ply" : "le.PLY", binaryCubePly(big)));
    expectUnitCube(m, 8);
    EXPECT_EQ(m.vertices_m, ascii.vertices_m);
    EXPECT_EQ(m.triangles, ascii.triangles);
  }
}

TEST_F(MeshIoTest, ReadsObjWithAllIndexForms) {
  const TriangleMesh m = readMesh(kData + "/unit_cube.obj");
  expectUnitCube(m, 8);
  EXPECT_EQ(m.triangles, readMesh(kData + "/unit_cube.ply").triangles);
}

TEST_F(MeshIoTest, ReadsAsciiAndBinaryStl) {
  expectUnitCube(readMesh(kData + "/unit_cube_ascii.stl"), 36);
  // A binary STL whose 80-byte header starts with "solid" is still binary (size matches).
  std::string bin = binaryCubeStl(12, 12);
  bin.replace(0, 5, "solid");
  expectUnitCube(readMesh(write("cube.stl", bin)), 36);
}

TEST_F(MeshIoTest, WritePlyMeshRoundTrips) {
  const TriangleMesh m = readMesh(kData + "/unit_cube.obj");
  const std::string p = (dir_ / "out.ply").string();
  writePlyMesh(p, m, {"hello"});
  const TriangleMesh back = readMesh(p);
  EXPECT_EQ(back.vertices_m, m.vertices_m);
  EXPECT_EQ(back.triangles, m.triangles);
  EXPECT_EQ(readPlyPoints(p).comments, std::vector<std::string>{"hello"});
}

const std::string kPlyHead =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n";

// A box in centimetres, y up, half a million metres from the file's origin: placed, it is the
// box [-0.56, 0.56] x [-1, 1] x [0, 3] m. Float reading before the move would be off by up to
// 0.03 m (the float step at 5e5).
TEST_F(MeshIoTest, PlacementScalesTurnsAndGroundsInDouble) {
  std::string obj;
  for (int c = 0; c < 8; ++c) {
    const double x = (c & 1) ? 50000113.0 : 50000001.0;     // cm
    const double y_up = (c & 2) ? 40300.0 : 40000.0;        // cm, the file's up axis
    const double z = (c & 4) ? -300000000.0 : -300000200.0;  // cm
    char line[128];
    std::snprintf(line, sizeof line, "v %.1f %.1f %.1f\n", x, y_up, z);
    obj += line;
  }
  obj += "f 1 2 4 3\nf 5 6 8 7\nf 1 2 6 5\nf 3 4 8 7\nf 1 3 7 5\nf 2 4 8 6\n";
  const std::string path = write("far_cm_yup.obj", obj);
  MeshPlacement p;
  p.up = MeshPlacement::Up::Y;
  p.scale = 0.01;
  p.on_ground = true;
  Eigen::Vector3d moved;
  const TriangleMesh m = readMesh(path, p, &moved);
  ASSERT_EQ(m.triangles.size(), 12u);
  // (x, y, z) -> (x, -z, y) after scaling: x in [500000.01, 500001.13], y in [3e6, 3e6 + 2],
  // z in [400, 403]; the move puts the x-y centre at 0 and z = 400 on the ground.
  EXPECT_NEAR(moved.x(), -500000.57, 1e-6);
  EXPECT_NEAR(moved.y(), -3000001.0, 1e-6);
  EXPECT_NEAR(moved.z(), -400.0, 1e-9);
  const Eigen::Vector3f lo = m.boundsMin(), hi = m.boundsMax();
  EXPECT_NEAR(lo.x(), -0.56, 1e-6);
  EXPECT_NEAR(hi.x(), 0.56, 1e-6);
  EXPECT_NEAR(lo.y(), -1.0, 1e-6);
  EXPECT_NEAR(hi.y(), 1.0, 1e-6);
  EXPECT_NEAR(lo.z(), 0.0, 1e-6);
  EXPECT_NEAR(hi.z(), 3.0, 1e-6);
  // The file's top (y_up = 403 m) is now the top: turning is a rotation, not a reflection.
  for (int c = 0; c < 8; ++c)
    EXPECT_NEAR(m.vertices_m[c].z(), (c & 2) ? 3.0 : 0.0, 1e-6) << c;
  for (int c = 0; c < 8; ++c)
    EXPECT_NEAR(m.vertices_m[c].y(), (c & 4) ? -1.0 : 1.0, 1e-6) << c;  // y = -z_file
  // Without placement the file is read as stored.
  EXPECT_NEAR(readMesh(path).vertices_m[0].x(), 50000001.0f, 4.0f);
  MeshPlacement bad;
  bad.scale = 0.0;
  EXPECT_THROW(readMesh(path, bad), ConfigError);
}

TEST_F(MeshIoTest, EmptyMeshIsRejected) {
  const std::string p = write("empty.ply", kPlyHead + "element face 0\nproperty list uchar int vertex_indices\n"
                                                      "end_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n");
  EXPECT_EQ(errorOf(p), p + ": the mesh has no triangles");
  const std::string o = write("empty.obj", "# nothing\nv 0 0 0\n");
  EXPECT_EQ(errorOf(o), o + ": the mesh has no triangles");
  const std::string s = write("empty.stl", "solid x\nendsolid x\n");
  EXPECT_EQ(errorOf(s), s + ": the mesh has no triangles");
}

TEST_F(MeshIoTest, NanCoordinatesAreRejected) {
  const std::string p = write("nan.ply", kPlyHead + "element face 1\nproperty list uchar int vertex_indices\n"
                                                    "end_header\n0 0 0\nnan 0 0\n0 1 0\n0 0 1\n3 0 1 2\n");
  EXPECT_EQ(errorOf(p), p + ": vertex 1 has a non-finite coordinate");
  const std::string o = write("nan.obj", "v 0 0 0\nv 1 NaN 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_EQ(errorOf(o), o + ":2: vertex has a non-finite coordinate");
  std::string bin = binaryCubeStl(1, 1);
  const float nan = std::nanf("");
  std::memcpy(&bin[84 + 12 + 4], &nan, 4);  // first vertex, y
  const std::string s = write("nan.stl", bin);
  EXPECT_EQ(errorOf(s), s + ": triangle 0 has a non-finite coordinate");
}

TEST_F(MeshIoTest, IndicesOutOfRangeAreRejected) {
  const std::string p = write("index.ply", kPlyHead + "element face 2\nproperty list uchar int vertex_indices\n"
                                                      "end_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 7\n");
  EXPECT_EQ(errorOf(p), p + ": face 1 uses vertex index 7, but the mesh has 4 vertices");
  const std::string n = write("neg.ply", kPlyHead + "element face 1\nproperty list uchar int vertex_indices\n"
                                                    "end_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 -1 2\n");
  EXPECT_EQ(errorOf(n), n + ": face 0 uses vertex index -1, but the mesh has 4 vertices");
  const std::string o = write("index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 9\n");
  EXPECT_EQ(errorOf(o), o + ": face on line 5 uses vertex index 9, but the mesh has 4 vertices");
}

TEST_F(MeshIoTest, UnknownFormatIsRejected) {
  const std::string p = write("scene.xyz", "0 0 0\n");
  EXPECT_EQ(errorOf(p), p + ": unknown mesh format \".xyz\" (supported: .ply, .obj, .gltf, .glb, .stl, .dae, .fbx, .3ds)");
  const std::string q = write("noext", "0 0 0\n");
  EXPECT_EQ(errorOf(q), q + ": unknown mesh format \"\" (supported: .ply, .obj, .gltf, .glb, .stl, .dae, .fbx, .3ds)");
  const std::string r = write("ply_but_not.ply", "solid x\n");
  EXPECT_EQ(errorOf(r), r + ": not a PLY file (the first line is not \"ply\")");
  const std::string f = write("format.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n");
  EXPECT_EQ(errorOf(f), f + ":2: PLY header: unknown format \"binary_middle_endian\"");
}

TEST_F(MeshIoTest, TruncatedFilesAreRejected) {
  const std::string full = binaryCubePly(false);
  const std::size_t header = full.find("end_header\n") + 11;
  // Each vertex record is 1 + 3 * 8 + 2 = 27 bytes: cut inside vertex 2.
  const std::string p = write("cut.ply", full.substr(0, header + 2 * 27 + 5));
  EXPECT_EQ(errorOf(p), p + ": truncated: the file ends inside element vertex 2");
  const std::string a = write("cut_ascii.ply", kPlyHead + "element face 1\nproperty list uchar int vertex_indices\n"
                                                          "end_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1\n");
  EXPECT_EQ(errorOf(a), a + ": truncated: the file ends inside element face 0");
  const std::string h = write("noend.ply", kPlyHead);
  EXPECT_EQ(errorOf(h), h + ": PLY header has no end_header line (truncated file?)");
  const std::string s = write("cut.stl", binaryCubeStl(12, 11));
  EXPECT_EQ(errorOf(s), s + ": truncated binary STL: the header announces 12 triangles (684 bytes) but the "
                            "file has 634 bytes");
  const std::string t = write("tiny.stl", "abc");
  EXPECT_EQ(errorOf(t), t + ": truncated binary STL: 3 bytes, shorter than the 84-byte header");
  const std::string as = write("cut_ascii.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0");
  // Ascii STL goes to Assimp, whose reason names the missing number.
  EXPECT_EQ(errorOf(as), as + ": cannot read it as STL (Assimp: Cannot parse string \"\" as a real number: does "
                              "not start with digit or decimal point followed by digit.)");
}

TEST_F(MeshIoTest, MissingFileIsNamed) {
  const std::string p = (dir_ / "absent.ply").string();
  EXPECT_EQ(errorOf(p), p + ": no such file");
}

}  // namespace
}  // namespace vantage::io
