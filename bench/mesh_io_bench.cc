// Reading a bundled scene through io::readMesh: share/scenes/gz_gas_station.ply (2796 vertices,
// 4936 triangles) as shipped, and the same mesh written once to a temporary folder as OBJ (text),
// binary STL, COLLADA (<triangles>) and ASCII FBX, so that each reader (Vantage's for PLY and OBJ,
// Assimp for the others) is timed on the same triangles.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include <benchmark/benchmark.h>

#include "io/mesh_io.h"

namespace {

using namespace vantage;

const std::string kScene = std::string(VANTAGE_SHARE_DIR) + "/scenes/gz_gas_station.ply";

std::string folder() {
  static const std::string dir = [] {
    const std::string d = (std::filesystem::temp_directory_path() /
                           ("vantage_mesh_bench_" + std::to_string(::getpid())))
                              .string();
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

// The scene in `ext` (".ply", ".obj", ".stl", ".dae", ".fbx"), written once.
std::string sceneAs(const std::string& ext) {
  if (ext == ".ply") return kScene;
  const std::string path = folder() + "/gas_station" + ext;
  if (std::filesystem::exists(path)) return path;
  const TriangleMesh m = io::readMesh(kScene);
  std::ofstream out(path, std::ios::binary);
  if (ext == ".obj") {
    char line[96];
    for (const auto& v : m.vertices_m) {
      std::snprintf(line, sizeof line, "v %.9g %.9g %.9g\n", v.x(), v.y(), v.z());
      out << line;
    }
    for (const auto& t : m.triangles) out << "f " << t.x() + 1 << ' ' << t.y() + 1 << ' ' << t.z() + 1 << '\n';
  } else if (ext == ".stl") {
    std::string s(80, ' ');
    const auto n = static_cast<std::uint32_t>(m.triangles.size());
    s.append(reinterpret_cast<const char*>(&n), 4);  // little-endian hosts
    for (const auto& t : m.triangles) {
      const float normal[3] = {0, 0, 0};
      s.append(reinterpret_cast<const char*>(normal), 12);
      for (int k = 0; k < 3; ++k) s.append(reinterpret_cast<const char*>(m.vertices_m[t[k]].data()), 12);
      s.append(2, '\0');
    }
    out << s;
  } else if (ext == ".dae") {
    out << "<?xml version=\"1.0\"?>\n<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" "
           "version=\"1.4.1\">\n<asset><unit meter=\"1\"/><up_axis>Z_UP</up_axis></asset>\n"
           "<library_geometries><geometry id=\"g\"><mesh><source id=\"p\"><float_array id=\"pa\" count=\""
        << 3 * m.vertices_m.size() << "\">";
    char num[96];
    for (const auto& v : m.vertices_m) {
      std::snprintf(num, sizeof num, "%.9g %.9g %.9g ", v.x(), v.y(), v.z());
      out << num;
    }
    out << "</float_array><technique_common><accessor source=\"#pa\" count=\"" << m.vertices_m.size()
        << "\" stride=\"3\"><param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/>"
           "<param name=\"Z\" type=\"float\"/></accessor></technique_common></source>"
           "<vertices id=\"v\"><input semantic=\"POSITION\" source=\"#p\"/></vertices><triangles count=\""
        << m.triangles.size() << "\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>";
    for (const auto& t : m.triangles) out << t.x() << ' ' << t.y() << ' ' << t.z() << ' ';
    out << "</p></triangles></mesh></geometry></library_geometries>\n<library_visual_scenes><visual_scene "
           "id=\"s\"><node id=\"n\"><instance_geometry url=\"#g\"/></node></visual_scene>"
           "</library_visual_scenes><scene><instance_visual_scene url=\"#s\"/></scene></COLLADA>\n";
  } else {  // ASCII FBX 7.4, metres, z up
    out << "; FBX 7.4.0 project file\nFBXHeaderExtension:  {\n\tFBXHeaderVersion: 1003\n\tFBXVersion: 7400\n}\n"
           "GlobalSettings:  {\n\tVersion: 1000\n\tProperties70:  {\n"
           "\t\tP: \"UpAxis\", \"int\", \"Integer\", \"\", 2\n\t\tP: \"FrontAxis\", \"int\", \"Integer\", \"\", 1\n"
           "\t\tP: \"FrontAxisSign\", \"int\", \"Integer\", \"\", -1\n"
           "\t\tP: \"UnitScaleFactor\", \"double\", \"Number\", \"\", 100\n\t}\n}\n"
           "Objects:  {\n\tGeometry: 1001, \"Geometry::scene\", \"Mesh\" {\n\t\tVertices: *"
        << 3 * m.vertices_m.size() << " {\n\t\t\ta: ";
    char num[96];
    for (std::size_t i = 0; i < m.vertices_m.size(); ++i) {
      const auto& v = m.vertices_m[i];
      std::snprintf(num, sizeof num, "%s%.9g,%.9g,%.9g", i ? "," : "", v.x(), v.y(), v.z());
      out << num;
    }
    out << "\n\t\t}\n\t\tPolygonVertexIndex: *" << 3 * m.triangles.size() << " {\n\t\t\ta: ";
    for (std::size_t i = 0; i < m.triangles.size(); ++i) {
      const auto& t = m.triangles[i];
      out << (i ? "," : "") << t.x() << ',' << t.y() << ',' << -t.z() - 1;
    }
    out << "\n\t\t}\n\t\tGeometryVersion: 124\n\t}\n\tModel: 1002, \"Model::scene\", \"Mesh\" {\n"
           "\t\tVersion: 232\n\t}\n}\nConnections:  {\n\tC: \"OO\", 1002, 0\n\tC: \"OO\", 1001, 1002\n}\n";
  }
  return path;
}

void readScene(benchmark::State& s, const std::string& ext) {
  const std::string path = sceneAs(ext);
  std::size_t triangles = 0;
  for (auto _ : s) {
    const TriangleMesh m = io::readMesh(path);
    triangles = m.triangles.size();
    benchmark::DoNotOptimize(m.vertices_m.data());
  }
  s.counters["triangles"] = static_cast<double>(triangles);
  s.counters["bytes"] = static_cast<double>(std::filesystem::file_size(path));
}

void BM_ReadScenePly(benchmark::State& s) { readScene(s, ".ply"); }
void BM_ReadSceneObj(benchmark::State& s) { readScene(s, ".obj"); }
void BM_ReadSceneStl(benchmark::State& s) { readScene(s, ".stl"); }
void BM_ReadSceneDae(benchmark::State& s) { readScene(s, ".dae"); }
void BM_ReadSceneFbx(benchmark::State& s) { readScene(s, ".fbx"); }
BENCHMARK(BM_ReadScenePly)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadSceneObj)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadSceneStl)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadSceneDae)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadSceneFbx)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
