// The formats readMesh reads through Assimp (io/assimp_reader.h): COLLADA and FBX with their units
// and up axes, 3DS, STL in float. The fixtures (tests/data/meshes/README.md) hold one shape in
// file units: vertices (0 0 0) (100 0 0) (0 200 0) (0 0 300) (100 0 300), a triangle and a quad,
// under a node translated by (10, 20, 30).

#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/mesh_io.h"
#include "mesh_read_test.h"

namespace vantage::io {
namespace {

const std::string kMeshes = std::string(VANTAGE_TEST_DATA_DIR) + "/meshes";

using MeshFormats = test_support::MeshReadTest;

double area(const TriangleMesh& m) {
  double a = 0;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d p = m.vertices_m[t[0]].cast<double>(), q = m.vertices_m[t[1]].cast<double>(),
                          r = m.vertices_m[t[2]].cast<double>();
    a += 0.5 * (q - p).cross(r - p).norm();
  }
  return a;
}

// True when some vertex of m is within 1e-6 m of p.
bool hasVertex(const TriangleMesh& m, const Eigen::Vector3d& p) {
  for (const auto& v : m.vertices_m)
    if ((v.cast<double>() - p).norm() < 1e-6) return true;
  return false;
}

void expectBounds(const TriangleMesh& m, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  EXPECT_LT((m.boundsMin().cast<double>() - lo).cwiseAbs().maxCoeff(), 1e-6) << m.boundsMin().transpose();
  EXPECT_LT((m.boundsMax().cast<double>() - hi).cwiseAbs().maxCoeff(), 1e-6) << m.boundsMax().transpose();
}

// The shape's vertices (v + t) in file units, turned by `turn` and scaled by `metres_per_unit`.
std::vector<Eigen::Vector3d> expectedVertices(const Eigen::Matrix3d& turn, double metres_per_unit) {
  const Eigen::Vector3d t(10, 20, 30);
  std::vector<Eigen::Vector3d> out;
  for (const Eigen::Vector3d& v : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(100, 0, 0), Eigen::Vector3d(0, 200, 0),
                                   Eigen::Vector3d(0, 0, 300), Eigen::Vector3d(100, 0, 300)})
    out.push_back(metres_per_unit * (turn * (v + t)));
  return out;
}

// y up -> z up: (x, y, z) -> (x, -z, y).
Eigen::Matrix3d yUp() {
  Eigen::Matrix3d m;
  m << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  return m;
}

void expectShape(const TriangleMesh& m, const Eigen::Matrix3d& turn, double metres_per_unit) {
  EXPECT_EQ(m.triangles.size(), 3u);  // the triangle, and the quad as two
  // 10 000 + 30 000 square units.
  EXPECT_NEAR(area(m), 40000.0 * metres_per_unit * metres_per_unit, 1e-6 * 40000.0 * metres_per_unit * metres_per_unit);
  for (const Eigen::Vector3d& p : expectedVertices(turn, metres_per_unit))
    EXPECT_TRUE(hasVertex(m, p)) << p.transpose();
}

TEST_F(MeshFormats, ColladaUnitAndZUpAreApplied) {
  const TriangleMesh m = readMesh(kMeshes + "/box_inch_z_up.dae");
  expectShape(m, Eigen::Matrix3d::Identity(), 0.0254);
  // (10, 20, 30) to (110, 220, 330) inches.
  expectBounds(m, {0.254, 0.508, 0.762}, {2.794, 5.588, 8.382});
  EXPECT_NEAR(area(m), 25.8064, 1e-5);  // 40 000 in^2 x 0.0254^2 m^2/in^2
}

TEST_F(MeshFormats, ColladaYUpIsTurnedToZUp) {
  const TriangleMesh m = readMesh(kMeshes + "/box_inch_y_up.dae");
  expectShape(m, yUp(), 0.0254);
  // The file's y (20 to 220 in) is up; its z (30 to 330 in) points at the viewer: y = -z.
  expectBounds(m, {0.254, -8.382, 0.508}, {2.794, -0.762, 5.588});
}

