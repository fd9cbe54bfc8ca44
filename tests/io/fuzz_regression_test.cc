// Replays the inputs the fuzzers found (tests/data/fuzz_regressions/<target>/) and the seed
// corpora (tests/fuzz/corpus/<target>/) through the code of the fuzz targets
// (tests/fuzz/fuzz_inputs.h, docs/fuzzing.md): each must be read or refused with a vantage::Error.
// The tests below pin the message of each fix.

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <string>
#include <typeinfo>
#include <vector>

#include <gtest/gtest.h>

#include <octomap/OcTree.h>

#include "core/error.h"
#include "core/octomap_convert.h"
#include "input_error_test.h"
#include "io/flight_area_io.h"
#include "io/frame_io.h"
#include "io/mesh_io.h"
#include "io/pcd_io.h"
#include "temp_dir_test.h"
#include "tests/fuzz/fuzz_inputs.h"

namespace vantage::io {
namespace {

namespace fs = std::filesystem;

const fs::path kRegressions = fs::path(VANTAGE_TEST_DATA_DIR) / "fuzz_regressions";
const fs::path kCorpus = fs::path(VANTAGE_TEST_DATA_DIR) / ".." / "fuzz" / "corpus";

std::vector<fs::path> filesIn(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

class FuzzRegression : public test_support::TempDirTest {
 protected:
  // Runs every file of `folder`/<target> through its target; returns how many it ran.
  int replay(const fs::path& folder) {
    int n = 0;
    for (const fuzz::Target& target : fuzz::targets()) {
      for (const fs::path& file : filesIn(folder / target.name)) {
        ++n;
        const std::string bytes = readFile(file.string());
        try {
          target.run(bytes, dir_.string());
        } catch (const Error&) {
        } catch (const std::exception& e) {
          ADD_FAILURE() << target.name << " " << file << ": " << typeid(e).name() << ": "
                        << e.what();
        }
      }
    }
    return n;
  }
  std::string write(const std::string& name, const std::string& bytes) const {
    return TempDirTest::write(name, bytes);
  }
};

TEST_F(FuzzRegression, EveryFoundInputIsReadOrRefused) { EXPECT_GT(replay(kRegressions), 0); }

TEST_F(FuzzRegression, EverySeedIsReadOrRefused) { EXPECT_GT(replay(kCorpus), 0); }

using test_support::inputErrorOf;

std::string file(const fs::path& path) { return readFile(path.string()); }

const char* kPlyHeader = "ply\nformat ascii 1.0\n";
const char* kPlyVertex = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";

// A vertex count beyond the file gets no more room than the bytes left can hold: the file is
// refused as truncated where it ends.
TEST_F(FuzzRegression, PlyElementCountBeyondTheFile) {
  const std::string path = write(
      "count.ply", file(kRegressions / "mesh" / "ply_vertex_count_beyond_the_file").substr(1));
  EXPECT_EQ(inputErrorOf([&] { readMesh(path); }),
            path + ": truncated: the file ends inside element vertex 1");
  const std::string binary =
      write("binary.ply",
            "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty double x\n"
            "property float y\nproperty float z\nend_header\n" +
                std::string(31, '\0'));
  EXPECT_EQ(inputErrorOf([&] { readPlyPoints(binary); }),
            binary + ": truncated: the file ends inside element vertex 1");
}

// An element without properties holds no bytes, whatever its count: it is skipped at once.
TEST_F(FuzzRegression, PlyElementWithoutProperties) {
  const std::string path =
      write("empty.ply", std::string(kPlyHeader) + "element note 999999999999\n" + kPlyVertex +
                             "element face 1\nproperty list uchar int vertex_indices\n"
                             "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(readMesh(path).triangles.size(), 1u);
}

// Vertex indices stored as floats must be whole numbers (1e30 cannot become an integer).
TEST_F(FuzzRegression, PlyFloatVertexIndex) {
  const std::string head =
      std::string(kPlyHeader) + kPlyVertex +
      "element face 1\nproperty list uchar float vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n";
  const std::string huge = write("huge.ply", head + "3 0 1 1e30\n");
  EXPECT_EQ(inputErrorOf([&] { readMesh(huge); }),
            huge + ": PLY data: face 0 has vertex index 1e+30: not a whole number");
  const std::string half = write("half.ply", head + "3 0 1 1.5\n");
  EXPECT_EQ(inputErrorOf([&] { readMesh(half); }),
            half + ": PLY data: face 0 has vertex index 1.5: not a whole number");
  EXPECT_EQ(readMesh(write("whole.ply", head + "3 0 1 2.0\n")).triangles.size(), 1u);
}

// A glTF accessor without a bufferView is zeros: no more of them than the file's bytes.
TEST_F(FuzzRegression, GltfAccessorWithoutBufferViewBeyondTheFile) {
  const std::string path = write(
      "zeros.gltf", file(kRegressions / "mesh" / "gltf_2e9_positions_without_buffer").substr(1));
  EXPECT_EQ(inputErrorOf([&] { readMesh(path); }),
            path +
                ": accessors[0].count: 2000000000 elements without a bufferView: more bytes "
                "(24000000000) than "
                "the file and its buffers hold (193)");
}

// A KMZ member cannot be more than 1032 times its deflated size.
TEST_F(FuzzRegression, KmzMemberLargerThanDeflateCanExpand) {
  const std::string path =
      write("area.kmz", file(kRegressions / "flight_area" / "kmz_member_of_4_gb"));
  EXPECT_EQ(inputErrorOf([&] { readPolygonFile(path); }),
            path +
                ": member doc.kml declares 4294967280 bytes uncompressed from 8 compressed: more "
                "than deflate "
                "can expand (at most 1032 times)");
}

// A 16-bit PNG cannot hold more pixels than its bytes deflate to.
TEST_F(FuzzRegression, DepthPngLargerThanItsBytes) {
  const std::string path =
      write("depth.png", file(kRegressions / "depth_frame" / "png_65536x65536_in_69_bytes"));
  DepthFrame frame;
  EXPECT_EQ(inputErrorOf([&] { readDepthPng(path, frame); }),
            path +
                ": the header declares 65536x65536 pixels, more than 69 bytes can hold (deflate "
                "expands at "
                "most 1032 times)");
}

// LZF data cannot decompress to more than 88 times its size.
TEST_F(FuzzRegression, PcdCompressedSizeBeyondLzf) {
  const std::string path =
      write("cloud.pcd", file(kRegressions / "point_cloud" / "pcd_lzf_4_gb_from_4_bytes"));
  EXPECT_EQ(inputErrorOf([&] { readPointCloudPcd(path); }),
            path +
                ": DATA binary_compressed: uncompressed size 4294967292 bytes is more than LZF can "
                "make of 4 "
                "compressed bytes (at most 88 times as many)");
}

// QGroundControl plans with members of the wrong JSON type are refused, not thrown at by the JSON
// library.
TEST_F(FuzzRegression, QgcPlanMembersOfTheWrongType) {
  EXPECT_EQ(inputErrorOf([] { parseQgcPlanArea(R"({"fileType": 5})", "p.plan"); }),
            "p.plan: not a QGroundControl plan (fileType is not \"Plan\")");
  EXPECT_EQ(inputErrorOf([] {
              parseQgcPlanArea(R"({"fileType": "Plan", "geoFence": {"polygons": 5}})", "p.plan");
            }),
            "p.plan: geoFence.polygons is not an array (got number)");
  EXPECT_EQ(inputErrorOf([] {
              parseQgcPlanArea(R"({"fileType": "Plan", "mission": {"items": {"a": 1}}})", "p.plan");
            }),
            "p.plan: mission.items is not an array (got object)");
  EXPECT_EQ(inputErrorOf([] {
              parseQgcPlanArea(R"({"fileType": "Plan", "mission": {"items": [{"type": 3}]}})",
                               "p.plan");
            }),
            "p.plan: no geofence inclusion polygon or circle, and no survey or structure-scan "
            "polygon: draw the flight "
            "area in QGroundControl's GeoFence tab");
}

// JSON numbers beyond double are refused as invalid JSON (nlohmann throws out_of_range for them).
TEST_F(FuzzRegression, JsonNumberOverflow) {
  EXPECT_EQ(inputErrorOf([] { parseGeoJsonPolygon("1e999", "a.geojson"); }),
            "a.geojson: not valid JSON: [json.exception.out_of_range.406] number overflow parsing "
            "'1e999'");
  EXPECT_EQ(
      inputErrorOf([] { parseQgcPlanArea(R"({"fileType": "Plan", "x": -1e999})", "a.plan"); }),
      "a.plan: not valid JSON: [json.exception.out_of_range.406] number overflow parsing "
      "'-1e999'");
}

// Deeply nested JSON is refused without recursing as deep as it is nested (the stack would end).
TEST_F(FuzzRegression, DeeplyNestedJson) {
  const int depth = 100000;
  const std::string brackets = std::string(depth, '[') + std::string(depth, ']');
  std::string features;
  for (int k = 0; k < depth; ++k) features += R"({"type": "Feature", "geometry": )";
  features += "{}" + std::string(depth, '}');
  EXPECT_EQ(inputErrorOf([&] { parseGeoJsonPolygon(features, "deep.geojson"); }),
            "deep.geojson: Features and collections nested more than 32 deep");
  const std::string json = write("depth.json", R"({"width": )" + brackets + "}");
  EXPECT_EQ(inputErrorOf([&] { readDepthFrame(json); }),
            json +
                ": field \"width\" must be an integer in [1, 65535] (got an array of arrays or "
                "objects)");
  const std::string gltf = write("deep.gltf", R"({"asset": {"version": )" + brackets + "}}");
  EXPECT_EQ(inputErrorOf([&] { readMesh(gltf); }),
            gltf + ": asset.version: an array of arrays or objects: only glTF 2.0 is read");
}

// An octree log-odds outside the map's clamping range cannot have been saved: the octree is
// corrupt.
TEST_F(FuzzRegression, OctreeLogOddsOutsideTheClampingRange) {
  Box box;
  box.max_m = Eigen::Vector3d(2.0, 2.0, 2.0);
  VoxelGrid grid(box, MapOptions{});
  octomap::OcTree tree(grid.voxelSize());
  tree.setClampingThresMax(0.999999);
  octomap::OcTreeKey key;
  ASSERT_TRUE(tree.coordToKeyChecked(octomap::point3d(0.25f, 0.25f, 0.25f), key));
  tree.setNodeValue(key, 10.0f);
  EXPECT_EQ(inputErrorOf([&] { occupancyFromOcTree(tree, grid); }),
            "the octree's node of map voxel 0 at [0.25, 0.25, 0.25] holds log-odds 10, outside the "
            "map's clamping "
            "range [-1.99243, 3.4761] (map.clamp_min, map.clamp_max): a corrupt octree");
}

}  // namespace
}  // namespace vantage::io
