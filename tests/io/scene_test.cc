#include "io/scene.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <set>

#include <gtest/gtest.h>

#include "core/error.h"
#include "io/mesh_io.h"

namespace vantage::io {
namespace {

namespace fs = std::filesystem;

TEST(Scene, BundledScenesComeFromScenesJsonInNameOrder) {
  const auto scenes = bundledScenes();
  ASSERT_EQ(scenes.size(), 3u);
  EXPECT_EQ(scenes[0].name, "gz_gas_station");
  EXPECT_EQ(scenes[1].name, "gz_house_1");
  EXPECT_EQ(scenes[2].name, "gz_office_building");
  EXPECT_EQ(scenes[1].triangles, 1881);
  EXPECT_EQ(scenes[1].path, std::string(VANTAGE_SHARE_DIR) + "/scenes/gz_house_1.ply");
  EXPECT_NEAR(scenes[1].extents_m.x(), 16.49, 1e-9);
  EXPECT_NEAR(scenes[1].suggested_box.min_m.x(), -10.24, 1e-9);
  EXPECT_NEAR(scenes[1].suggested_box.max_m.z(), 9.69, 1e-9);
  EXPECT_EQ(defaultSceneName(), "gz_house_1");
}

TEST(Scene, EveryBundledMeshMatchesItsListing) {
  for (const auto& s : bundledScenes()) {
    const Scene scene = loadScene(s.name);
    EXPECT_EQ(static_cast<int>(scene.mesh.triangles.size()), s.triangles) << s.name;
    EXPECT_NEAR(scene.mesh_bounds.size().x(), s.extents_m.x(), 2e-3) << s.name;
    EXPECT_NEAR(scene.mesh_bounds.size().z(), s.extents_m.z(), 2e-3) << s.name;
    EXPECT_NEAR(scene.mesh_bounds.min_m.z(), 0.0, 1e-3) << s.name;
    EXPECT_EQ(scene.default_box.min_m, s.suggested_box.min_m);
  }
}

TEST(Scene, MeshFileGetsAMarginBox) {
  const Scene scene = loadScene(std::string(VANTAGE_TEST_DATA_DIR) + "/unit_cube.obj");
  EXPECT_EQ(scene.mesh.triangles.size(), 12u);
  EXPECT_EQ(scene.default_box.min_m, Eigen::Vector3d(-2, -2, 0));
  EXPECT_EQ(scene.default_box.max_m, Eigen::Vector3d(3, 3, 3));
}

TEST(Scene, MeshFileOnTheGroundIsMovedAndSaysBy) {
  // unit_cube.obj spans [0, 1]^3: centred in x-y, its floor already on the ground.
  MeshPlacement p;
  p.on_ground = true;
  p.scale = 2.0;
  const Scene scene = loadScene(std::string(VANTAGE_TEST_DATA_DIR) + "/unit_cube.obj", p);
  EXPECT_FALSE(scene.bundled);
  EXPECT_EQ(scene.moved_by_m, Eigen::Vector3d(-1, -1, 0));
  EXPECT_EQ(scene.mesh_bounds.min_m, Eigen::Vector3d(-1, -1, 0));
  EXPECT_EQ(scene.default_box.min_m, Eigen::Vector3d(-3, -3, 0));
  EXPECT_EQ(scene.default_box.max_m, Eigen::Vector3d(3, 3, 4));
}

TEST(Scene, BundledScenesTakeNoMeshOptions) {
  MeshPlacement p;
  p.up = MeshPlacement::Up::Y;
  EXPECT_THROW(loadScene("gz_house_1", p), ConfigError);
  MeshPlacement ground;
  ground.on_ground = true;  // already so: nothing moves
  const Scene a = loadScene("gz_house_1", ground), b = loadScene("gz_house_1");
  EXPECT_TRUE(a.bundled);
  EXPECT_EQ(a.moved_by_m, Eigen::Vector3d::Zero());
  EXPECT_EQ(a.mesh.vertices_m, b.mesh.vertices_m);
}

TEST(Scene, UnknownSceneIsNamed) {
  try {
    loadScene("gz_castle");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "scene \"gz_castle\": neither a bundled scene (gz_gas_station, gz_house_1, "
                           "gz_office_building) nor a mesh file (.ply, .obj, .stl, .gltf, .glb)");
  }
}

TEST(Scene, ShareDirHonoursTheEnvironment) {
  EXPECT_EQ(shareDir(), VANTAGE_SHARE_DIR);
  ::setenv("VANTAGE_SHARE", "/nonexistent/share", 1);
  EXPECT_EQ(shareDir(), "/nonexistent/share");
  EXPECT_THROW(bundledScenes(), InputError);
  ::unsetenv("VANTAGE_SHARE");
  EXPECT_EQ(shareDir(), VANTAGE_SHARE_DIR);
}

TEST(Scene, GroundTruthOfABoxIsItsShellAboveTheGroundLayer) {
  // Grid [-2,2] x [-2,2] x [0,3] at 0.5 m: ix = floor((x + 2) / 0.5). The box
  // [-0.75,0.75]^2 x [0.25,1.25] has faces in columns 2 and 5 (x, y) and layers 0 and 2 (z).
  // Layer 0 holds z = 0 (ground, excluded). Layer 1: the 4 x 4 ring without its 2 x 2 inside,
  // 12 voxels; layer 2: the whole top, 16 voxels.
  TriangleMesh box;
  for (int i = 0; i < 8; ++i)
    box.vertices_m.emplace_back(i & 1 ? 0.75f : -0.75f, i & 2 ? 0.75f : -0.75f, i & 4 ? 1.25f : 0.25f);
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    box.triangles.emplace_back(q[0], q[1], q[2]);
    box.triangles.emplace_back(q[0], q[2], q[3]);
  }
  const VoxelGrid grid(Box{Eigen::Vector3d(-2, -2, 0), Eigen::Vector3d(2, 2, 3)}, MapOptions{});
  ASSERT_EQ(grid.groundLayer(), 0);
  std::set<std::int64_t> expected;
  for (int ix = 2; ix <= 5; ++ix) {
    for (int iy = 2; iy <= 5; ++iy) {
      expected.insert(grid.index(ix, iy, 2));
      if (ix == 2 || ix == 5 || iy == 2 || iy == 5) expected.insert(grid.index(ix, iy, 1));
    }
  }
  ASSERT_EQ(expected.size(), 28u);
  const std::vector<std::int64_t> got = groundTruthSurfaceVoxels(box, grid);
  EXPECT_EQ(std::set<std::int64_t>(got.begin(), got.end()), expected);
  EXPECT_EQ(got.size(), 28u);  // unique
  EXPECT_TRUE(std::is_sorted(got.begin(), got.end()));
}