TEST_F(MeshFormats, FbxUnitScaleFactorAndAxisSystemAreApplied) {
  // 2.54 cm per unit, z up (3ds Max): the same metres as the COLLADA file in inches.
  const TriangleMesh inch = readMesh(kMeshes + "/box_inch_z_up.fbx");
  expectShape(inch, Eigen::Matrix3d::Identity(), 0.0254);
  expectBounds(inch, {0.254, 0.508, 0.762}, {2.794, 5.588, 8.382});
  // 100 cm per unit, y up with the front axis +z (Maya, Blender): (x, y, z) -> (x, -z, y).
  const TriangleMesh metres = readMesh(kMeshes + "/box_m_y_up.fbx");
  expectShape(metres, yUp(), 1.0);
  expectBounds(metres, {10, -330, 20}, {110, -30, 220});
}

// A 3DS file as 3ds Max writes its chunks (id, length including the 6-byte chunk header): main
// 0x4D4D > editor 0x3D3D > object 0x4000 "tri" > triangle mesh 0x4100 > vertices 0x4110 (float
// x y z) and faces 0x4120 (a b c flags). 3DS is z up; it has no unit.
std::string chunk(std::uint16_t id, const std::string& payload) {
  std::string s(6, '\0');
  const auto length = static_cast<std::uint32_t>(6 + payload.size());
  std::memcpy(&s[0], &id, 2);  // little-endian hosts
  std::memcpy(&s[2], &length, 4);
  return s + payload;
}
template <class T>
std::string bytesOf(T v) {
  return std::string(reinterpret_cast<const char*>(&v), sizeof v);
}

// Binary FBX 7.4, as Blender and Maya write it by default: node records (end offset, property
// count, property bytes, name; then the properties, the children and, after children, a 13-byte
// null record), typed properties ('I' int32, 'D' double, 'L' int64, 'S' string, 'd' and 'i'
// arrays). The same content as box_inch_z_up.fbx.
class FbxNode {
 public:
  explicit FbxNode(std::string name) : name_(std::move(name)) {}
  FbxNode& i(std::int32_t v) { return prop('I', bytesOf(v)); }
  FbxNode& d(double v) { return prop('D', bytesOf(v)); }
  FbxNode& l(std::int64_t v) { return prop('L', bytesOf(v)); }
  FbxNode& s(const std::string& v) { return prop('S', bytesOf(static_cast<std::uint32_t>(v.size())) + v); }
  template <class T>
  FbxNode& array(char type, const std::vector<T>& v) {
    std::string data;
    for (T x : v) data += bytesOf(x);
    return prop(type, bytesOf(static_cast<std::uint32_t>(v.size())) + bytesOf(std::uint32_t{0}) +
                          bytesOf(static_cast<std::uint32_t>(data.size())) + data);
  }
  FbxNode& child(FbxNode c) {
    children_.push_back(std::move(c));
    return *this;
  }
  // The record, starting at byte `at` of the file.
  std::string bytes(std::size_t at) const {
    std::string body = props_;
    const std::size_t head = 13 + name_.size();
    for (const FbxNode& c : children_) body += c.bytes(at + head + body.size());
    if (!children_.empty()) body += std::string(13, '\0');
    return bytesOf(static_cast<std::uint32_t>(at + head + body.size())) + bytesOf(count_) +
           bytesOf(static_cast<std::uint32_t>(props_.size())) + static_cast<char>(name_.size()) + name_ + body;
  }

 private:
  FbxNode& prop(char type, const std::string& data) {
    props_ += type + data;
    ++count_;
    return *this;
  }
  std::string name_, props_;
  std::uint32_t count_ = 0;
  std::vector<FbxNode> children_;
};

FbxNode intSetting(const char* name, std::int32_t v) { return std::move(FbxNode("P").s(name).s("int").s("Integer").s("").i(v)); }

