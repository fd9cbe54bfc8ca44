// The structure's box from a flight area alone, and the survey's start rule: boxes by hand.
#include "mission/site.h"

#include <string>

#include <gtest/gtest.h>

#include "core/error.h"

namespace vantage::mission {
namespace {

const std::vector<Eigen::Vector2d> kSquare60 = {{-30, -30}, {30, -30}, {30, 30}, {-30, 30}};

AreaOptions heights() {
  AreaOptions a;
  a.min_height_m = 0.0;
  a.max_height_m = 20.0;
  return a;
}

void expectBox(const Box& b, Eigen::Vector2d lo, Eigen::Vector2d hi) {
  EXPECT_NEAR(b.min_m.x(), lo.x(), 1e-12);
  EXPECT_NEAR(b.min_m.y(), lo.y(), 1e-12);
  EXPECT_NEAR(b.max_m.x(), hi.x(), 1e-12);
  EXPECT_NEAR(b.max_m.y(), hi.y(), 1e-12);
  EXPECT_EQ(b.min_m.z(), 0.0);
  EXPECT_EQ(b.max_m.z(), 20.0);
}

TEST(StructureBox, IsTheInsetRectangleWhenTheHomeIsClearOfIt) {
  // 60 m square inset 7 m: -23 .. 23; a home 8 m south of it keeps more than 7 m.
  expectBox(structureBoxFromArea(kSquare60, {0, -31, 0}, heights(), 7.0, 0.5, "area"), {-23, -23}, {23, 23});
}

TEST(StructureBox, LeavesOutTheSideOfAHomeNearTheRectangle) {
  // A home at (0, -25), 2 m south of the inset rectangle: east x 7..23 (16 x 46 = 736 m^2), west
  // -23..-7 (736), north y -18..23 (46 x 41 = 1886), south none: the north part.
  expectBox(structureBoxFromArea(kSquare60, {0, -25, 0}, heights(), 7.0, 0.5, "area"), {-23, -18}, {23, 23});
  // A home at (20, 0) inside it: east 27..23 (none), west -23..13 (36 x 46 = 1656), north
  // 7..23 (46 x 16), south -23..-7: the west part.
  expectBox(structureBoxFromArea(kSquare60, {20, 0, 0}, heights(), 7.0, 0.5, "area"), {-23, -23}, {13, 23});
  // The centre: four parts of 736 m^2, the first in the order east, west, north, south.
  expectBox(structureBoxFromArea(kSquare60, {0, 0, 0}, heights(), 7.0, 0.5, "area"), {7, -23}, {23, 23});
}

TEST(StructureBox, RefusesAnAreaWithNoRoomBesideTheHome) {
  // 20 m square inset 7 m: -3 .. 3; a home at its centre leaves no part 0.5 m wide.
  const std::vector<Eigen::Vector2d> small = {{-10, -10}, {10, -10}, {10, 10}, {-10, 10}};
  try {
    structureBoxFromArea(small, {0, 0, 0}, heights(), 7.0, 0.5, "area.polygon_latlon");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "mission.box_min_m");
    EXPECT_EQ(std::string(e.what()),
              "flight area area.polygon_latlon: the home (start) [0, 0, 0] leaves no part of the flight area at "
              "least 0.5 m wide beside it for the structure (kept 7 m from the start): give the structure's box, "
              "mission.box_min_m and mission.box_max_m");
  }
  // 14.2 m wide: 0.2 m left after the inset, less than a voxel.
  const std::vector<Eigen::Vector2d> thin = {{-7.1, -30}, {7.1, -30}, {7.1, 30}, {-7.1, 30}};
  EXPECT_THROW(structureBoxFromArea(thin, {0, -40, 0}, heights(), 7.0, 0.5, "area"), ConfigError);
}

TEST(SurveyStart, MustLieOutsideTheBoxFootprint) {
  MissionOptions m;  // box -14.5 .. 14.5, -16 .. 16
  m.start_m = Eigen::Vector3d(0, -23, 0);
  EXPECT_NO_THROW(checkStartOutsideBox(m));
  m.start_m = Eigen::Vector3d(0, -14, 0);  // under the box
  EXPECT_THROW(checkStartOutsideBox(m), ConfigError);
  m.start_m = Eigen::Vector3d(14.6, 0, 0);  // beside it
  EXPECT_NO_THROW(checkStartOutsideBox(m));
}

// The box -14.5 .. 14.5, -16 .. 16, 0 .. 25 against structures by hand: inside, below ground (not a
// face the map misses), and one beyond the east face by 1 m and the top by 3 m.
TEST(StructureBeyondBox, NamesEachFaceCrossedAndByHowMuch) {
  const Box box{Eigen::Vector3d(-14.5, -16, 0), Eigen::Vector3d(14.5, 16, 25)};
  EXPECT_EQ(structureBeyondBoxNote(Box{Eigen::Vector3d(-10, -10, 0), Eigen::Vector3d(10, 10, 20)}, box, 0.5), "");
  EXPECT_EQ(structureBeyondBoxNote(Box{Eigen::Vector3d(-10, -10, -3), Eigen::Vector3d(14.9, 10, 20)}, box, 0.5), "");
  EXPECT_EQ(structureBeyondBoxNote(Box{Eigen::Vector3d(-10, -10, 0), Eigen::Vector3d(15.5, 10, 28)}, box, 0.5),
            "warning: the structure reaches beyond the box: east (x max) by 1.00 m, top (z max) by 3.00 m. "
            "Only the box is mapped; what lies outside counts as free, so paths near those faces may pass "
            "through it: grow the box (--box or mission.box_*) to take it in");
}

// The bench's box (top 25 m) over a 7.7 m house: the hull's top at 30 m, the steepest ray 45 + 43
// = 88 deg down meets the roof at 22.3 / sin 88 deg = 22.31 m, beyond the 20 m range; a top of at
// most 7.7 + 20 sin 88 deg - 5 = 22.69 m avoids it. A 22 m top (roof at 19.31 m) is fine.
TEST(BoxAboveStructure, WarnsWhenTheHullsTopSeesNothingWithinRange) {
  Config c;
  c.mission.box = Box{Eigen::Vector3d(-14.5, -16, 0), Eigen::Vector3d(14.5, 16, 25)};
  EXPECT_EQ(boxAboveStructureNote(7.7, c),
            "warning: the box's top (z = 25.00 m) is 17.30 m above the structure's (7.70 m): from the hull's "
            "top (z = 30.00 m) the camera's steepest ray (88 deg down) meets the structure's top at 22.31 m, "
            "beyond camera.max_range_m = 20.00 m, so views up there see nothing (the planner learns it "
            "from their first frames, but those flights are spent); a box top of at most 22.69 m avoids "
            "it (--box or mission.box_max_m)");
  c.mission.box.max_m.z() = 22.0;
  EXPECT_EQ(boxAboveStructureNote(7.7, c), "");
  // A top of 22.695 m leaves 19.995 m to the roof: at 88 deg the ray is 20.007 m long, beyond the
  // range; a camera pitched 80 deg down sees straight down, 19.995 m, within it.
  c.mission.box.max_m.z() = 22.695;
  EXPECT_NE(boxAboveStructureNote(7.7, c), "");
  c.camera.mount_pitch_deg = 80;
  EXPECT_EQ(boxAboveStructureNote(7.7, c), "");
}

}  // namespace
}  // namespace vantage::mission
