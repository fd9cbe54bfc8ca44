#include "io/config_io.h"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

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
  const mission::Config c = parseConfig("mission:\n  seed: 1\n", "m.yaml");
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
  EXPECT_EQ(c.cost.turn_share, 1.0);  // docs/model.md 31: the default balance as it was
  EXPECT_EQ(c.gain.min_gain_share, 0.0);  // docs/model.md 32: no gain floor
  EXPECT_EQ(c.cost.obstacle_below_weight_min, 5000.0);
  EXPECT_EQ(c.cost.obstacle_below_weight_max, 6000.0);
  EXPECT_EQ(c.cost.start_distance_weight_max_per_m, 12000.0);
  EXPECT_EQ(c.cost.altitude_weight_min_per_m, 300.0);
  EXPECT_EQ(c.cost.altitude_weight_max_per_m, 4000.0);
  EXPECT_EQ(c.mission.cruise_speed_mps, 5.0);  // QGroundControl's multirotor default (docs/model.md 25)
  EXPECT_EQ(mission::MissionOptions::kModelCruiseSpeedMps, 1.0);  // MODEL 1, for compare and bench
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
  EXPECT_THROW(overlayConfig(c, "", "empty.yaml"), ConfigError);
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
  c.mission.start_m = {0, -23, 0};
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

