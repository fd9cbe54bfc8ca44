// A closed generated building seen by the simulated camera: nothing inside it is carved.

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/voxel_grid.h"
#include "examples/scene_generator.h"
#include "io/map_io.h"
#include "io/mesh_io.h"
#include "tests/cli/run_vantage.h"
#include "tests/temp_dir.h"

namespace vantage {
namespace {

// The default mission around a 10 m x 30 m silo of 48 sides. Its camera ray-casts the mesh with
// Embree; before the robust scene flag (io/sim_camera.cc), one of its rays passed between two
// triangles of the wall and carved a line of 25 voxels free inside (docs/performance.md).
TEST(ClosedScene, TheDefaultMissionCarvesNothingInsideASilo) {
  scenegen::SceneSpec spec;
  spec.shape = "cylinder";
  spec.length_m = spec.width_m = 10;
  spec.height_m = 30;
  const std::string dir = vantage_test::freshTempDir("examples", "closed_scene");
  io::writePlyMesh(dir + "/silo.ply", scenegen::makeScene(spec));
  const Outcome run =
      runVantage("simulate --scene " + dir + "/silo.ply --views 10 -q --out " + dir + "/out");
  ASSERT_EQ(run.code, 0) << run.out;
  const VoxelGrid map = io::loadMap(dir + "/out/map");
  // OctoMap's discretised update casts each ray to the centre of its end voxel, which can lie
  // behind the surface: the voxels within a voxel or two of the wall may be carved by design.
  // Deeper than 2 m nothing may be.
  constexpr double kDepthM = 2.0;
  int inside = 0, carved = 0;
  for (std::int64_t i = 0; i < map.size(); ++i) {
    const Eigen::Vector3d c = map.center(map.key(i));
    if (std::hypot(c.x(), c.y()) >= 5.0 * std::cos(M_PI / 48) - kDepthM || c.z() < kDepthM ||
        c.z() > 30.0 - kDepthM)
      continue;
    ++inside;
    if (map.state(i) != VoxelState::Unknown) {
      ++carved;
      ADD_FAILURE() << "voxel at " << c.transpose() << " inside the silo is known (state "
                    << static_cast<int>(map.state(i)) << ")";
      if (carved > 5) break;
    }
  }
  EXPECT_GT(inside, 4000);
  EXPECT_EQ(carved, 0);
}

}  // namespace
}  // namespace vantage
