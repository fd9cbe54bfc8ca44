// What a new operator meets from the README alone (issue 19): the printed defaults leave the box
// to a prior or a flight area, a flight area alone plans, config --check makes every check plan
// makes, a large survey is not capped by the candidate count.
#include <regex>
#include <string>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "tests/cli/replan_test_support.h"

namespace {

using namespace replan_test;
namespace fs = std::filesystem;

const char* kHome = "home:\n  latitude_deg: 50.7260\n  longitude_deg: 7.0863\n  altitude_amsl_m: 60.0\n";

// The [x, y, z] of `key:` in a run.yaml.
Eigen::Vector3d yamlVector(const std::string& yaml, const std::string& key) {
  std::smatch m;
  const std::regex re("\\n  " + key + ": \\[([-0-9.e]+), ([-0-9.e]+), ([-0-9.e]+)\\]");
  if (!std::regex_search(yaml, m, re)) {
    ADD_FAILURE() << "no " << key << " in " << yaml.substr(0, 400);
    return Eigen::Vector3d::Constant(NAN);
  }
  return {std::stod(m[1]), std::stod(m[2]), std::stod(m[3])};
}

TEST(OperatorWorkflow, ThePrintedDefaultsLeaveTheBoxToThePrior) {
  const std::string dir = tempDir("defaults_prior");
  const Outcome defaults = runVantage("config --print-defaults", false);
  ASSERT_EQ(defaults.code, 0);
  EXPECT_NE(defaults.out.find("\n  # box_min_m: [-14.5, -16.0, 0.0]"), std::string::npos);
  EXPECT_NE(defaults.out.find("\n  # start_m: [0.0, -23.0, 0.0]"), std::string::npos);
  const std::string mission = writeFile(dir + "/mission.yaml", defaults.out);
  // With the bundled house as the prior the box is the house's (its suggested box, `vantage
  // scenes`: the mesh bounds + 2 m), the start 5 m south of it.
  const Outcome r = runVantage("plan --mission " + mission + " --prior gz_house_1 --views 1 -q --out " + dir + "/out");
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string run = readBytes(dir + "/out/run.yaml");
  const Eigen::Vector3d lo = yamlVector(run, "box_min_m"), hi = yamlVector(run, "box_max_m");
  EXPECT_NEAR(lo.x(), -10.24, 0.01);
  EXPECT_NEAR(lo.y(), -8.47, 0.01);
  EXPECT_NEAR(hi.z(), 9.69, 0.01);
  EXPECT_NEAR(yamlVector(run, "start_m").y(), -8.47 - 5.0, 0.01);
  // Without a prior the same file plans the default box.
  const Outcome survey = runVantage("plan --mission " + mission + " --out " + dir + "/survey");
  ASSERT_EQ(survey.code, 0) << survey.out;
  EXPECT_NEAR(yamlVector(readBytes(dir + "/survey/run.yaml"), "box_max_m").y(), 16.0, 1e-9);
}

// A flight area and no box: the polygon's rectangle inset 7 m, without the side of the home.
TEST(OperatorWorkflow, AFlightAreaAlonePlansWithTheHomeOutsideTheBox) {
  const std::string dir = tempDir("area_alone");
  // About 20 m south to 40 m north of home and 30 m either side (0.00018 deg of latitude =
  // 20.0 m, 0.000425 deg of longitude at 50.726 deg = 29.97 m).
  writeFile(dir + "/m.yaml", std::string(kHome) +
                                 "area:\n  polygon_latlon: \"50.72582,7.085875; 50.72582,7.086725; 50.72636,7.086725; "
                                 "50.72636,7.085875\"\n  max_height_m: 20.0\nmission:\n  max_views: 8\n");
  const Outcome check = runVantage("config --check " + dir + "/m.yaml");
  EXPECT_EQ(check.code, 0) << check.out;
  const Outcome r = runVantage("plan --mission " + dir + "/m.yaml --out " + dir + "/out");
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string run = readBytes(dir + "/out/run.yaml");
  const Eigen::Vector3d lo = yamlVector(run, "box_min_m"), hi = yamlVector(run, "box_max_m");
  // Home (the start) at (0, -23) lies in the inset rectangle, x -23 .. 23, y -13 .. 33 from home:
  // east and west parts 16 x 46 m, south 6 x 46, north 26 x 46 (y 7 .. 33 from home): the north.
  EXPECT_NEAR(lo.x(), -23.0, 0.1);
  EXPECT_NEAR(hi.x(), 23.0, 0.1);
  EXPECT_NEAR(lo.y(), -23.0 + 7.0, 1e-9);
  EXPECT_NEAR(hi.y(), -23.0 + 33.0, 0.1);
  EXPECT_EQ(lo.z(), 0.0);
  EXPECT_EQ(hi.z(), 20.0);
  EXPECT_NE(r.out.find("8 of mission.max_views 8 views"), std::string::npos) << r.out;
}

TEST(OperatorWorkflow, ConfigCheckRefusesWhatPlanRefuses) {
  const std::string dir = tempDir("check_as_plan");
  // A start under the box (the survey cannot take off there).
  writeFile(dir + "/under.yaml", std::string(kHome) + "mission:\n  start_m: [0.0, -10.0, 0.0]\n");
  const Outcome plan = runVantage("plan --mission " + dir + "/under.yaml --out " + dir + "/out");
  const Outcome check = runVantage("config --check " + dir + "/under.yaml");
  EXPECT_EQ(plan.code, 2) << plan.out;
  EXPECT_EQ(check.code, 2) << check.out;
  EXPECT_EQ(errorLine(check.out), dir + "/under.yaml:6: mission.start_m = [0, -10, 0] lies under the box, which is all "
                                        "unknown before the flight: no take-off is possible; put the start outside the "
                                        "box (or give a prior: plan --prior)");
  EXPECT_EQ(errorLine(plan.out), errorLine(check.out));
  EXPECT_FALSE(fs::exists(dir + "/out"));
  // A malformed inline polygon is a value of the mission file: exit 2 with its line.
  writeFile(dir + "/poly.yaml", std::string(kHome) + "area:\n  polygon_latlon: \"50.7,7.0; north\"\n");
  for (const char* command : {"config --check ", "plan --out x --mission "}) {
    const Outcome r = runVantage(std::string(command) + dir + "/poly.yaml");
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_EQ(errorLine(r.out).rfind(dir + "/poly.yaml:6: ", 0), 0u) << r.out;
  }
}

// max_views above candidates.count (100): the survey samples one place per view wanted.
TEST(OperatorWorkflow, ALargeSurveyIsNotCappedByTheCandidateCount) {
  const std::string dir = tempDir("survey_200");
  writeFile(dir + "/m.yaml", std::string(kHome) + "mission:\n  max_views: 200\n  time_limit_s: 7200.0\n");
  const Outcome r = runVantage("plan --mission " + dir + "/m.yaml --out " + dir + "/out");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("on 200 candidate places of the first hull"), std::string::npos) << r.out;
  const std::string plan = readBytes(dir + "/out/plan.json");
  std::size_t views = 0;
  for (std::size_t p = plan.find("\"view\""); p != std::string::npos; p = plan.find("\"view\"", p + 1)) ++views;
  EXPECT_GT(views, 100u);
}

}  // namespace