TEST(ConfigIo, WrongEvaluationListsTheValidNames) {
  EXPECT_EQ(errorOf("gain:\n  evaluation: fast\n"),
            "m.yaml:2: gain.evaluation = \"fast\": must be one of screened, exhaustive, checked");
  EXPECT_EQ(errorOf("gain:\n  screen_ray_stride: 0\n"),
            "m.yaml:2: gain.screen_ray_stride = 0: must be in [1, 4096]");
  EXPECT_EQ(errorOf("cost:\n  time_terms: table\n"),
            "m.yaml:2: cost.time_terms = \"table\": must be one of shares, distance_units");
  EXPECT_EQ(errorOf("cost:\n  turn_share: -0.5\n"),
            "m.yaml:2: cost.turn_share = -0.5: must be in [0, 100]");
  EXPECT_EQ(errorOf("cost:\n  turn_share: 2\n"), "(no error)");  // docs/model.md 31
  EXPECT_EQ(errorOf("gain:\n  min_gain_share: 1.5\n"),
            "m.yaml:2: gain.min_gain_share = 1.5: must be in [0, 1]");
  EXPECT_EQ(errorOf("gain:\n  min_gain_share: 0.25\n"), "(no error)");  // docs/model.md 32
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


const char* kSections =
    "(mission, home, map, camera, gain, cost, hull, candidates, paths, area)";

TEST(ConfigIo, AnEmptyOrCommentOnlyFileIsRefused) {
  const std::string rule = std::string("m.yaml: the mission file is empty (no keys): it must be a map of sections ") +
                           kSections + "; 'vantage config --print-defaults' prints one";
  for (const char* text : {"", "   \n\n\t\n", "# only a comment\n  # and another\n", "---\n", "---\n...\n", "~\n", "null\n"})
    EXPECT_EQ(errorOf(text), rule) << '"' << text << '"';
}

TEST(ConfigIo, ATopLevelThatIsNotAMapIsRefused) {
  EXPECT_EQ(errorOf("- mission\n- home\n"),
            std::string("m.yaml:1: the mission file's top level is a list: it must be a map of sections ") + kSections);
  EXPECT_EQ(errorOf("\ntime_limit_s\n"),
            std::string("m.yaml:2: the mission file's top level is a scalar: it must be a map of sections ") + kSections);
}

TEST(ConfigIo, ASecondDocumentIsRefused) {
  // yaml-cpp's Load reads the first document only: the second one's keys would be dropped.
  EXPECT_EQ(errorOf("mission:\n  seed: 2\n---\nmission:\n  seed: 3\n"),
            "m.yaml:4: a second YAML document (after '---'): a mission file is one document");
  EXPECT_EQ(errorOf("---\nmission:\n  seed: 2\n"), "(no error)");  // one document, explicitly started
}

TEST(ConfigIo, DuplicateKeysAreRefusedAtAnyDepth) {
  // yaml-cpp 0.7 keeps both keys of a map: the last would win silently.
  EXPECT_EQ(errorOf("mission:\n  time_limit_s: 600\n  seed: 2\n  time_limit_s: 900\n"),
            "m.yaml:4: duplicate key \"mission.time_limit_s\" (first set on line 2)");
  EXPECT_EQ(errorOf("mission:\n  seed: 2\ncost:\n  distance_weight_per_m: 1\nmission:\n  seed: 3\n"),
            "m.yaml:5: duplicate key \"mission\" (first set on line 1)");
  EXPECT_EQ(errorOf("mission: {seed: 1, seed: 2}\n"),
            "m.yaml:1: duplicate key \"mission.seed\" (first set on line 1)");
  EXPECT_EQ(errorOf("mission:\n  seed: 1\n  \"seed\": 2\n"),
            "m.yaml:3: duplicate key \"mission.seed\" (first set on line 2)");
  EXPECT_EQ(errorOf("mission:\n  start_m: {x: 1,\n    x: 2}\n"),
            "m.yaml:3: duplicate key \"mission.start_m.x\" (first set on line 2)");
  EXPECT_EQ(errorOf("mission:\n  start_m: [{a: 1, a: 2}, 0, 0]\n"),
            "m.yaml:2: duplicate key \"mission.start_m[0].a\" (first set on line 2)");
  // The same key in two sections is no duplicate.
  EXPECT_EQ(errorOf("area:\n  max_height_m: 20\nmission:\n  max_altitude_m: 20\n"), "(no error)");
}

TEST(ConfigIo, KeysMustBeNames) {
  EXPECT_EQ(errorOf("[a, b]: 1\n"), "m.yaml:1: a key is a list: keys must be names");
  EXPECT_EQ(errorOf("mission:\n  seed: 1\n  {a: 1}: 2\n"), "m.yaml:3: a key in \"mission\" is a map: keys must be names");
}

TEST(ConfigIo, AliasesThatLoopOrRepeatAreWalkedOnce) {
  // A sequence holding itself: the key check must not loop; the reader refuses the value.
  EXPECT_EQ(errorOf("mission:\n  start_m: &x [*x, 0, 0]\n"),
            "m.yaml:2: mission.start_m = a list: must be a list of three numbers [x, y, z]");
  EXPECT_EQ(errorOf("mission:\n  box_min_m: &c [-5, -5, 0]\n  start_m: *c\n"), "(no error)");
}

// Every numeric option, as "section.key" with its type, through the options' own field lists.
struct NumericFields {
  std::vector<std::pair<std::string, char>> fields;  // 'd' double, 'i' int, 'u' uint64, 'v' vector
  std::string section;
  void operator()(const char* key, double&, const char*) { fields.emplace_back(section + "." + key, 'd'); }
  void operator()(const char* key, int&, const char*) { fields.emplace_back(section + "." + key, 'i'); }
  void operator()(const char* key, std::uint64_t&, const char*) { fields.emplace_back(section + "." + key, 'u'); }
  void operator()(const char* key, Eigen::Vector3d&, const char*) { fields.emplace_back(section + "." + key, 'v'); }
  void operator()(const char*, bool&, const char*) {}
  void operator()(const char*, std::string&, const char*) {}
  template <class Options>
  void operator()(const char* name, Options& options, const char*) {
    section = name;
    options.fields(*this);
  }
};

std::vector<std::pair<std::string, char>> numericFields() {
  mission::Config c;
  NumericFields f;
  c.sections(f);
  return f.fields;
}

// "section:\n  key: value\n" for "section.key".
std::string oneKey(const std::string& path, const std::string& value) {
  const auto dot = path.find('.');
  return path.substr(0, dot) + ":\n  " + path.substr(dot + 1) + ": " + value + "\n";
}

TEST(ConfigIo, EveryNumericOptionRefusesNonFiniteAndAbsurdValuesWithItsLine) {
  const auto fields = numericFields();
  ASSERT_EQ(fields.size(), 71u);  // a new option joins this test by itself; update the count
  for (const auto& [path, type] : fields) {
    for (const char* v : {".inf", "-.inf", ".nan", "1e308", "-1e308", "1e15", "-1e15"}) {
      const std::string value = type == 'v' ? std::string("[") + v + ", " + v + ", " + v + "]" : v;
      const std::string e = errorOf(oneKey(path, value));
      EXPECT_EQ(e.rfind("m.yaml:2: ", 0), 0u) << path << ": " << value << " -> " << e;
      EXPECT_NE(e.find(path), std::string::npos) << path << ": " << value << " -> " << e;
    }
    if (type == 'i') {  // every whole-number option has an upper bound below int's range
      const std::string e = errorOf(oneKey(path, "2000000000"));
      EXPECT_EQ(e.rfind("m.yaml:2: " + path + " = 2e+09: must be in [", 0), 0u) << e;
    }
  }
}

TEST(ConfigIo, NonFiniteNumbersAreRefused) {
  EXPECT_EQ(errorOf("mission:\n  time_limit_s: .inf\n"),
            "m.yaml:2: mission.time_limit_s = inf: must be a finite number");
  EXPECT_EQ(errorOf("cost:\n  turn_weight_per_rad: .nan\n"),
            "m.yaml:2: cost.turn_weight_per_rad = nan: must be a finite number");
  EXPECT_EQ(errorOf("mission:\n  start_m: [0, -.inf, 0]\n"),
            "m.yaml:2: mission.start_m = [0, -inf, 0]: must be three finite numbers");
  EXPECT_EQ(errorOf("mission:\n  time_limit_s: 1e999\n"),  // beyond double: not a number at all
            "m.yaml:2: mission.time_limit_s = \"1e999\": must be a number");
}

TEST(ConfigIo, AbsurdMagnitudesAreRefusedWithTheBoundAndItsUnit) {
  EXPECT_EQ(errorOf("mission:\n  time_limit_s: 1e308\n"),
            "m.yaml:2: mission.time_limit_s = 1e+308: must be <= 86400 s (24 h)");
  EXPECT_EQ(errorOf("mission:\n  seed: 3\n  reserve_s: 90000\n"),
            "m.yaml:3: mission.reserve_s = 90000: must be <= 86400 s (24 h)");
  EXPECT_EQ(errorOf("mission:\n  cruise_speed_mps: 150\n"),
            "m.yaml:2: mission.cruise_speed_mps = 150: must be <= 100 m/s (360 km/h)");
  EXPECT_EQ(errorOf("mission:\n  hover_per_view_s: 7200\n"),
            "m.yaml:2: mission.hover_per_view_s = 7200: must be <= 3600 s (1 h)");
  EXPECT_EQ(errorOf("mission:\n  max_altitude_m: 12000\n"),
            "m.yaml:2: mission.max_altitude_m = 12000: must be <= 10000 m (10 km above home)");
  EXPECT_EQ(errorOf("mission:\n  landing_tolerance_m: 500\n"),
            "m.yaml:2: mission.landing_tolerance_m = 500: must be <= 100 m");
  EXPECT_EQ(errorOf("mission:\n  start_m: [512345, 5403195, 0]\n"),
            "m.yaml:2: mission.start_m = [512345, 5.4032e+06, 0]: must lie within 100000 m (100 km) of the "
            "origin on every axis (local ENU metres, not UTM or lat/lon)");
  EXPECT_EQ(errorOf("area:\n  max_height_m: 2e4\n"),
            "m.yaml:2: area.max_height_m = 20000: must be <= 10000 m (10 km above home)");
  EXPECT_EQ(errorOf("camera:\n  max_range_m: 5000\n"), "m.yaml:2: camera.max_range_m = 5000: must be <= 1000 m (1 km)");
  EXPECT_EQ(errorOf("camera:\n  frame_rate_hz: 1e4\n"), "m.yaml:2: camera.frame_rate_hz = 10000: must be <= 1000 Hz");
  EXPECT_EQ(errorOf("map:\n  voxel_size_m: 500\n"), "m.yaml:2: map.voxel_size_m = 500: must be <= 100 m");
  EXPECT_EQ(errorOf("map:\n  sigma_max_sq_m2: 1e20\n"),
            "m.yaml:2: map.sigma_max_sq_m2 = 1e+20: must be <= 1e+12 m^2 (a 1000 km standard deviation)");
  EXPECT_EQ(errorOf("cost:\n  altitude_weight_max_per_m: 1e13\n"),
            "m.yaml:2: cost.altitude_weight_max_per_m = 1e+13: must be <= 1e+12 (Table 1's largest weight is 30000)");
  EXPECT_EQ(errorOf("hull:\n  offset_m: 2000\n"), "m.yaml:2: hull.offset_m = 2000: must be <= 1000 m (1 km)");
  EXPECT_EQ(errorOf("paths:\n  time_cap_s: 1e5\n"),
            "m.yaml:2: paths.time_cap_s = 100000: must be <= 3600 s (1 h per path query)");
  // Tiny spacings would make a path's frames or checks countless.
  EXPECT_EQ(errorOf("gain:\n  frame_spacing_m: 1e-300\n"),
            "m.yaml:2: gain.frame_spacing_m = 1e-300: must be >= 0.01 m (a predicted frame per cm of path at most)");
  EXPECT_EQ(errorOf("paths:\n  check_step_m: 0.001\n"),
            "m.yaml:2: paths.check_step_m = 0.001: must be 0 (voxel_size_m/2) or >= 0.01 m");
  // The box's corner beyond OctoMap's range names itself.
  EXPECT_EQ(errorOf("mission:\n  box_max_m: [1e308, 16, 25]\n").rfind("m.yaml:2: mission.box_max_m = [1e+308, 16, 25]: "
                                                                 "the box (min [-14.5, -16, 0]) must lie within 16383.5 m",
                                                                 0),
            0u);
}

TEST(ConfigIo, ARuleBetweenTwoFieldsNamesTheLineTheFileSet) {
  // The rule is max_height_m's, but the file set only min_height_m.
  EXPECT_EQ(errorOf("area:\n  max_height_m: 30\n  min_height_m: 40\n"),
            "m.yaml:2: area.max_height_m = 30: must be > area.min_height_m (40)");
  EXPECT_EQ(errorOf("mission:\n  seed: 1\narea:\n  min_height_m: 40\n"),
            "m.yaml:4: area.max_height_m = 30: must be > area.min_height_m (40)");
  EXPECT_EQ(errorOf("mission:\n  box_min_m: [20, 0, 0]\n"),
            "m.yaml:2: mission.box_max_m = [14.5, 16, 25]: x must be > mission.box_min_m x (20): the box is "
            "inverted or empty");
}

TEST(ConfigIo, ALargeRealSiteIsAccepted) {
  // A 2 km x 2 km site 100 m high at 2 m voxels, a 3 h flight of a fast drone with a long-range
  // sensor, and a 2.5 km corridor of 5000 voxels at 0.5 m: far inside every bound.
  EXPECT_EQ(errorOf("mission:\n  box_min_m: [-1000, -1000, 0]\n  box_max_m: [1000, 1000, 100]\n"
                    "  start_m: [0, -1010, 0]\n  time_limit_s: 10800\n  cruise_speed_mps: 15\n"
                    "  max_altitude_m: 500\n  max_views: 2000\n  reserve_s: 600\n"
                    "map:\n  voxel_size_m: 2.0\ncamera:\n  max_range_m: 200\n  frame_rate_hz: 60\n"
                    "hull:\n  offset_m: 20\ncandidates:\n  count: 1000\n  clearance_m: 5\n"
                    "gain:\n  frame_spacing_m: 10\n"),
            "(no error)");
  EXPECT_EQ(errorOf("mission:\n  box_min_m: [-1250, -5, 0]\n  box_max_m: [1250, 5, 10]\n  start_m: [0, -20, 0]\n"),
            "(no error)");
}

TEST(ConfigIo, RequireHomeNamesWhatIsMissing) {
  auto homeError = [](const std::string& text) -> std::string {
    mission::Config c;
    try {
      requireHome(overlayConfig(c, text, "m.yaml"), text, "m.yaml", "for plan");
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "(no error)";
  };
  const std::string rule =
      "a mission for plan must give home: {latitude_deg, longitude_deg, altitude_amsl_m} (the start "
      "point's WGS84 position); the example home near Bonn is not used";
  EXPECT_EQ(homeError("mission:\n  time_limit_s: 600\n"), "m.yaml: no home: " + rule);
  // A file cut after "home:" (an empty section keeps the defaults) names no home either.
  EXPECT_EQ(homeError("mission:\n  time_limit_s: 600\nhome:\n"), "m.yaml: no home: " + rule);
  EXPECT_EQ(homeError("mission:\n  seed: 1\nhome:\n  latitude_deg: 47.1\n"),
            "m.yaml:3: home: lacks longitude_deg, altitude_amsl_m: " + rule);
  EXPECT_EQ(homeError("home: {latitude_deg: 47.1, longitude_deg: 8.5, altitude_amsl_m: 420}\n"), "(no error)");
  try {
    requireHome({}, "", "", "for plan");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "no mission file: " + rule);
  }
}

}  // namespace
}  // namespace vantage::io