TEST(Scene, GroundTruthIgnoresTheOutsideAndTheGround) {
  TriangleMesh m;
  m.vertices_m = {{-10, -10, 0.1f}, {10, -10, 0.1f}, {0, 10, 0.1f}, {50, 50, 1}, {51, 50, 1}, {50, 51, 1}};
  m.triangles = {{0, 1, 2}, {3, 4, 5}};  // a big flat triangle in the ground layer; one far away
  const VoxelGrid grid(Box{Eigen::Vector3d(-2, -2, 0), Eigen::Vector3d(2, 2, 3)}, MapOptions{});
  EXPECT_TRUE(groundTruthSurfaceVoxels(m, grid).empty());
}

TEST(Scene, GroundTruthOfABundledSceneIsPlausible) {
  const BundledScene s = bundledScenes()[1];
  const Scene scene = loadScene(s.name);
  const VoxelGrid grid(s.suggested_box, MapOptions{});
  const auto voxels = groundTruthSurfaceVoxels(scene.mesh, grid);
  // The house's surface voxels lie within its bounds and none is in the ground layer.
  ASSERT_GT(voxels.size(), 500u);
  for (std::int64_t i : voxels) {
    EXPECT_FALSE(grid.isGround(i));
    const Eigen::Vector3d c = grid.center(i);
    EXPECT_TRUE((c.array() >= scene.mesh_bounds.min_m.array() - 0.5).all() &&
                (c.array() <= scene.mesh_bounds.max_m.array() + 0.5).all());
  }
}

}  // namespace
}  // namespace vantage::io
