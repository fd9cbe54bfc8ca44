#include "core/voxel_grid.h"

#include <cmath>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "core/error.h"

namespace vantage {
namespace {

std::string errorOf(const Box& box, const MapOptions& m) {
  try {
    VoxelGrid g(box, m);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// The caches' keys (GainScratch): the state revision moves with states and no-return counts, the
// occupancy revision with every log-odds change; writing the same value moves neither; a copy
// is another grid.
TEST(VoxelGrid, RevisionsFollowWhatChanged) {
  Box b;
  b.max_m = Eigen::Vector3d(2, 2, 2);
  VoxelGrid g(b, MapOptions{});
  auto revisions = [&] { return std::make_pair(g.stateRevision(), g.occupancyRevision()); };
  auto r = revisions();
  g.setLogOdds(0, -0.4f);  // unknown -> free
  EXPECT_GT(g.stateRevision(), r.first);
  EXPECT_GT(g.occupancyRevision(), r.second);
  r = revisions();
  g.setLogOdds(0, -2.0f);  // free -> free, another occupancy
  EXPECT_EQ(g.stateRevision(), r.first);
  EXPECT_GT(g.occupancyRevision(), r.second);
  r = revisions();
  g.setLogOdds(0, -2.0f);  // the same value
  EXPECT_EQ(revisions(), r);
  g.addNoReturnFrame(1);  // a count: the state revision only
  EXPECT_GT(g.stateRevision(), r.first);
  EXPECT_EQ(g.occupancyRevision(), r.second);
  const VoxelGrid copy = g;
  EXPECT_NE(copy.instanceId(), g.instanceId());
}

TEST(VoxelGrid, ABoxThatWouldNotFitInMemoryIsRefusedBeforeAllocation) {
  const double have = physicalMemoryBytes();
  ASSERT_GT(have, 0);
  // A cube whose voxels need twice this machine's memory at kPlannerBytesPerVoxel.
  const double voxels = 2.0 * have / kPlannerBytesPerVoxel;
  if (voxels > 2e9) GTEST_SKIP() << "this machine has more memory than the 2e9-voxel cap covers";
  MapOptions m;
  m.voxel_size_m = 0.1;
  const double side = std::ceil(std::cbrt(voxels)) * m.voxel_size_m;
  Box b;
  b.min_m = Eigen::Vector3d(0, 0, 0);
  b.max_m = Eigen::Vector3d(side, side, side);
  const std::string e = errorOf(b, m);  // a throw, not a std::bad_alloc or an OOM kill
  EXPECT_NE(e.find("Vantage would need"), std::string::npos) << e;
  EXPECT_NE(e.find("GB, more than this machine's"), std::string::npos) << e;
  EXPECT_NE(e.find("give a larger map.voxel_size_m or a smaller box"), std::string::npos) << e;
  // A box of a hundredth of the memory is allocated.
  const double small_side = std::floor(std::cbrt(0.01 * have / kPlannerBytesPerVoxel)) * m.voxel_size_m;
  b.max_m = Eigen::Vector3d(small_side, small_side, small_side);
  EXPECT_EQ(errorOf(b, m), "");
}

}  // namespace
}  // namespace vantage
