#include "examples/scene_generator.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numeric>
#include <ostream>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "core/error.h"
#include "io/mesh_io.h"
#include "io/scene.h"

namespace vantage::scenegen {
namespace {

struct Size {
  double length_m, width_m, height_m;
};

std::string sizeName(const Size& s) {
  char text[64];
  std::snprintf(text, sizeof text, "%gx%gx%g", s.length_m, s.width_m, s.height_m);
  return text;
}
void PrintTo(const Size& s, std::ostream* out) { *out << sizeName(s); }

// For the tower, `size.height_m` is the top of the tower and the podium a quarter of it; for the
// gable the ridge and the eaves three quarters of it; for the bridge the passage half of it. The
// sizes are exact in float, so volumes and bounds can be compared exactly (but for the
// cylinder's vertices, rounded to float off the axes).
SceneSpec specFor(const std::string& shape, const Size& size) {
  SceneSpec spec;
  spec.shape = shape;
  spec.length_m = size.length_m;
  spec.width_m = size.width_m;
  spec.height_m = size.height_m;
  spec.wing_m = size.width_m / 4;
  if (shape == "tower") {
    spec.height_m = size.height_m / 4;
    spec.tower_height_m = size.height_m;
  }
  if (shape == "gable") {
    spec.height_m = size.height_m * 3 / 4;
    spec.ridge_height_m = size.height_m;
  }
  if (shape == "bridge") {
    spec.wing_m = size.length_m / 4;
    spec.passage_height_m = size.height_m / 2;
  }
  return spec;
}

// V - E + F of each connected component (over shared vertices), in no particular order.
std::vector<int> eulerCharacteristics(const TriangleMesh& mesh) {
  std::vector<int> parent(mesh.vertices_m.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int v) {
    while (parent[v] != v) {
      parent[v] = parent[parent[v]];
      v = parent[v];
    }
    return v;
  };
  for (const auto& t : mesh.triangles) {
    parent[root(t.y())] = root(t.x());
    parent[root(t.z())] = root(t.x());
  }
  std::map<int, int> chi;         // root -> V + F
  std::map<int, int> half_edges;  // root -> 3 F, twice E on a closed mesh
  for (int v = 0; v < static_cast<int>(parent.size()); ++v) ++chi[root(v)];
  for (const auto& t : mesh.triangles) {
    ++chi[root(t.x())];
    half_edges[root(t.x())] += 3;
  }
  std::vector<int> out;
  for (const auto& [r, c] : chi) out.push_back(c - half_edges[r] / 2);
  return out;
}

class SceneShapeTest : public testing::TestWithParam<std::tuple<std::string, Size>> {
 protected:
  SceneSpec spec() const { return specFor(std::get<0>(GetParam()), std::get<1>(GetParam())); }
};

// Every directed edge once, its reverse once: closed, 2-manifold along edges, oriented
// consistently. Distinct vertex positions and non-degenerate triangles make that topology the
// geometry's too.
TEST_P(SceneShapeTest, IsClosedManifoldAndConsistentlyOriented) {
  const TriangleMesh mesh = makeScene(spec());
  ASSERT_FALSE(mesh.triangles.empty());
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : mesh.triangles) {
    for (int e = 0; e < 3; ++e) ++directed[{t[e], t[(e + 1) % 3]}];
    const Eigen::Vector3f a = mesh.vertices_m[t.x()], b = mesh.vertices_m[t.y()],
                          c = mesh.vertices_m[t.z()];
    EXPECT_GT((b - a).cross(c - a).norm(), 0.f) << "degenerate triangle";
  }
  for (const auto& [edge, count] : directed) {
    EXPECT_EQ(count, 1) << "edge " << edge.first << "-" << edge.second;
    const auto reverse = directed.find({edge.second, edge.first});
    ASSERT_NE(reverse, directed.end()) << "open edge " << edge.first << "-" << edge.second;
    EXPECT_EQ(reverse->second, 1);
  }
  std::set<std::tuple<float, float, float>> positions;
  for (const auto& v : mesh.vertices_m) positions.insert({v.x(), v.y(), v.z()});
  EXPECT_EQ(positions.size(), mesh.vertices_m.size()) << "two vertices at one position";
}

// One surface: a sphere (V - E + F = 2), or a torus (0) for the courtyard's ring (the bridge's
// arch is a bent bar: a sphere, its passage closed only by the ground).
TEST_P(SceneShapeTest, IsOneSurfaceOfTheShapesGenus) {
  const SceneSpec s = spec();
  const std::vector<int> chi = eulerCharacteristics(makeScene(s));
  EXPECT_EQ(chi, std::vector<int>{s.shape == "courtyard" ? 0 : 2});
}

TEST_P(SceneShapeTest, EnclosedVolumeIsTheFormulasAndPositive) {
  const SceneSpec s = spec();
  const double expected_m3 = analyticVolumeM3(s);
  const double volume_m3 = enclosedVolumeM3(makeScene(s));
  EXPECT_GT(volume_m3, 0) << "triangles face inwards";
  // The cylinder's float vertices are within 2^-24 of the polygon's: 1e-7 of its volume.
  EXPECT_NEAR(volume_m3, expected_m3, (s.shape == "cylinder" ? 1e-7 : 1e-9) * expected_m3);
}

TEST_P(SceneShapeTest, BoundsAreTheSpecsOnTheGroundAndCentred) {
  const SceneSpec s = spec();
  const TriangleMesh mesh = makeScene(s);
  const double top_m =
      s.shape == "tower" ? s.tower_height_m : (s.shape == "gable" ? s.ridge_height_m : s.height_m);
  EXPECT_EQ(mesh.boundsMin(), Eigen::Vector3d(-s.length_m / 2, -s.width_m / 2, 0).cast<float>());
  EXPECT_EQ(mesh.boundsMax(), Eigen::Vector3d(s.length_m / 2, s.width_m / 2, top_m).cast<float>());
}

TEST_P(SceneShapeTest, RoundTripsThroughPlyAsAScene) {
  const SceneSpec s = spec();
  const TriangleMesh mesh = makeScene(s);
  const std::string path = testing::TempDir() + "/scenegen_" + s.shape + "_" +
                           sizeName(std::get<1>(GetParam())) + ".ply";
  io::writePlyMesh(path, mesh);
  const io::Scene scene = io::loadScene(path);
  std::remove(path.c_str());
  EXPECT_FALSE(scene.bundled);
  EXPECT_EQ(scene.mesh.triangles.size(), mesh.triangles.size());
  EXPECT_EQ(scene.mesh_bounds.min_m, mesh.boundsMin().cast<double>());
  EXPECT_EQ(scene.mesh_bounds.max_m, mesh.boundsMax().cast<double>());
  EXPECT_EQ(enclosedVolumeM3(scene.mesh), enclosedVolumeM3(mesh));
}

INSTANTIATE_TEST_SUITE_P(ShapesAndSizes, SceneShapeTest,
                         testing::Combine(testing::Values("box", "l_shape", "courtyard", "u_shape",
                                                          "tower", "gable", "cylinder", "bridge"),
                                          testing::Values(Size{10, 8, 6}, Size{40, 30, 20},
                                                          Size{100, 60, 50})),
                         [](const testing::TestParamInfo<SceneShapeTest::ParamType>& info) {
                           return std::get<0>(info.param) + "_" + sizeName(std::get<1>(info.param));
                         });

TEST(SceneGeneratorTest, KnownShapesAreTheTestedOnes) {
  EXPECT_EQ(knownShapes(), (std::vector<std::string>{"box", "l_shape", "courtyard", "u_shape",
                                                     "tower", "gable", "cylinder", "bridge"}));
}

// The shapes that are not rectilinear: the gable's roof planes through the eaves and the ridge,
// the cylinder's vertices on its ellipse, its faces at 48 angles about z.
TEST(SceneGeneratorTest, GableRoofAndCylinderWallAreWhereTheirFormulasPutThem) {
  SceneSpec gable;
  gable.shape = "gable";
  gable.length_m = 20;
  gable.width_m = 10;
  gable.height_m = 6;
  gable.ridge_height_m = 10;
  const TriangleMesh roof = makeScene(gable);
  int sloped = 0;
  for (const auto& t : roof.triangles) {
    const Eigen::Vector3f a = roof.vertices_m[t.x()], b = roof.vertices_m[t.y()],
                          c = roof.vertices_m[t.z()];
    const Eigen::Vector3f n = (b - a).cross(c - a).normalized();
    if (std::abs(n.y()) < 1e-6f || std::abs(n.z()) < 1e-6f) continue;  // walls, floor, gable ends
    ++sloped;
    // Rise 4 m over a half width of 5 m, each side: normal (0, +-4, 5) / sqrt(41).
    EXPECT_NEAR(n.z(), 5 / std::sqrt(41.0), 1e-6);
    EXPECT_NEAR(std::abs(n.y()), 4 / std::sqrt(41.0), 1e-6);
    for (const Eigen::Vector3f& p : {a, b, c})
      EXPECT_NEAR(p.z(), 10 - 4 * std::abs(p.y()) / 5, 1e-5);  // on the roof's plane
  }
  EXPECT_EQ(sloped, 4);  // two triangles each side of the ridge

  SceneSpec round;
  round.shape = "cylinder";
  round.length_m = 30;
  round.width_m = 12;
  round.height_m = 25;
  const TriangleMesh wall = makeScene(round);
  std::set<int> angles_deg;
  for (const auto& v : wall.vertices_m) {
    if (std::abs(v.x()) < 1e-6f && std::abs(v.y()) < 1e-6f) continue;  // a cap's centre
    EXPECT_NEAR(std::pow(v.x() / 15, 2) + std::pow(v.y() / 6, 2), 1.0, 1e-6);
  }
  for (const auto& t : wall.triangles) {
    const Eigen::Vector3f a = wall.vertices_m[t.x()], b = wall.vertices_m[t.y()],
                          c = wall.vertices_m[t.z()];
    const Eigen::Vector3f n = (b - a).cross(c - a);
    if (std::abs(n.z()) > 1e-6f * n.norm()) continue;  // a cap
    angles_deg.insert(static_cast<int>(std::lround(std::atan2(n.y(), n.x()) * 180 / M_PI)));
  }
  EXPECT_EQ(angles_deg.size(), 48u);
}

TEST(SceneGeneratorTest, BoxIsTwelveTrianglesAndIgnoresTheWing) {
  SceneSpec spec;
  spec.wing_m = -1;
  spec.tower_height_m = 0;
  const TriangleMesh mesh = makeScene(spec);
  EXPECT_EQ(mesh.vertices_m.size(), 8u);
  EXPECT_EQ(mesh.triangles.size(), 12u);
}

TEST(SceneGeneratorTest, DefaultsMakeEveryShape) {
  for (const auto& shape : knownShapes()) {
    SceneSpec spec;
    spec.shape = shape;
    EXPECT_NO_THROW(spec.validate()) << shape;
    EXPECT_NEAR(enclosedVolumeM3(makeScene(spec)), analyticVolumeM3(spec),
                (shape == "cylinder" ? 1e-7 : 1e-9) * analyticVolumeM3(spec))
        << shape;
  }
}

struct BadSpec {
  const char* what;
  SceneSpec spec;
  const char* field;
  const char* message;
};

SceneSpec with(const std::string& shape, double length_m, double width_m, double height_m,
               double wing_m, double tower_height_m = 40) {
  SceneSpec s;
  s.shape = shape;
  s.length_m = length_m;
  s.width_m = width_m;
  s.height_m = height_m;
  s.wing_m = wing_m;
  s.tower_height_m = tower_height_m;
  return s;
}

SceneSpec withRidge(double height_m, double ridge_height_m) {
  SceneSpec s = with("gable", 10, 8, height_m, -1);  // a gable reads no wing
  s.ridge_height_m = ridge_height_m;
  return s;
}

SceneSpec withPassage(double wing_m, double passage_height_m) {
  SceneSpec s = with("bridge", 10, 8, 6, wing_m);
  s.passage_height_m = passage_height_m;
  return s;
}

TEST(SceneGeneratorTest, EachBadFieldIsAConfigErrorNamingFieldValueAndRule) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<BadSpec> cases = {
      {"unknown shape", with("dome", 10, 8, 6, 2), "scene.shape",
       "scene.shape = \"dome\": must be one of box, l_shape, courtyard, u_shape, tower, gable, "
       "cylinder, bridge"},
      {"negative length", with("box", -5, 8, 6, 2), "scene.length_m",
       "scene.length_m = -5: must be > 0"},
      {"zero width", with("box", 10, 0, 6, 2), "scene.width_m", "scene.width_m = 0: must be > 0"},
      {"nan height", with("l_shape", 10, 8, nan, 2), "scene.height_m",
       "scene.height_m = nan: must be a finite number"},
      {"zero wing", with("l_shape", 10, 8, 6, 0), "scene.wing_m", "scene.wing_m = 0: must be > 0"},
      {"l wing as wide as the footprint", with("l_shape", 10, 8, 6, 8), "scene.wing_m",
       "scene.wing_m = 8: must be < width_m (8) for an l_shape"},
      {"courtyard closed", with("courtyard", 40, 20, 6, 30), "scene.wing_m",
       "scene.wing_m = 30: must be < width_m / 2 (10) for a courtyard"},
      {"courtyard closed along x", with("courtyard", 16, 40, 6, 8), "scene.wing_m",
       "scene.wing_m = 8: must be < length_m / 2 (8) for a courtyard"},
      {"u arms touching", with("u_shape", 10, 8, 6, 5), "scene.wing_m",
       "scene.wing_m = 5: must be < length_m / 2 (5) for a u_shape"},
      {"u base as deep as the footprint", with("u_shape", 40, 8, 6, 9), "scene.wing_m",
       "scene.wing_m = 9: must be < width_m (8) for a u_shape"},
      {"tower as wide as the podium", with("tower", 10, 8, 6, 9, 20), "scene.wing_m",
       "scene.wing_m = 9: must be < width_m (8) for a tower"},
      {"tower not above the podium", with("tower", 10, 8, 6, 2, 6), "scene.tower_height_m",
       "scene.tower_height_m = 6: must be > height_m (6) for a tower"},
      {"infinite tower", with("tower", 10, 8, 6, 2, std::numeric_limits<double>::infinity()),
       "scene.tower_height_m", "scene.tower_height_m = inf: must be a finite number"},
      {"ridge at the eaves", withRidge(6, 6), "scene.ridge_height_m",
       "scene.ridge_height_m = 6: must be > height_m (6) for a gable"},
      {"nan ridge", withRidge(6, nan), "scene.ridge_height_m",
       "scene.ridge_height_m = nan: must be a finite number"},
      {"piers meeting", withPassage(5, 4), "scene.wing_m",
       "scene.wing_m = 5: must be < length_m / 2 (5) for a bridge"},
      {"no passage", withPassage(2, 0), "scene.passage_height_m",
       "scene.passage_height_m = 0: must be > 0"},
      {"passage through the deck", withPassage(2, 6), "scene.passage_height_m",
       "scene.passage_height_m = 6: must be < height_m (6) for a bridge"},
  };
  for (const auto& c : cases) {
    for (int call = 0; call < 3; ++call) {
      try {
        if (call == 0) c.spec.validate();
        if (call == 1) makeScene(c.spec);
        if (call == 2) analyticVolumeM3(c.spec);
        ADD_FAILURE() << c.what << ": no error (call " << call << ")";
      } catch (const ConfigError& e) {
        EXPECT_EQ(e.field(), c.field) << c.what;
        EXPECT_EQ(std::string(e.what()), c.message) << c.what;
      }
    }
  }
}

}  // namespace
}  // namespace vantage::scenegen
