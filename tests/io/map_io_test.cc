#include "io/map_io.h"
#include "io/atomic_file.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "core/error.h"
#include "core/map_update.h"
#include "core/octomap_convert.h"
#include "core/synthetic.h"
#include "input_error_test.h"
#include "temp_dir_test.h"

namespace vantage::io {
namespace {

namespace fs = std::filesystem;

class MapIoTest : public test_support::TempDirTest {
 protected:
  static const VoxelGrid& state() {
    static const VoxelGrid g = makeBenchmarkState(MapOptions{}, CameraOptions{}, 32);
    return g;
  }
  static std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  static void spit(const fs::path& p, const std::string& s) {
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out << s;
  }
  std::string loadError(const std::string& stem) {
    return test_support::inputErrorOf([&] { loadMap(stem); }, "");
  }
};

TEST_F(MapIoTest, RoundTripIsBitForBit) {
  const std::string stem = (dir_ / "map").string();
  ASSERT_GT(state().numSlots(), 100);
  saveMap(state(), stem + ".vmap");
  EXPECT_TRUE(fs::exists(stem + ".ot"));
  EXPECT_TRUE(fs::exists(stem + ".vmap"));
  const VoxelGrid loaded = loadMap(stem);
  EXPECT_TRUE(loaded == state());
  EXPECT_TRUE(loadMap(stem + ".ot") == state());
  // The information derived from each covariance (not saved) comes back bit for bit too, so a
  // loaded map gives the same gains.
  EXPECT_EQ(loaded.surfaceInformationArray(), state().surfaceInformationArray());
  // The surface points are where the hits lay (docs/model.md 29), not the centres, and come back.
  int off_centre = 0;
  for (std::int32_t s = 0; s < state().numSlots(); ++s)
    off_centre += (state().surfacePoint(s) - state().center(state().slotVoxel(s)).cast<float>()).norm() > 1e-4f;
  EXPECT_GT(off_centre, state().numSlots() / 2);
  // The .ot is a standard OcTree (what octovis opens) with the occupancy of the map.
  std::unique_ptr<octomap::AbstractOcTree> t(octomap::AbstractOcTree::read(stem + ".ot"));
  auto* tree = dynamic_cast<octomap::OcTree*>(t.get());
  ASSERT_NE(tree, nullptr);
  std::size_t occupied = 0;
  for (auto it = tree->begin_leafs(); it != tree->end_leafs(); ++it) occupied += tree->isNodeOccupied(*it);
  std::size_t expected = 0;
  for (std::int64_t i = 0; i < state().size(); ++i) expected += state().state(i) == VoxelState::Occupied;
  EXPECT_EQ(occupied, expected);
}

TEST_F(MapIoTest, KeepsPreviousCheckpoint) {
  const std::string stem = (dir_ / "map").string();
  saveMap(state(), stem);
  EXPECT_FALSE(fs::exists(stem + ".prev.vmap"));  // nothing to keep on the first save
  const std::string first = slurp(stem + ".vmap");
  VoxelGrid changed = state();
  changed.setLogOdds(0, logit(0.3));
  saveMap(changed, stem);
  EXPECT_EQ(slurp(stem + ".prev.vmap"), first);
  EXPECT_TRUE(loadMap(stem) == changed);
  EXPECT_TRUE(loadMap(previousMapStem(stem)) == state());  // the previous checkpoint is a map
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
}

TEST_F(MapIoTest, AnEmptyMapRoundTrips) {
  // A new map before its first frame: OctoMap writes no node data for an empty tree.
  const std::string stem = (dir_ / "empty").string();
  const VoxelGrid empty(state().box(), state().options());
  saveMap(empty, stem);
  EXPECT_TRUE(loadMap(stem) == empty);
}

TEST_F(MapIoTest, ADeviceIsNotReadForever) {
  // /dev/zero as a depth frame's image (or any file readFile reads) would be read until memory
  // runs out.
  try {
    readFile("/dev/zero");
    ADD_FAILURE() << "/dev/zero was read";
  } catch (const InputError& err) {
    EXPECT_STREQ(err.what(), "/dev/zero: is a device or a socket, not a file");
  }
}

TEST_F(MapIoTest, ErrorsInsideTheDataNameTheFile) {
  // A map the fuzzer made: the checksum holds, a stored view is NaN.
  const std::string stem = std::string(VANTAGE_TEST_DATA_DIR) + "/fuzz_regressions/map/non_finite_stored_view";
  const std::string e = loadError(stem);
  EXPECT_EQ(e.rfind("map file " + stem + ".vmap: map surface voxel ", 0), 0u) << e;
  EXPECT_NE(e.find("non-finite stored view"), std::string::npos) << e;
}

TEST_F(MapIoTest, ANonFiniteSurfacePointIsRefused) {
  // The surface rule reads the point (a NaN would make a confirmed voxel uncarvable): refused.
  VoxelGrid g = state();
  std::vector<Eigen::Vector3f> points = g.surfacePointArray();
  points[3] = Eigen::Vector3f(std::nanf(""), 0.0f, 0.0f);
  const std::string e = test_support::inputErrorOf(
      [&] {
        g.restore(g.logOddsArray(), g.stateArray(), g.slotVoxelArray(), g.covarianceArray(),
                  g.numViewsArray(), g.viewArray(), points, g.confirmedArray(),
                  g.lastMissCameraArray());
      },
      "");
  EXPECT_EQ(e, "map surface voxel 3 has a non-finite surface point");
}

TEST_F(MapIoTest, TheVmapAloneIsTheMap) {
  // Loading never reads the .ot: a missing or stale one changes nothing.
  const std::string stem = (dir_ / "map").string();
  saveMap(state(), stem);
  fs::remove(stem + ".ot");
  EXPECT_TRUE(loadMap(stem) == state());
  spit(stem + ".ot", "stale");
  EXPECT_TRUE(loadMap(stem + ".ot") == state());
}

TEST_F(MapIoTest, RejectsTruncatedFiles) {
  const std::string stem = (dir_ / "map").string();
  saveMap(state(), stem);
  const std::string vmap = slurp(stem + ".vmap");
  spit(stem + ".vmap", vmap.substr(0, vmap.size() / 2));
  const std::string e1 = loadError(stem);
  EXPECT_NE(e1.find(stem + ".vmap is truncated"), std::string::npos) << e1;
  spit(stem + ".vmap", vmap.substr(0, 10));
  EXPECT_NE(loadError(stem).find("truncated"), std::string::npos);
  // Cut inside the embedded octree (it starts after the 100-byte header and its size).
  spit(stem + ".vmap", vmap.substr(0, 200));
  const std::string e2 = loadError(stem);
  EXPECT_NE(e2.find("truncated"), std::string::npos) << e2;
}

TEST_F(MapIoTest, RejectsUnknownVersionAndCorruption) {
  const std::string stem = (dir_ / "map").string();
  saveMap(state(), stem);
  std::string vmap = slurp(stem + ".vmap");
  std::string bad = vmap;
  bad[8] = 99;  // version field after the 8-byte magic
  bad[9] = bad[10] = bad[11] = 0;
  spit(stem + ".vmap", bad);
  EXPECT_EQ(loadError(stem),
            "map file " + stem + ".vmap has format version 99; this build reads versions 1 to 5");
  bad = vmap;
  bad[bad.size() / 2] ^= 0x5a;
  spit(stem + ".vmap", bad);
  EXPECT_EQ(loadError(stem), "map file " + stem + ".vmap is corrupt (checksum mismatch)");
  bad = vmap;
  bad[150] ^= 0x5a;  // inside the embedded octree
  spit(stem + ".vmap", bad);
  EXPECT_EQ(loadError(stem), "map file " + stem + ".vmap is corrupt (checksum mismatch)");
  EXPECT_NE(loadError((dir_ / "missing").string()).find("cannot open map file"), std::string::npos);
}

TEST_F(MapIoTest, AFailedLoadNamesThePreviousCheckpoint) {
  const std::string stem = (dir_ / "map").string();
  saveMap(state(), stem);
  saveMap(state(), stem);
  spit(stem + ".vmap", "garbage");
  const std::string e = loadError(stem);
  EXPECT_NE(e.find("the previous checkpoint " + stem + ".prev.vmap is beside it: give --map " + stem + ".prev"),
            std::string::npos)
      << e;
}

// A box corner off the OctoMap lattice: the grid starts on the lattice below it, and each saved
// leaf is centred on its voxel (no shift of up to s/2, as in format 2).
TEST_F(MapIoTest, OctreeLeavesAreTheGridVoxels) {
  MapOptions o;  // 0.5 m voxels
  const Box box{Eigen::Vector3d(-7.129, 3.135, -0.26), Eigen::Vector3d(2.3, 9.9, 4.0)};
  VoxelGrid g(box, o);
  EXPECT_NEAR(g.origin().x(), -7.5, 1e-12);  // floor(-14.258) * 0.5
  EXPECT_NEAR(g.origin().y(), 3.0, 1e-12);
  EXPECT_NEAR(g.origin().z(), -0.5, 1e-12);
  EXPECT_EQ(g.dims(), Eigen::Vector3i(20, 14, 9));  // ceil(9.8 / 0.5), ceil(6.9 / 0.5), ceil(4.5 / 0.5)
  for (std::int64_t i = 0; i < g.size(); i += 7) g.setLogOdds(i, 2.0f);  // occupied
  for (std::int64_t i = 3; i < g.size(); i += 7) g.setLogOdds(i, -1.0f);  // free
  const std::string stem = (dir_ / "offlattice").string();
  saveMap(g, stem);
  EXPECT_EQ(slurp(stem + ".vmap")[8], 5);
  std::unique_ptr<octomap::AbstractOcTree> t(octomap::AbstractOcTree::read(stem + ".ot"));
  auto* tree = dynamic_cast<octomap::OcTree*>(t.get());
  ASSERT_NE(tree, nullptr);
  std::size_t leaves = 0;
  for (auto it = tree->begin_leafs(); it != tree->end_leafs(); ++it, ++leaves) {
    const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
    const Eigen::Vector3i k = ((c - g.origin()) / g.voxelSize()).array().floor().cast<int>();
    ASSERT_TRUE(g.inside(k)) << c.transpose();
    EXPECT_LT((g.center(g.index(k.x(), k.y(), k.z())) - c).cwiseAbs().maxCoeff(), 1e-9) << c.transpose();
    EXPECT_EQ(tree->isNodeOccupied(*it), g.state(g.index(k.x(), k.y(), k.z())) == VoxelState::Occupied);
  }
  std::size_t known = 0;
  for (std::int64_t i = 0; i < g.size(); ++i) known += g.state(i) != VoxelState::Unknown;
  EXPECT_EQ(leaves, known);
  EXPECT_TRUE(loadMap(stem) == g);
  // map.octomap_lattice: false keeps the grid at the box corner (saved as version 5 with alignment
  // 1).
  MapOptions corner;
  corner.octomap_lattice = false;
  VoxelGrid c(box, corner);
  EXPECT_EQ(c.alignment(), GridAlignment::BoxCorner);
  EXPECT_EQ(c.origin(), box.min_m);
  EXPECT_EQ(c.dims(), Eigen::Vector3i(19, 14, 9));  // ceil(9.429 / 0.5), ceil(6.765 / 0.5), ceil(4.26 / 0.5)
  saveMap(c, stem);
  EXPECT_EQ(slurp(stem + ".vmap")[8], 5);
  EXPECT_TRUE(loadMap(stem) == c);
  EXPECT_EQ(loadMap(stem).alignment(), GridAlignment::BoxCorner);
}

// The .bt for octovis: byte for byte what OcTree::writeBinary writes (which also prints a debug
// line on stderr: the library must not), and it reads back as the same tree.
TEST_F(MapIoTest, TheBinaryTreeIsWhatOctoMapWrites) {
  const std::string ours = (dir_ / "ours.bt").string(), theirs = (dir_ / "theirs.bt").string();
  writeOctreeBinary(state(), ours);
  const std::unique_ptr<octomap::OcTree> tree = toOcTree(state());
  ASSERT_TRUE(tree->writeBinary(theirs));
  ASSERT_GT(slurp(theirs).size(), 1000u);
  EXPECT_EQ(slurp(ours), slurp(theirs));
  octomap::OcTree back(0.1);
  ASSERT_TRUE(back.readBinary(ours));
  EXPECT_EQ(back.size(), tree->size());
  EXPECT_EQ(back.getResolution(), tree->getResolution());
  EXPECT_TRUE(fs::exists(ours));
  EXPECT_FALSE(fs::exists(ours + ".tmp." + std::to_string(::getpid())));
}

TEST_F(MapIoTest, ReadsAVersion1Map) {
  // Two files, the .vmap holding the size and hash of the .ot (tests/data/map_v1/README.md).
  const std::string v1 = std::string(VANTAGE_TEST_DATA_DIR) + "/map_v1";
  fs::copy(v1, dir_ / "v1");
  const std::string stem = (dir_ / "v1" / "map").string();
  const VoxelGrid g = loadMap(stem);
  EXPECT_GT(g.numSlots(), 0);
  std::int64_t known = 0;
  for (std::int64_t i = 0; i < g.size(); ++i) known += g.state(i) != VoxelState::Unknown;
  EXPECT_GT(known, 0);
  EXPECT_EQ(g.alignment(), GridAlignment::BoxCorner);  // where its voxels were
  saveMap(g, stem);  // rewritten as version 5, the same state, still at the box corner
  EXPECT_EQ(slurp(stem + ".vmap")[8], 5);  // the u32 after the 8-byte magic
  EXPECT_TRUE(loadMap(stem) == g);
  EXPECT_EQ(loadMap(stem).alignment(), GridAlignment::BoxCorner);
  // A version 1 .vmap checks the .ot beside it.
  fs::copy(v1 + "/map.vmap", dir_ / "old.vmap");
  std::string ot = slurp(v1 + "/map.ot");
  ot[ot.size() - 5] ^= 0x5a;
  spit(dir_ / "old.ot", ot);
  EXPECT_NE(loadError((dir_ / "old").string()).find("does not match"), std::string::npos);
  spit(dir_ / "old.ot", ot.substr(0, 100));
  EXPECT_NE(loadError((dir_ / "old").string()).find("truncated"), std::string::npos);
}

TEST_F(MapIoTest, AVersion3MapLoadsWithoutNoReturnCounts) {
  // A version 3 file is a version 4 file without the alignment byte and the no-return section.
  // Made here from a map with no counts: strip the 9 bytes (u8 0, u64 0) before the checksum, set
  // the version to 3, and sign it again (map_io's FNV-1a 64, docs/map_format.md).
  const std::string stem = (dir_ / "v3").string();
  const VoxelGrid& full = state();
  VoxelGrid g(full.box(), full.options());
  for (std::int64_t i = 0; i < g.size(); i += 7) g.setLogOdds(i, i % 2 ? 1.0f : -1.0f);
  saveMap(g, stem);
  std::string vmap = slurp(stem + ".vmap");
  const std::string tail_bytes = vmap.substr(vmap.size() - 17, 9);
  ASSERT_EQ(tail_bytes, std::string(9, '\0'));
  std::string v3 = vmap.substr(0, vmap.size() - 17);
  v3[8] = 3;
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : v3) h = (h ^ c) * 1099511628211ull;
  for (int b = 0; b < 8; ++b) v3.push_back(static_cast<char>((h >> (8 * b)) & 0xff));
  spit(stem + ".vmap", v3);
  const VoxelGrid loaded = loadMap(stem);
  EXPECT_TRUE(loaded == g);
  EXPECT_EQ(loaded.alignment(), GridAlignment::OctoMapLattice);
}

// Version 5 (docs/model.md 30): the confirmed flags and last-miss cameras come back; a version 4
// file (the same bytes without them) loads with a voxel confirmed where it is occupied at the
// upper clamp and no camera; a flag other than 0 or 1, a flag on a voxel that is not occupied, or
// a camera with one NaN coordinate is refused, named.
TEST_F(MapIoTest, ConfirmedFlagsAndMissCamerasRoundTripAndOlderMapsDeriveThem) {
  const std::string stem = (dir_ / "v5").string();
  VoxelGrid g = state();
  const float clamp_max = logit(g.options().clamp_max);
  std::int32_t at_clamp = -1, below = -1, free_slot = -1;  // a slot of each kind
  for (std::int32_t s = 0; s < g.numSlots(); ++s) {
    const std::int64_t i = g.slotVoxel(s);
    if (g.state(i) != VoxelState::Occupied) continue;
    if (g.logOdds(i) >= clamp_max) {
      if (at_clamp < 0) at_clamp = s;
    } else if (below < 0) {
      below = s;
    } else if (free_slot < 0) {
      free_slot = s;
      g.setLogOdds(i, -1.0f);  // a surface voxel carved since
      g.clearSurfaceConfirmed(s);
    }
  }
  ASSERT_GE(at_clamp, 0);
  ASSERT_GE(below, 0);
  ASSERT_GE(free_slot, 0);
  g.setSurfaceConfirmed(at_clamp);
  g.setLastMissCamera(at_clamp, Eigen::Vector3f(1.5f, -2.0f, 7.25f));
  g.setSurfaceConfirmed(below);  // it reached the clamp before a miss: still confirmed
  saveMap(g, stem);
  const VoxelGrid back = loadMap(stem);
  EXPECT_TRUE(back == g);
  EXPECT_TRUE(back.surfaceConfirmed(below));
  EXPECT_EQ(back.lastMissCamera(at_clamp), Eigen::Vector3f(1.5f, -2.0f, 7.25f));

  const std::string v5 = slurp(stem + ".vmap");
  const std::size_t n = static_cast<std::size_t>(g.numSlots());
  const std::size_t flags_at = v5.size() - 8 - 13 * n;  // n u8, 3n f32, then the checksum
  auto signed_ = [](std::string v) {
    std::uint64_t h = 1469598103934665603ull;
    for (unsigned char c : v) h = (h ^ c) * 1099511628211ull;
    for (int b = 0; b < 8; ++b) v.push_back(static_cast<char>((h >> (8 * b)) & 0xff));
    return v;
  };
  std::string v4 = v5.substr(0, flags_at);
  v4[8] = 4;
  spit(stem + ".vmap", signed_(v4));
  const VoxelGrid old = loadMap(stem);
  for (std::int32_t s = 0; s < old.numSlots(); ++s) {
    const std::int64_t i = old.slotVoxel(s);
    EXPECT_EQ(old.surfaceConfirmed(s),
              old.state(i) == VoxelState::Occupied && old.logOdds(i) >= clamp_max)
        << s;
    EXPECT_TRUE(old.lastMissCamera(s).array().isNaN().all()) << s;
  }
  EXPECT_FALSE(old.surfaceConfirmed(below));

  const std::string body = v5.substr(0, v5.size() - 8);
  auto flagError = [&](std::int32_t slot, char flag) {
    std::string with_flag = body;
    with_flag[flags_at + static_cast<std::size_t>(slot)] = flag;
    spit(stem + ".vmap", signed_(with_flag));
    return loadError(stem);
  };
  const std::string flag_rule = ": must be 0, or 1 on an occupied voxel";
  EXPECT_EQ(flagError(below, 2), "map file " + stem + ".vmap: map surface voxel " +
                                     std::to_string(below) + " has confirmed flag 2" + flag_rule);
  EXPECT_EQ(flagError(free_slot, 1), "map file " + stem + ".vmap: map surface voxel " +
                                         std::to_string(free_slot) + " has confirmed flag 1" +
                                         flag_rule);
  std::string bad = body;
  const float nan = std::nanf("");
  std::memcpy(&bad[flags_at + n + 12 * static_cast<std::size_t>(at_clamp) + 4], &nan, 4);  // y
  spit(stem + ".vmap", signed_(bad));
  EXPECT_EQ(loadError(stem),
            "map file " + stem + ".vmap: map surface voxel " + std::to_string(at_clamp) +
                " has a last-miss camera that is neither finite nor all NaN (none)");
  bad = body;
  const float one = 1.0f;
  for (int c = 0; c < 3; ++c)
    std::memcpy(&bad[flags_at + n + 12 * static_cast<std::size_t>(free_slot) + 4 * c], &one, 4);
  spit(stem + ".vmap", signed_(bad));
  EXPECT_EQ(loadError(stem),
            "map file " + stem + ".vmap: map surface voxel " + std::to_string(free_slot) +
                " has a last-miss camera but is not confirmed (only a confirmed voxel has one)");
}

// The map file holds all the state the update reads (docs/model.md 30: the confirmed flags and
// last-miss cameras too): frames integrated one per process, the map saved and loaded between
// them as `vantage integrate` does, give the map of one run. A stray return confirmed by five
// frames, then rays through it to a wall 8 m behind from places 0.3 m apart (every second one
// within s = 0.5 m of the last applied miss: withheld, checked), which a loaded map without the
// cameras would apply.
TEST_F(MapIoTest, FramesIntegratedAcrossSavesGiveTheMapOfOneRun) {
  const MapOptions m;
  Box box;
  box.min_m = Eigen::Vector3d(-4, -8, 0);
  box.max_m = Eigen::Vector3d(16, 4, 5);
  std::vector<PointCloudFrame> frames;
  PointCloudFrame head_on;
  head_on.origin_m = {5.25, -5.0, 2.25};
  head_on.points_m = {Eigen::Vector3f(5.25f, 0.25f, 2.25f)};
  for (int k = 0; k < 5; ++k) frames.push_back(head_on);
  for (int k = 0; k < 12; ++k) {
    PointCloudFrame through;
    through.origin_m = {7.25 + 0.3 * k, 0.25, 2.25};
    through.points_m = {Eigen::Vector3f(-2.75f, 0.25f, 2.25f)};
    frames.push_back(through);
  }
  VoxelGrid one(box, m);
  MapUpdater in_one_run(m, CameraOptions{});
  const std::string stem = (dir_ / "across").string();
  saveMap(VoxelGrid(box, m), stem);
  std::int64_t spaced = 0;
  for (const PointCloudFrame& f : frames) {
    in_one_run.integrate(one, f);
    spaced += in_one_run.lastStats().spaced_misses;
    VoxelGrid g = loadMap(stem);
    MapUpdater(m, CameraOptions{}).integrate(g, f);
    saveMap(g, stem);
  }
  // Applied at places 0, 2, 4, ... (0.6 m from the last applied miss), withheld at 1, 3, 5, ...
  // (0.3 m): six of each, and after six misses (3.476 - 6 x 0.405 > 0) it is still confirmed.
  EXPECT_EQ(spaced, 6);
  const Eigen::Vector3i k = one.keyOf(Eigen::Vector3d(5.25, 0.25, 2.25));
  const std::int32_t s = one.slot(one.index(k.x(), k.y(), k.z()));
  ASSERT_GE(s, 0);
  EXPECT_TRUE(one.surfaceConfirmed(s));
  EXPECT_EQ(one.lastMissCamera(s),
            Eigen::Vector3f(static_cast<float>(7.25 + 0.3 * 10), 0.25f, 2.25f));
  EXPECT_TRUE(loadMap(stem) == one);
}

TEST_F(MapIoTest, RejectsBadNoReturnRuns) {
  // Counts on voxels 5, 6 and 9: two runs, (5, 2: counts 1, 3) and (9, 1: count 2). Then the
  // second run moved onto the first, out of the grid, emptied, or a count of 0: each named, with
  // the file. And the counts saturate at 255 and survive the round trip.
  const std::string stem = (dir_ / "nr").string();
  VoxelGrid g(state().box(), state().options());
  g.addNoReturnFrame(5);
  for (int k = 0; k < 3; ++k) g.addNoReturnFrame(6);
  g.addNoReturnFrame(9);
  g.addNoReturnFrame(9);
  saveMap(g, stem);
  EXPECT_TRUE(loadMap(stem) == g);
  EXPECT_EQ(loadMap(stem).noReturnFrames(6), 3);
  EXPECT_EQ(loadMap(stem).noReturnFrames(7), 0);
  VoxelGrid many = g;
  for (int k = 0; k < 300; ++k) many.addNoReturnFrame(7);
  EXPECT_EQ(many.noReturnFrames(7), 255);
  saveMap(many, stem + "_many");
  EXPECT_TRUE(loadMap(stem + "_many") == many);
  // The end of the file: u64 m = 2, [u64 5, u32 2, u8 1, u8 3], [u64 9, u32 1, u8 2], u64 checksum.
  const std::string vmap = slurp(stem + ".vmap");
  const std::size_t second = vmap.size() - 8 - 13, first = second - 14, m_at = first - 8;
  ASSERT_EQ(vmap[m_at], 2);
  ASSERT_EQ(vmap[first], 5);
  ASSERT_EQ(vmap[first + 8], 2);
  ASSERT_EQ(vmap[second], 9);
  auto resign = [](std::string v) {
    v.resize(v.size() - 8);
    std::uint64_t h = 1469598103934665603ull;  // map_io's FNV-1a 64 (docs/map_format.md)
    for (unsigned char c : v) h = (h ^ c) * 1099511628211ull;
    for (int b = 0; b < 8; ++b) v.push_back(static_cast<char>((h >> (8 * b)) & 0xff));
    return v;
  };
  auto errorWith = [&](std::size_t at, char byte) {
    std::string bad = vmap;
    bad[at] = byte;
    spit(stem + ".vmap", resign(bad));
    return loadError(stem);
  };
  const std::string rule =
      ") breaks the rule: runs of 1 or more counts, each after the previous one and inside the grid's " +
      std::to_string(g.size()) + " voxels, every count > 0";
  EXPECT_EQ(errorWith(second, 6), "map file " + stem + ".vmap: no-return run 1 (voxels 6 to 7" + rule);
  EXPECT_EQ(errorWith(second + 6, 1), "map file " + stem + ".vmap: no-return run 1 (voxels 281474976710665 to "
                                      "281474976710666" + rule);
  EXPECT_EQ(errorWith(first + 13, 0), "map file " + stem + ".vmap: no-return run 0 (voxels 5 to 7" + rule);
  // A run of length 0 shifts the bytes that follow: the file no longer ends where it should.
  EXPECT_NE(errorWith(second + 8, 0).find("unexpected trailing bytes"), std::string::npos);
}

}  // namespace
}  // namespace vantage::io