std::string binaryBoxFbx() {
  FbxNode settings("GlobalSettings");
  FbxNode p70("Properties70");
  p70.child(intSetting("UpAxis", 2)).child(intSetting("UpAxisSign", 1)).child(intSetting("FrontAxis", 1));
  p70.child(intSetting("FrontAxisSign", -1)).child(intSetting("CoordAxis", 0)).child(intSetting("CoordAxisSign", 1));
  p70.child(std::move(FbxNode("P").s("UnitScaleFactor").s("double").s("Number").s("").d(2.54)));
  settings.child(std::move(FbxNode("Version").i(1000))).child(std::move(p70));
  FbxNode geometry("Geometry");
  geometry.l(1001).s(std::string("shape\0\1Geometry", 15)).s("Mesh");
  geometry.child(std::move(FbxNode("Vertices").array<double>('d', {0, 0, 0, 100, 0, 0, 0, 200, 0, 0, 0, 300, 100, 0, 300})));
  geometry.child(std::move(FbxNode("PolygonVertexIndex").array<std::int32_t>('i', {0, 1, -3, 0, 1, 4, -4})));
  geometry.child(std::move(FbxNode("GeometryVersion").i(124)));
  FbxNode model("Model");
  model.l(1002).s(std::string("shape\0\1Model", 12)).s("Mesh");
  model.child(std::move(FbxNode("Version").i(232)));
  model.child(std::move(FbxNode("Properties70").child(
      std::move(FbxNode("P").s("Lcl Translation").s("Lcl Translation").s("").s("A").d(10).d(20).d(30)))));
  FbxNode objects("Objects");
  objects.child(std::move(geometry)).child(std::move(model));
  FbxNode connections("Connections");
  connections.child(std::move(FbxNode("C").s("OO").l(1002).l(0))).child(std::move(FbxNode("C").s("OO").l(1001).l(1002)));
  FbxNode header("FBXHeaderExtension");
  header.child(std::move(FbxNode("FBXHeaderVersion").i(1003))).child(std::move(FbxNode("FBXVersion").i(7400)));
  std::string file = std::string("Kaydara FBX Binary  \0\x1a\0", 23) + bytesOf(std::uint32_t{7400});
  for (const FbxNode* n : {&header, &settings, &objects, &connections}) file += n->bytes(file.size());
  return file + std::string(13, '\0');
}

TEST_F(MeshFormats, BinaryFbxReadsLikeTheAsciiOne) {
  const TriangleMesh binary = readMesh(write("box.fbx", binaryBoxFbx()));
  expectShape(binary, Eigen::Matrix3d::Identity(), 0.0254);
  expectBounds(binary, {0.254, 0.508, 0.762}, {2.794, 5.588, 8.382});
}

TEST_F(MeshFormats, FbxAxisSystemMustBeThreeAxes) {
  const std::string text = readFile(kMeshes + "/box_inch_z_up.fbx");
  auto edited = [&](const std::string& name, const std::string& from, const std::string& to) {
    return writeEdited(name, text, from, to);
  };
  const std::string same = edited("same.fbx", "\"UpAxis\", \"int\", \"Integer\", \"\", 2", "\"UpAxis\", \"int\", \"Integer\", \"\", 0");
  EXPECT_EQ(errorOf(same), same + ": FBX GlobalSettings: UpAxis 0, FrontAxis 1 and CoordAxis 0: must be three different axes");
  const std::string four = edited("four.fbx", "\"CoordAxis\", \"int\", \"Integer\", \"\", 0", "\"CoordAxis\", \"int\", \"Integer\", \"\", 3");
  EXPECT_EQ(errorOf(four), four + ": FBX GlobalSettings: CoordAxis = 3: must be 0 (x), 1 (y) or 2 (z)");
  const std::string sign = edited("sign.fbx", "\"UpAxisSign\", \"int\", \"Integer\", \"\", 1", "\"UpAxisSign\", \"int\", \"Integer\", \"\", 2");
  EXPECT_EQ(errorOf(sign), sign + ": FBX GlobalSettings: UpAxisSign = 2: must be 1 or -1");
  const std::string unit = edited("unit.fbx", "\"\", 2.54", "\"\", -2.54");
  EXPECT_EQ(errorOf(unit),
            unit + ": FBX GlobalSettings: UnitScaleFactor = -2.54: must be a finite number > 0 (centimetres per file unit)");
}

TEST_F(MeshFormats, ThreeDsIsReadAsStoredZUp) {
  std::string vertices = bytesOf<std::uint16_t>(4), faces = bytesOf<std::uint16_t>(2);
  for (const auto& v : {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(0, 2, 0), Eigen::Vector3f(0, 0, 3)})
    for (int a = 0; a < 3; ++a) vertices += bytesOf<float>(v[a]);
  for (const std::uint16_t f : {0, 1, 2, 0, 0, 1, 3, 0}) faces += bytesOf<std::uint16_t>(f);
  const std::string mesh = chunk(0x4100, chunk(0x4110, vertices) + chunk(0x4120, faces));
  const std::string editor = chunk(0x3D3D, chunk(0x3D3E, bytesOf<std::uint32_t>(3)) + chunk(0x4000, std::string("tri", 4) + mesh));
  const std::string path = write("tri.3ds", chunk(0x4D4D, chunk(0x0002, bytesOf<std::uint32_t>(3)) + editor));
  const TriangleMesh m = readMesh(path);
  ASSERT_EQ(m.triangles.size(), 2u);
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 2, 0), Eigen::Vector3d(0, 0, 3)})
    EXPECT_TRUE(hasVertex(m, p)) << p.transpose();
  EXPECT_NEAR(area(m), 0.5 * 1 * 2 + 0.5 * 1 * 3, 1e-6);
}

