// vantage render: the frame files it writes and its exit codes.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "tests/cli/run_vantage.h"

#include "io/frame_io.h"

namespace {


std::string tempDir(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("vantage_render_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

TEST(RenderCommand, WritesTheThreeFrameFiles) {
  const std::string dir = tempDir("ok");
  // Straight down from 5 m over the ground next to the unit cube: every pixel at z-depth 5,
  // except those that see the cube's top (z = 1: depth 4).
  const Outcome r = runVantage("render --scene " + std::string(VANTAGE_TEST_DATA_DIR) +
                               "/unit_cube.ply --pose 0.5,0.5,5,0 --pitch-deg 90 --size 32 --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  const vantage::DepthFrame f = vantage::io::readDepthFrame(dir + "/depth.json");
  EXPECT_EQ(f.width, 32);
  EXPECT_NEAR(f.depth_m[0], 5.0, 0.0005);                // image corner: the ground
  EXPECT_NEAR(f.depth_m[16 * 32 + 16], 4.0, 0.0005);     // image centre: the cube's top
  const vantage::PointCloudFrame cloud = vantage::io::readPointCloudPly(dir + "/cloud.ply");
  EXPECT_EQ(cloud.points_m.size(), 32u * 32u);
  EXPECT_EQ(cloud.origin_m, Eigen::Vector3d(0.5, 0.5, 5));
  std::filesystem::remove_all(dir);
}

TEST(RenderCommand, BadPoseAndSceneGetTheirExitCodes) {
  const Outcome pose = runVantage("render --pose 1,2,3 --out " + tempDir("bad"));
  EXPECT_EQ(pose.code, 2);
  EXPECT_NE(pose.out.find("vantage: error: --pose = \"1,2,3\": must be four finite numbers x,y,z,yaw_deg"),
            std::string::npos)
      << pose.out;
  const Outcome scene = runVantage("render --scene no_such_scene --pose 1,2,3,0 --out " + tempDir("bad"));
  EXPECT_EQ(scene.code, 3);
  EXPECT_NE(scene.out.find("scene \"no_such_scene\": neither a bundled scene"), std::string::npos) << scene.out;
  EXPECT_FALSE(std::filesystem::exists(tempDir("bad")));
}

}  // namespace
