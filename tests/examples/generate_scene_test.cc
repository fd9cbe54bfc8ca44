// vantage_generate_scene as an operator runs it: exit codes, messages, and the file it leaves.

#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "io/scene.h"
#include "tests/cli/run_vantage.h"
#include "tests/temp_dir.h"

namespace {

Outcome runGenerator(const std::string& args) {
  return runProgram(VANTAGE_GENERATOR_BINARY, args, std::string());
}

std::string folder() { return vantage_test::freshTempDir("examples", "generate_scene"); }

std::string contents(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(GenerateScene, WritesTheShapeAndSaysWhatItReadBack) {
  const std::string dir = folder(), path = dir + "/silo.ply";
  const Outcome r =
      runGenerator("--shape cylinder --length-m 12 --width-m 8 --height-m 20 --out " + path);
  EXPECT_EQ(r.code, 0) << r.out;
  // 48 sides: 48 triangles per cap and 96 on the wall.
  EXPECT_EQ(r.out, "cylinder: 12.000 x 8.000 x 20.000 m, 192 triangles, " + path + "\n");
  const vantage::io::Scene scene = vantage::io::loadScene(path);
  EXPECT_EQ(scene.mesh.triangles.size(), 192u);
}

// A bad field: exit 2, the field, the value and the rule named, and a file already at --out kept.
TEST(GenerateScene, ABadFieldExitsTwoNamingItAndKeepsTheFileThere) {
  const std::string dir = folder(), path = dir + "/bridge.ply";
  std::ofstream(path) << "an earlier file";
  const Outcome r =
      runGenerator("--shape bridge --height-m 10 --passage-height-m 10 --out " + path);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(
      r.out,
      "vantage_generate_scene: error: scene.passage_height_m = 10: must be < height_m (10) for "
      "a bridge\n");
  EXPECT_EQ(contents(path), "an earlier file");
  const Outcome shape = runGenerator("--shape dome --out " + path);
  EXPECT_EQ(shape.code, 2);
  EXPECT_NE(
      shape.out.find("scene.shape = \"dome\": must be one of box, l_shape, courtyard, u_shape, "
                     "tower, gable, cylinder, bridge"),
      std::string::npos)
      << shape.out;
}

TEST(GenerateScene, AnOutputThatCannotBeWrittenExitsThreeNamingThePath) {
  const Outcome r = runGenerator("--shape gable --out /nonexistent-folder/house.ply");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("/nonexistent-folder/house.ply"), std::string::npos) << r.out;
}

}  // namespace
