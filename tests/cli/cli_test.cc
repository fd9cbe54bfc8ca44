// Runs the vantage binary as an operator would: exit codes and messages.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/cli/run_vantage.h"

namespace {


std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(Cli, HelpListsSubcommandsAndExitsZero) {
  const Outcome r = runVantage("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("Subcommands:"), std::string::npos);
  EXPECT_NE(r.out.find("config"), std::string::npos);
  EXPECT_NE(r.out.find("Exit codes"), std::string::npos);
}

TEST(Cli, VersionExitsZero) {
  const Outcome r = runVantage("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out.rfind("vantage ", 0), 0u);
}

TEST(Cli, UnknownSubcommandIsAUsageError) {
  EXPECT_EQ(runVantage("frobnicate").code, 2);
  EXPECT_EQ(runVantage("").code, 2);  // a subcommand is required
  EXPECT_EQ(runVantage("config --no-such-flag").code, 2);
}

TEST(Cli, PrintedDefaultsPassTheCheck) {
  const Outcome defaults = runVantage("config --print-defaults");
  ASSERT_EQ(defaults.code, 0);
  const Outcome check = runVantage("config --check -", defaults.out);
  EXPECT_EQ(check.code, 0) << check.out;
  EXPECT_EQ(check.out, "<stdin>: ok\n");
}

TEST(Cli, BrokenYamlExitsTwoNamingFileAndLine) {
  const std::string path = writeTemp("broken.yaml", "mission:\n  time_limit_s: 100\n  box_min_m: [1, 2\n");
  const Outcome r = runVantage("config --check " + path);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("vantage: error: " + path + ":4: invalid YAML"), std::string::npos) << r.out;
}

TEST(Cli, BadValueExitsTwoWithTheRule) {
  const std::string path = writeTemp(
      "bad.yaml", "home: {latitude_deg: 47.1, longitude_deg: 8.5, altitude_amsl_m: 420}\nmission:\n  time_limit_s: -5\n");
  const Outcome r = runVantage("config --check " + path);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "vantage: error: " + path + ":3: mission.time_limit_s = -5: must be > 0\n");
}

TEST(Cli, StrictMissionFilesExitTwoNamingFileAndLine) {
  const std::string empty = writeTemp("empty.yaml", "# nothing but a comment\n");
  Outcome r = runVantage("config --check " + empty);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "vantage: error: " + empty +
                       ": the mission file is empty (no keys): it must be a map of sections (mission, home, map, "
                       "camera, gain, cost, hull, candidates, paths, area); 'vantage config --print-defaults' "
                       "prints one\n");
  const std::string twice = writeTemp("twice.yaml", "mission:\n  time_limit_s: 600\n  time_limit_s: 900\n");
  r = runVantage("config --check " + twice);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "vantage: error: " + twice + ":3: duplicate key \"mission.time_limit_s\" (first set on line 2)\n");
  // simulate reads the same way (and keeps the example home: it works in the local frame).
  r = runVantage("simulate --scene gz_house_1 --config " + twice + " --out " + testing::TempDir() + "/strict_sim");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "vantage: error: " + twice + ":3: duplicate key \"mission.time_limit_s\" (first set on line 2)\n");
  const std::string huge = writeTemp("huge.yaml", "mission:\n  time_limit_s: 1e308\n");
  r = runVantage("simulate --scene gz_house_1 --config " + huge + " --out " + testing::TempDir() + "/strict_sim");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "vantage: error: " + huge + ":2: mission.time_limit_s = 1e+308: must be <= 86400 s (24 h)\n");
}

TEST(Cli, MissingFileIsAnInputError) {
  const Outcome r = runVantage("config --check /nonexistent/mission.yaml");
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.out, "vantage: error: /nonexistent/mission.yaml: no such file\n");
}

TEST(Cli, BenchRunsOnAMeshFile) {
  // A glTF scene of three boxes (placed on the ground as simulate places it); a bundled scene
  // takes no mesh flags.
  const Outcome r = runVantage("bench --no-decisions --scene " + std::string(VANTAGE_TEST_DATA_DIR) +
                               "/gltf/three_boxes.glb");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* key : {"\"integrate_ms_256\"", "\"gain_ms_per_frame_dense\"", "\"ci_map_fusion_us_per_voxel\"",
                          "\"render_ms_256\"", "\"checksum\""})
    EXPECT_NE(r.out.find(key), std::string::npos) << key;
  EXPECT_EQ(r.out.find("decision_ms_median"), std::string::npos);  // --no-decisions
  const Outcome bundled = runVantage("bench --no-decisions --scene gz_house_1 --mesh-up y");
  EXPECT_EQ(bundled.code, 2);
  EXPECT_NE(bundled.out.find("scene \"gz_house_1\" is bundled"), std::string::npos) << bundled.out;
}

// --box moves the mission benchmark into the given box (one decision on a small glTF scene).
TEST(Cli, BenchDecidesInTheBoxItIsGiven) {
  const Outcome r = runVantage("bench --scene " + std::string(VANTAGE_TEST_DATA_DIR) +
                               "/gltf/three_boxes.glb --box -6,-6,0,6,6,6 --decisions 1");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\"decision_box_m\": [\n    -6.0,\n    -6.0,\n    0.0,\n    6.0,\n    6.0,\n    6.0\n  ]"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("\"decisions\": 1,"), std::string::npos);
  // The README's decision figures; one decision has no decision before it whose hull it could keep.
  for (const char* key : {"\"decision_ms_p90\"", "\"decision_ms_median_exhaustive\"", "\"decision_same_choice_frac\"",
                          "\"decision_setup_ms_median\"", "\"decision_hull_ms_median\"",
                          "\"decision_scoring_ms_median\"", "\"decision_hulls_reused\": 0,"})
    EXPECT_NE(r.out.find(key), std::string::npos) << key;
}

TEST(Cli, BenchRefusesABadBoxBeforeMeasuring) {
  const Outcome r = runVantage("bench --box 0,0,0,-1,1,1");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "vantage: error: --box_max_m = [-1, 1, 1]: x must be > --box_min_m x (0): the box is "
                   "inverted or empty\n");
  EXPECT_EQ(r.out.find("integrate_ms_256"), std::string::npos);  // nothing was measured
}

}  // namespace
