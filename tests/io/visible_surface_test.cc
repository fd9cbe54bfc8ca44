#include "io/visible_surface.h"

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.h"
#include "io/scene.h"

namespace vantage::io {
namespace {

// The scenes below live in a 0.5 m map whose box starts at z = -0.25, so the ground layer is
// [-0.25, 0.25) and every face of every solid lies in the middle of a voxel layer or column
// (x = -5 is 8.5 voxels from the box's -9.25, z = 6 is 12.5 layers up): the surface voxels
// are unambiguous and a rendered end point on a face keys to the voxel the face passes through.
// The grids are built at the box corner itself, not on the OctoMap lattice, to keep that layout.
constexpr GridAlignment kCorner = GridAlignment::BoxCorner;
Box testBox() { return {Eigen::Vector3d(-9.25, -8.25, -0.25), Eigen::Vector3d(9.25, 8.25, 9.75)}; }

// A closed axis-aligned cuboid (12 triangles, bottom face included) appended to `mesh`.
void addCuboid(TriangleMesh& mesh, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  const int base = static_cast<int>(mesh.vertices_m.size());
  for (int i = 0; i < 8; ++i)
    mesh.vertices_m.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    mesh.triangles.emplace_back(base + q[0], base + q[1], base + q[2]);
    mesh.triangles.emplace_back(base + q[0], base + q[2], base + q[3]);
  }
}

// The 10 x 8 x 6 m building on the ground.
TriangleMesh building() {
  TriangleMesh m;
  addCuboid(m, {-5, -4, 0}, {5, 4, 6});
  return m;
}

mission::Config configFor(const Box& box) {
  mission::Config c;
  c.mission.box = box;
  c.mission.start_m = Eigen::Vector3d(0, box.min_m.y() - 5, 0);
  return c;
}

VisibleSurfaceOptions coarse() {
  VisibleSurfaceOptions o;
  o.spacing_m = 1.5;
  return o;
}

// Voxels of layer iz with keys x in [x0, x1], y in [y0, y1].
std::vector<std::int64_t> layer(const VoxelGrid& g, int iz, int x0, int x1, int y0, int y1) {
  std::vector<std::int64_t> out;
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix) out.push_back(g.index(ix, iy, iz));
  return out;
}

bool contains(const std::vector<std::int64_t>& sorted, std::int64_t i) {
  return std::binary_search(sorted.begin(), sorted.end(), i);
}

TEST(VisibleSurface, FrameSizeGivesAVoxelAtMaxRangeTwoPixels) {
  // 4 * 20 m * tan(43 deg) / 0.5 m = 149.2 -> 150 px.
  EXPECT_EQ(visibleSurfaceSizePx(CameraOptions{}, 0.5), 150);
  EXPECT_EQ(visibleSurfaceSizePx(CameraOptions{}, 1.0), 75);
}

TEST(VisibleSurface, BadOptionsNameTheField) {
  VisibleSurfaceOptions o;
  o.spacing_m = 0;
  try {
    o.validate();
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "visible_surface.spacing_m = 0: must be > 0");
  }
}

TEST(VisibleSurface, GroundTruthMapOccupiesTheSurfaceAndTheGroundLayer) {
  const VoxelGrid g = groundTruthMap(building(), testBox(), MapOptions{}, kCorner);
  std::int64_t occupied = 0;
  for (std::int64_t i = 0; i < g.size(); ++i) occupied += g.state(i) == VoxelState::Occupied ? 1 : 0;
  // Ground layer 37 x 33, plus the 1149 surface voxels above it (see the next test).
  EXPECT_EQ(occupied, 37 * 33 + 1149);
}

TEST(VisibleSurface, ClosedBuildingShowsExactlyItsWallsAndRoof) {
  const Box box = testBox();
  const VoxelGrid grid(box, MapOptions{}, kCorner);
  const VisibleSurface v = visibleSurfaceVoxels(building(), grid, configFor(box), coarse());
  // Keys: x -5..5 -> 8..28 (21), y -4..4 -> 8..24 (17), the roof z = 6 in layer 12. The bottom
  // face and the walls' lowest 0.25 m are in the ground layer, which the truth leaves out. Walls:
  // layers 1..11, a ring of 21 * 17 - 19 * 15 = 72 voxels each; roof layer: 21 * 17 = 357.
  EXPECT_EQ(v.truth_voxels, 11 * 72 + 357);
  EXPECT_GT(v.viewpoints, 100);
  EXPECT_EQ(v.size_px, 150);
  // Every wall and roof voxel is seen: none lies on a voxel boundary (no end point can key into
  // the neighbour), and the lowest wall layer is in view from the 2 m floor 5 m out.
  EXPECT_EQ(static_cast<std::int64_t>(v.voxels.size()), v.truth_voxels);
  EXPECT_TRUE(std::is_sorted(v.voxels.begin(), v.voxels.end()));
}

