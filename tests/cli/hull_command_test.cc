// vantage hull, run as an operator would.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/cli/run_vantage.h"

#include "core/voxel_grid.h"
#include "io/map_io.h"

namespace {


std::vector<std::string> lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// The numbers of a CSV row.
std::vector<double> numbers(const std::string& row_text) {
  std::stringstream row(row_text);
  std::vector<double> v;
  for (std::string cell; std::getline(row, cell, ',');) v.push_back(std::stod(cell));
  return v;
}

TEST(HullCommand, SceneWritesHullCandidatesAndPoints) {
  const std::string dir = testing::TempDir() + "/hull_scene";
  const Outcome r = runVantage("hull --scene gz_house_1 --seed 3 --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  const std::vector<std::string> csv = lines(dir + "/candidates.csv");
  ASSERT_EQ(csv.size(), 101u) << r.out;
  EXPECT_EQ(csv[0], "x_m,y_m,z_m,yaw_deg,pitch_deg,clearance_m");
  for (std::size_t i = 1; i < csv.size(); ++i) {
    const std::vector<double> v = numbers(csv[i]);
    ASSERT_EQ(v.size(), 6u) << csv[i];
    EXPECT_GE(v[2], 2.0) << csv[i];         // above the minimum flight altitude
    EXPECT_NEAR(v[4], 45.0, 1e-9);          // mount pitch
    EXPECT_GE(v[5], 1.0) << csv[i];         // clearance
    EXPECT_LE(std::abs(v[3]), 180.0);
  }
  const std::vector<std::string> points = lines(dir + "/input_points.ply");
  ASSERT_GT(points.size(), 10u);
  EXPECT_EQ(points[0], "ply");
  std::ifstream hull(dir + "/hull.ply", std::ios::binary);
  std::string magic;
  std::getline(hull, magic);
  EXPECT_EQ(magic, "ply");
  // Same seed, same candidates.
  const std::string again = testing::TempDir() + "/hull_scene_again";
  ASSERT_EQ(runVantage("hull --scene gz_house_1 --seed 3 --out " + again).code, 0);
  EXPECT_EQ(lines(again + "/candidates.csv"), csv);
}

TEST(HullCommand, SavedUnknownMapWrapsItsBox) {
  vantage::Box box;
  box.min_m = {0, 0, 0};
  box.max_m = {6, 5, 4};
  vantage::VoxelGrid grid(box, vantage::MapOptions{});  // unknown but for one corner voxel
  grid.setLogOdds(grid.index(0, 0, 0), grid.occupiedThresholdLogOdds() - 1.0f);
  const std::string stem = testing::TempDir() + "/unknown_map";
  vantage::io::saveMap(grid, stem);
  const std::string dir = testing::TempDir() + "/hull_map";
  const Outcome r = runVantage("hull --map " + stem + " --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  // The outer voxel layer of a 12 x 10 x 8 grid (960 - 480 = 480) less the free corner.
  EXPECT_NE(r.out.find("479 boundary voxels wrapped"), std::string::npos) << r.out;
}

// A mesh in projected coordinates, 412 m above its datum: placed on the ground at the origin,
// the hull and its candidates are around the origin and the operator is told the move.
TEST(HullCommand, AFarMeshFileIsPlacedOnTheGround) {
  const std::string mesh = testing::TempDir() + "/far_box.obj";
  {
    std::ofstream obj(mesh);
    for (int c = 0; c < 8; ++c)
      obj << "v " << ((c & 1) ? 512353.0 : 512337.0) << " " << ((c & 2) ? 5403216.0 : 5403204.0) << " "
          << ((c & 4) ? 421.0 : 412.0) << "\n";
    obj << "f 1 2 4 3\nf 5 6 8 7\nf 1 2 6 5\nf 3 4 8 7\nf 1 3 7 5\nf 2 4 8 6\n";
  }
  const std::string dir = testing::TempDir() + "/hull_far";
  const Outcome r = runVantage("hull --scene " + mesh + " --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("moved by (-512345.00, -5403210.00, -412.00) m"), std::string::npos) << r.out;
  const std::vector<std::string> csv = lines(dir + "/candidates.csv");
  ASSERT_GT(csv.size(), 50u) << r.out;
  for (std::size_t i = 1; i < csv.size(); ++i) {
    const std::vector<double> v = numbers(csv[i]);
    // The box is the 16 x 12 x 9 m building plus 2 m; the hull wraps it (and the ground layer)
    // at 5 m, a few metres more where the wrap rounds the slab's edges. Unplaced, they would be
    // half a million metres away.
    EXPECT_LE(std::hypot(v[0], v[1]), 25.0) << csv[i];
    EXPECT_LE(v[2], 20.0) << csv[i];
  }
}

TEST(HullCommand, AGltfSceneIsReadZUpAndPlaced) {
  // three_boxes.glb: obj2gltf's y-up copy of a 10 x 12 x 9 m z-up OBJ with its corner at the origin.
  const std::string dir = testing::TempDir() + "/hull_gltf";
  const Outcome r =
      runVantage("hull --scene " + std::string(VANTAGE_TEST_DATA_DIR) + "/gltf/three_boxes.glb --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("moved by (-5.00, -6.00, +0.00) m"), std::string::npos) << r.out;
  const std::vector<std::string> csv = lines(dir + "/candidates.csv");
  ASSERT_EQ(csv.size(), 101u) << r.out;
  for (std::size_t i = 1; i < csv.size(); ++i) {
    const std::vector<double> v = numbers(csv[i]);
    // Around the building and at most hull offset + 2 m above its 9 m top (turned the wrong way
    // the building would be 12 m tall).
    EXPECT_LE(std::hypot(v[0], v[1]), 20.0) << csv[i];
    EXPECT_LE(v[2], 9.0 + 2.0 + 5.0 + 1.0) << csv[i];
  }
}

TEST(HullCommand, BadInvocationsExitWithTheRightCode) {
  const std::string dir = testing::TempDir() + "/hull_bad";
  Outcome r = runVantage("hull --out " + dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("give exactly one of --map MAP and --scene NAME|FILE"), std::string::npos);
  r = runVantage("hull --scene gz_house_1 --box 0,0,0,5,0.2,5 --out " + dir);
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.out.find("vantage: error: map box is 0.2 m along y: it must be at least one voxel (0.5 m)"),
            std::string::npos)
      << r.out;
  r = runVantage("hull --scene gz_house_1 --box 5,0,0,0,5,5 --out " + dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("the box is inverted or empty"), std::string::npos) << r.out;
  r = runVantage("hull --scene gz_house_1 --alpha -1 --out " + dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("hull.alpha_m = -1: must be > 0"), std::string::npos) << r.out;
  r = runVantage("hull --map /nonexistent/map --out " + dir);
  EXPECT_EQ(r.code, 3);
}

}  // namespace