TEST_F(MeshFormats, PlacementAppliesAfterTheFilesUnitAndUpAxis) {
  MeshPlacement placement;
  placement.scale = 2.0;
  placement.on_ground = true;
  Eigen::Vector3d moved;
  const TriangleMesh m = readMesh(kMeshes + "/box_inch_y_up.dae", placement, &moved);
  // Bounds x [0.508, 5.588], y [-16.764, -1.524], z [1.016, 11.176], moved to the ground: x-y
  // centred at the origin, the lowest point at z = 0.
  EXPECT_LT((moved - Eigen::Vector3d(-3.048, 9.144, -1.016)).norm(), 1e-6) << moved.transpose();
  expectBounds(m, {-2.54, -7.62, 0.0}, {2.54, 7.62, 10.16});
}

// STL stores float (binary by definition); Assimp also reads ascii STL in float: 5612345.678 m
// (a UTM northing) becomes 5612345.5, the nearest float (steps of 0.5 m from 2^22 m on).
TEST_F(MeshFormats, StlIsReadInFloat) {
  const std::string path = write("utm.stl",
                                 "solid utm\nfacet normal 0 0 1\nouter loop\nvertex 512345.678 5612345.678 10\n"
                                 "vertex 512346.678 5612345.678 10\nvertex 512345.678 5612347.678 10\n"
                                 "endloop\nendfacet\nendsolid utm\n");
  const TriangleMesh m = readMesh(path);
  ASSERT_EQ(m.triangles.size(), 1u);
  EXPECT_EQ(m.vertices_m[0].y(), 5612345.5f);
  EXPECT_EQ(m.vertices_m[0].x(), 512345.6875f);  // steps of 1/16 m from 2^19 m on
}

TEST_F(MeshFormats, AssimpRefusalsNameTheFileAndTheFormat) {
  const std::string garbage = write("garbage.dae", "<COLLADA><library_geometries><geometry>");
  EXPECT_EQ(errorOf(garbage).rfind(garbage + ": cannot read it as COLLADA (Assimp: ", 0), 0u) << errorOf(garbage);
  const std::string fbx = write("text.fbx", "this is not an FBX file\n");
  EXPECT_EQ(errorOf(fbx).rfind(fbx + ": cannot read it as FBX (Assimp: ", 0), 0u) << errorOf(fbx);
  // Assimp names a file read from memory "$$$___magic___$$$.<ext>": the message uses its name.
  EXPECT_EQ(errorOf(fbx).find("magic"), std::string::npos) << errorOf(fbx);
  const std::string missing = (dir_ / "absent.dae").string();
  EXPECT_EQ(errorOf(missing), missing + ": no such file");
}

TEST_F(MeshFormats, NonFiniteAndEmptyMeshesAreRefused) {
  const std::string text = readFile(kMeshes + "/box_inch_z_up.dae");
  std::string nan = text;
  nan.replace(nan.find("0 200 0"), 7, "0 nan 0");
  const std::string bad = write("nan.dae", nan);
  EXPECT_EQ(errorOf(bad), bad + ": triangle 0 has a non-finite coordinate");
  // Only lines: no triangles.
  std::string lines = text;
  lines.replace(lines.find("<polylist count=\"2\">"), 20, "<lines count=\"2\">");
  lines.replace(lines.find("<vcount>3 4</vcount>"), 20, "");
  lines.replace(lines.find("<p>0 1 2  0 1 4 3</p>"), 21, "<p>0 1 2 3</p>");
  lines.replace(lines.find("</polylist>"), 11, "</lines>");
  const std::string l = write("lines.dae", lines);
  EXPECT_EQ(errorOf(l), l + ": the mesh has no triangles");
}

}  // namespace
}  // namespace vantage::io
