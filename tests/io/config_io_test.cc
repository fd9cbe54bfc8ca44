#include "io/config_io.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace vantage::io {
namespace {

std::string errorOf(const std::string& text) {
  try {
    parseConfig(text, "m.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ConfigIo, DefaultsMatchTheModel) {
  const mission::Config c = parseConfig("", "m.yaml");
  EXPECT_EQ(c.map.voxel_size_m, 0.5);
  EXPECT_EQ(c.camera.fov_deg, 86.0);
  EXPECT_NEAR(c.camera.modelFocalPx(), 1093.8, 0.05);  // (2040/2)/tan(43 deg)
  EXPECT_EQ(c.camera.mount_pitch_deg, 45.0);
  EXPECT_EQ(c.camera.max_range_m, 20.0);
  EXPECT_EQ(c.map.sigma_max_sq_m2, 1e7);
  EXPECT_EQ(c.map.max_views_per_voxel, 10);
  EXPECT_EQ(c.hull.offset_m, 5.0);
  EXPECT_EQ(c.candidates.count, 100);
  EXPECT_EQ(c.cost.distance_weight_per_m, 1000.0);
  EXPECT_EQ(c.cost.turn_weight_per_rad, 30000.0);
  EXPECT_EQ(c.cost.obstacle_below_weight_min, 5000.0);
  EXPECT_EQ(c.cost.obstacle_below_weight_max, 6000.0);
  EXPECT_EQ(c.cost.start_distance_weight_max_per_m, 12000.0);
  EXPECT_EQ(c.cost.altitude_weight_min_per_m, 300.0);
  EXPECT_EQ(c.cost.altitude_weight_max_per_m, 4000.0);
  EXPECT_EQ(c.mission.cruise_speed_mps, 1.0);
}

TEST(ConfigIo, PrintedDefaultsReadBackIdentical) {
  const std::string yaml = configToYaml(mission::Config{}, true);
  const mission::Config c = parseConfig(yaml, "defaults.yaml");
  EXPECT_EQ(configToYaml(c, false), configToYaml(mission::Config{}, false));
  EXPECT_NE(yaml.find("time_limit_s: 1200.0  # "), std::string::npos);
}

TEST(ConfigIo, OverridesWin) {
  const mission::Config c =
      parseConfig("mission:\n  time_limit_s: 300\n  box_min_m: [-1, -2, 0]\ngain:\n"
                  "  model: proximity_count\n",
                  "m.yaml");
  EXPECT_EQ(c.mission.time_limit_s, 300.0);
  EXPECT_EQ(c.mission.box.min_m, Eigen::Vector3d(-1, -2, 0));
  EXPECT_EQ(c.gain.model, "proximity_count");
  EXPECT_EQ(c.mission.max_views, 40);  // untouched keys keep their defaults
}

TEST(ConfigIo, OverlayReportsTheKeysItSet) {
  mission::Config c;
  const auto keys = overlayConfig(c,
                                  "# box_min_m in a comment does not count\n"
                                  "mission:\n  box_max_m: [9, 9, 9]\n  seed: 4\n"
                                  "cost:\n  distance_weight_per_m: 10\n",
                                  "m.yaml");
  EXPECT_EQ(keys, (std::set<std::string>{"mission.box_max_m", "mission.seed", "cost.distance_weight_per_m"}));
  EXPECT_TRUE(overlayConfig(c, "", "empty.yaml").empty());
}

TEST(ConfigIo, WrongTypeNamesFileLineFieldAndRule) {
  EXPECT_EQ(errorOf("mission:\n  time_limit_s: abc\n"),
            "m.yaml:2: mission.time_limit_s = \"abc\": must be a number");
  EXPECT_EQ(errorOf("mission:\n  max_views: 2.5\n"),
            "m.yaml:2: mission.max_views = \"2.5\": must be a whole number");
  EXPECT_EQ(errorOf("mission:\n\n  start_m: [1, 2]\n"),
            "m.yaml:3: mission.start_m = a list: must be a list of three numbers [x, y, z]");
  EXPECT_EQ(errorOf("mission:\n  return_guarantee: maybe\n"),
            "m.yaml:2: mission.return_guarantee = \"maybe\": must be true or false");
}

TEST(ConfigIo, OutOfRange) {
  EXPECT_EQ(errorOf("cost:\n  distance_weight_per_m: 1\n  turn_weight_per_rad: -1\n"),
            "m.yaml:3: cost.turn_weight_per_rad = -1: must be >= 0");
  EXPECT_EQ(errorOf("camera:\n  fov_deg: 180\n"), "m.yaml:2: camera.fov_deg = 180: must be in (0, 180)");
}

TEST(ConfigIo, UnknownKeyAndSection) {
  EXPECT_EQ(errorOf("hull:\n  offset: 5\n"),
            "m.yaml:2: unknown key 'offset' in section 'hull' (valid: offset_m, alpha_m, refine_tolerance_m)");
  EXPECT_EQ(errorOf("hul:\n  offset_m: 5\n"),
            "m.yaml:1: unknown section 'hul' (valid: mission, home, map, camera, gain, cost, hull, "
            "candidates, paths, area)");
}

TEST(ConfigIo, InvertedBox) {
  EXPECT_EQ(errorOf("mission:\n  box_min_m: [0, 0, 0]\n  box_max_m: [10, -5, 10]\n"),
            "m.yaml:3: mission.box_max_m = [10, -5, 10]: y must be > mission.box_min_m y (0): the box "
            "is inverted or empty");
}

TEST(ConfigIo, BoxBeyondOctoMapsRangeOrTooLargeIsRejected) {
  mission::Config c;
  c.mission.box.min_m = {512335, 5403200, 0};  // UTM-like: not a local frame
  c.mission.box.max_m = {512355, 5403220, 20};
  c.mission.start_m = {512345, 5403195, 0};
  try {
    c.validate();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("must lie within 16383.5 m of the origin"), std::string::npos) << e.what();
  }
  c.mission.box.min_m = {-1000, -1000, 0};  // 4000 x 4000 x 100 voxels of 0.5 m
  c.mission.box.max_m = {1000, 1000, 50};
  c.mission.start_m = {0, -1001, 0};
  try {
    c.validate();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("holds 1.6e+09 voxels"), std::string::npos) << e.what();
  }
  c.map.voxel_size_m = 2.0;  // 1000 x 1000 x 25: within the limit
  EXPECT_NO_THROW(c.validate());
}

TEST(ConfigIo, NegativeTimeLimit) {
  EXPECT_EQ(errorOf("mission:\n  time_limit_s: -5\n"), "m.yaml:2: mission.time_limit_s = -5: must be > 0");
}

TEST(ConfigIo, BrokenYamlNamesItsLine) {
  const std::string e = errorOf("mission:\n  time_limit_s: [1\n  x: 2\n");
  EXPECT_EQ(e.rfind("m.yaml:3: invalid YAML: ", 0), 0u) << e;
}

TEST(ConfigIo, WrongGainModelListsTheValidNames) {
  EXPECT_EQ(errorOf("gain:\n  model: proximty\n"),
            "m.yaml:2: gain.model = \"proximty\": must be one of expected_uncertainty, proximity_count, "
            "vasquez_gomez, occlusion_aware, unobserved_voxel, rear_side_voxel, rear_side_entropy, "
            "average_entropy");
}

TEST(ConfigIo, ValidationWithoutAFileHasNoPrefix) {
  mission::Config c;
  c.mission.time_limit_s = -1;
  try {
    validateConfig(c);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "mission.time_limit_s = -1: must be > 0");
    EXPECT_EQ(e.field(), "mission.time_limit_s");
  }
}

}  // namespace
}  // namespace vantage::io