TEST(VisibleSurface, FacesOnVoxelBoundariesLoseOnlyVoxelsTheyTouchAlongALine) {
  // The usual layout: the box starts at z = 0 and the faces lie on voxel boundaries. The truth
  // keys a point on a boundary to the voxel above it (floor), so it also holds voxels the mesh
  // only touches along an edge: the roof edge on the +y wall (y = 4, z = 6: keys x 8..28 at y 24,
  // layer 12), on the +x wall (x = 5, z = 6: keys y 8..24 at x 28, layer 12) and the +x+y corner
  // (x 28, y 24, layers 1..12): 21 + 17 + 12 - 2 = 48 voxels no end point can fall in but by an
  // exact hit on the edge. Voxels a face touches with its area (the roof, the -x and -y walls)
  // are seen: end points on the face round to either side, and a voxel gets hundreds.
  const Box box{Eigen::Vector3d(-9, -8, 0), Eigen::Vector3d(9, 8, 10)};
  const VoxelGrid grid(box, MapOptions{}, kCorner);
  const VisibleSurface v = visibleSurfaceVoxels(building(), grid, configFor(box), coarse());
  EXPECT_EQ(v.truth_voxels, 1149);
  std::int64_t lost = 0;
  for (std::int64_t i : groundTruthSurfaceVoxels(building(), grid)) {
    if (contains(v.voxels, i)) continue;
    ++lost;
    const Eigen::Vector3i k = grid.key(i);
    const bool on_line = k.z() == 12 ? k.x() == 28 || k.y() == 24 : k.x() == 28 && k.y() == 24;
    EXPECT_TRUE(on_line) << "voxel " << k.transpose() << " unseen";
  }
  EXPECT_LE(lost, 48);
  EXPECT_GE(static_cast<std::int64_t>(v.voxels.size()), 1149 - 48);
}

TEST(VisibleSurface, CubeInsideAClosedBuildingIsNeverSeen) {
  const Box box = testBox();
  const VoxelGrid grid(box, MapOptions{}, kCorner);
  TriangleMesh mesh = building();
  addCuboid(mesh, {-2, -2, 1}, {2, 2, 4});
  const VisibleSurface v = visibleSurfaceVoxels(mesh, grid, configFor(box), coarse());
  // Inner cube keys x 14..22, y 12..20 (9 each), z 2..8 (7): 9 * 9 * 7 - 7 * 7 * 5 = 322 voxels.
  EXPECT_EQ(v.truth_voxels, 1149 + 322);
  EXPECT_EQ(static_cast<std::int64_t>(v.voxels.size()), 1149);
  for (std::int64_t i : v.voxels) {
    const Eigen::Vector3i k = grid.key(i);
    const bool inner = k.x() >= 14 && k.x() <= 22 && k.y() >= 12 && k.y() <= 20 && k.z() >= 2 && k.z() <= 8;
    EXPECT_FALSE(inner) << "inner cube voxel " << k.transpose() << " seen";
  }
}

TEST(VisibleSurface, GroundHidesWhatIsBuriedInIt) {
  // The box reaches 2.25 m below the ground (ground layer 4: [-0.25, 0.25)). A cube buried from
  // z = -2 to -1, keys x and y 12..24 (13 each), layers 0..2: 13 * 13 * 3 - 11 * 11 = 386 truth
  // voxels, all of them under the ground plane.
  const Box box{Eigen::Vector3d(-9.25, -8.25, -2.25), Eigen::Vector3d(9.25, 8.25, 9.75)};
  const VoxelGrid grid(box, MapOptions{}, kCorner);
  TriangleMesh mesh;
  addCuboid(mesh, {-3, -3, -2}, {3, 3, -1});
  const VisibleSurface v = visibleSurfaceVoxels(mesh, grid, configFor(box), coarse());
  EXPECT_EQ(v.truth_voxels, 386);
  EXPECT_GT(v.viewpoints, 100);
  EXPECT_TRUE(v.voxels.empty());
}

