// The default mission on buildings unlike the bundled houses, as an operator runs it: a shed
// smaller than the hull offset, an 80 m wall 4 m thick, a 60 m mast 8 m across, a tower of 6 m
// rising 40 m above a wide podium, two blocks apart, and an open single-sided sheet (not a
// closed solid). Issue 18's aim on unseen buildings: at least 95 % of the surface that the flight
// envelope can see is observed within the 40-view budget, and the vehicle lands with its 1 m
// clearance kept. The camera renders 64 x 64 px at 5 Hz to keep the runs short; the planner and
// every other option are the defaults.

#include <fstream>
#include <functional>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "examples/scene_generator.h"
#include "io/mesh_io.h"
#include "tests/cli/run_vantage.h"
#include "tests/temp_dir.h"

namespace vantage {
namespace {

TriangleMesh generated(const std::string& shape, double length_m, double width_m, double height_m,
                       const std::function<void(scenegen::SceneSpec&)>& more = {}) {
  scenegen::SceneSpec spec;
  spec.shape = shape;
  spec.length_m = length_m;
  spec.width_m = width_m;
  spec.height_m = height_m;
  if (more) more(spec);
  return scenegen::makeScene(spec);
}

// Two boxes, 10 x 10 x 8 m and 8 x 8 x 15 m, 17 m of open ground between them.
TriangleMesh twoBlocks() {
  TriangleMesh a = generated("box", 10, 10, 8), b = generated("box", 8, 8, 15);
  for (auto& v : a.vertices_m) v.x() -= 14.0f;
  const int base = static_cast<int>(a.vertices_m.size());
  for (auto v : b.vertices_m) a.vertices_m.push_back(v + Eigen::Vector3f(12.0f, 0.0f, 0.0f));
  for (const auto& t : b.triangles) a.triangles.push_back(t + Eigen::Vector3i::Constant(base));
  return a;
}

// A 12 x 6 m billboard in the x-z plane from 2 to 8 m above the ground: two triangles, one side.
TriangleMesh sheet() {
  TriangleMesh m;
  m.vertices_m = {{-6, 0, 2}, {6, 0, 2}, {-6, 0, 8}, {6, 0, 8}};
  m.triangles = {{0, 1, 2}, {1, 3, 2}};
  return m;
}

struct Building {
  std::string name;
  std::function<TriangleMesh()> mesh;
};

void PrintTo(const Building& b, std::ostream* os) { *os << b.name; }

class UnseenShape : public testing::TestWithParam<Building> {};

TEST_P(UnseenShape, TheDefaultMissionSeesWhatCanBeSeenAndLands) {
  const Building& b = GetParam();
  const std::string dir = vantage_test::freshTempDir("examples", "unseen_" + b.name);
  io::writePlyMesh(dir + "/scene.ply", b.mesh());
  const Outcome run = runVantage("simulate --scene " + dir + "/scene.ply --size 64 --frame-rate 5 --threads 1 "
                                 "--seed 1 -q --out " + dir + "/out");
  ASSERT_EQ(run.code, 0) << run.out;
  std::ifstream in(dir + "/out/summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  EXPECT_GE(s.at("final_surface_observed_frac").get<double>(), 0.95) << s.dump(2);
  EXPECT_LE(s.at("views").get<int>(), 40);
  EXPECT_TRUE(s.at("landed").get<bool>()) << s.dump(2);
  EXPECT_GE(s.at("min_clearance_to_mesh_m").get<double>(), 1.0) << s.dump(2);
  EXPECT_TRUE(s.at("status") == "explored" || s.at("status") == "view_budget") << s.dump(2);
}

INSTANTIATE_TEST_SUITE_P(
    Buildings, UnseenShape,
    testing::Values(Building{"shed_4m", [] { return generated("box", 4, 3, 3); }},
                    Building{"wall_80m", [] { return generated("box", 80, 4, 10); }},
                    Building{"mast_60m", [] { return generated("cylinder", 8, 8, 60); }},
                    Building{"spire_45m",
                             [] {
                               return generated("tower", 30, 30, 5, [](scenegen::SceneSpec& s) {
                                 s.wing_m = 6;
                                 s.tower_height_m = 45;
                               });
                             }},
                    Building{"two_blocks", twoBlocks}, Building{"open_sheet", sheet}),
    [](const testing::TestParamInfo<Building>& info) { return info.param.name; });

}  // namespace
}  // namespace vantage
