// vantage_generate_scene as an operator runs it: exit codes, messages, and the file it leaves.

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "io/scene.h"

namespace {

struct Outcome {
  int code;         // exit code (-1 when killed by a signal)
  std::string out;  // standard output and standard error
};

Outcome runGenerator(const std::string& args) {
  const std::string cmd = std::string(VANTAGE_GENERATOR_BINARY) + " " + args + " 2>&1 < /dev/null";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::string folder() {
  const std::string dir = testing::TempDir() + "/generate_scene_" + std::to_string(::getpid());
  std::system(("mkdir -p " + dir).c_str());
  return dir;
}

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
  std::system(("rm -rf " + dir).c_str());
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
  std::system(("rm -rf " + dir).c_str());
}

TEST(GenerateScene, AnOutputThatCannotBeWrittenExitsThreeNamingThePath) {
  const Outcome r = runGenerator("--shape gable --out /nonexistent-folder/house.ply");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("/nonexistent-folder/house.ply"), std::string::npos) << r.out;
}

}  // namespace