// Walls 10 x 8 x 4 m under a closed roof slab 14 x 12 m from z = 4 to 5: a 2 m overhang. The
// slab's bottom face is in layer 8 (keys x 4..32, y 4..28); its underside proper, away from the
// slab's edge (whose side faces share the outer ring) and outside the walls' footprint (x 8..28,
// y 8..24), is 27 * 23 - 21 * 17 = 264 voxels holding nothing but a face looking down.
TriangleMesh overhang() {
  TriangleMesh m;
  addCuboid(m, {-5, -4, 0}, {5, 4, 4});
  addCuboid(m, {-7, -6, 4}, {7, 6, 5});
  return m;
}

std::vector<std::int64_t> overhangUnderside(const VoxelGrid& g) {
  std::vector<std::int64_t> out;
  for (std::int64_t i : layer(g, 8, 5, 31, 5, 27)) {
    const Eigen::Vector3i k = g.key(i);
    if (!(k.x() >= 8 && k.x() <= 28 && k.y() >= 8 && k.y() <= 24)) out.push_back(i);
  }
  return out;
}

std::int64_t countSeen(const std::vector<std::int64_t>& voxels, const std::vector<std::int64_t>& seen) {
  return std::count_if(voxels.begin(), voxels.end(), [&](std::int64_t i) { return contains(seen, i); });
}

TEST(VisibleSurface, OverhangUndersideIsInTheTruthButUnseenByTheMountedCamera) {
  const Box box = testBox();
  const VoxelGrid grid(box, MapOptions{}, kCorner);
  const VisibleSurface v = visibleSurfaceVoxels(overhang(), grid, configFor(box), coarse());
  const std::vector<std::int64_t> under = overhangUnderside(grid);
  ASSERT_EQ(under.size(), 264u);
  const std::vector<std::int64_t> truth = groundTruthSurfaceVoxels(overhang(), grid);
  EXPECT_EQ(countSeen(under, truth), 264);
  // Mount pitch 45 deg, FOV 86 deg: the highest ray is ~2 deg below the horizontal, so no ray
  // meets a face looking down, at any flight altitude.
  EXPECT_EQ(countSeen(under, v.voxels), 0);
  // The slab's top (layer 10, 29 x 25) is all in view.
  EXPECT_EQ(countSeen(layer(grid, 10, 4, 32, 4, 28), v.voxels), 29 * 25);
}

TEST(VisibleSurface, LevelCameraSeesTheUndersideOnlyFromBelowIt) {
  const Box box = testBox();
  const VoxelGrid grid(box, MapOptions{}, kCorner);
  mission::Config config = configFor(box);
  config.camera.mount_pitch_deg = 0;  // rays up to 43 deg above the horizontal
  const std::vector<std::int64_t> under = overhangUnderside(grid);
  const VisibleSurface low = visibleSurfaceVoxels(overhang(), grid, config, coarse());
  // From the hull 5 m beyond the slab's edge, between the 2 m floor and 4 m, the whole underside
  // is within 43 deg above the horizontal and within range.
  EXPECT_EQ(countSeen(under, low.voxels), 264);
  // With the flight floor at 6 m, above the underside at 4 m, every ray meeting it would come from
  // below it: none is seen.
  config.mission.min_altitude_m = 6;
  const VisibleSurface high = visibleSurfaceVoxels(overhang(), grid, config, coarse());
  EXPECT_GT(high.viewpoints, 50);
  EXPECT_EQ(countSeen(under, high.voxels), 0);
}

TEST(VisibleSurface, RepeatsExactlyWhateverTheThreadCount) {
  const Box box = testBox();
  const VoxelGrid grid(box, MapOptions{}, kCorner);
  TriangleMesh mesh = overhang();
  addCuboid(mesh, {6, 4, 0}, {8, 7, 2});  // a shed under the eaves: partly hidden
  VisibleSurfaceOptions one = coarse(), two = coarse();
  one.threads = 1;
  two.threads = 2;
  const mission::Config config = configFor(box);
  const VisibleSurface a = visibleSurfaceVoxels(mesh, grid, config, two);
  const VisibleSurface b = visibleSurfaceVoxels(mesh, grid, config, two);
  const VisibleSurface c = visibleSurfaceVoxels(mesh, grid, config, one);
  EXPECT_EQ(a.voxels, b.voxels);
  EXPECT_EQ(a.voxels, c.voxels);
  EXPECT_EQ(a.viewpoints, c.viewpoints);
  EXPECT_EQ(a.hull_area_m2, c.hull_area_m2);
  EXPECT_LT(static_cast<std::int64_t>(a.voxels.size()), a.truth_voxels);
}

}  // namespace
}  // namespace vantage::io
