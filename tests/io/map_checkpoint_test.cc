// The map checkpoint under faults: a kill after each step of saveMap, a full file system, two
// writers, the leftovers of dead writers.
#include <sys/mount.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <thread>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/synthetic.h"
#include "io/atomic_file.h"
#include "io/map_io.h"
#include "temp_dir_test.h"

namespace vantage::io {
namespace {

namespace fs = std::filesystem;

// Three generations of a map: g(0), g(1), g(2) differ in one voxel each.
const VoxelGrid& generation(int k) {
  static const VoxelGrid base = makeBenchmarkState(MapOptions{}, CameraOptions{}, 32);
  static const std::vector<VoxelGrid> g = [] {
    std::vector<VoxelGrid> out;
    for (int i = 0; i < 3; ++i) {
      VoxelGrid v = base;
      v.setLogOdds(i, logit(0.2 + 0.1 * i));
      out.push_back(std::move(v));
    }
    return out;
  }();
  return g[static_cast<std::size_t>(k)];
}

int temporariesIn(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    const bool tmp = e.path().filename().string().find(".tmp.") != std::string::npos;
    if (tmp) std::cerr << "temporary: " << e.path() << "\n";
    n += tmp;
  }
  return n;
}

int stop_at_step = 0;
void stopHere(int step) {
  if (step == stop_at_step) ::_exit(0);
}

using MapCheckpointTest = test_support::TempDirTest;

TEST_F(MapCheckpointTest, AKillAfterAnyStepLeavesTheOldOrTheNewCheckpointComplete) {
  // Steps (io/map_io.h): 1 new .vmap temporary written, 2 current linked as the .prev temporary,
  // 3 renamed to .prev.vmap, 4 new .vmap committed, 5 folder synced, 6 .ot temporary, 7 .ot renamed.
  const int leftovers[8] = {0, 1, 2, 1, 0, 0, 1, 0};
  for (int k = 1; k <= 7; ++k) {
    SCOPED_TRACE("killed after step " + std::to_string(k));
    const std::string stem = (dir_ / ("map" + std::to_string(k))).string();
    saveMap(generation(0), stem);
    saveMap(generation(1), stem);  // the checkpoint before: generation 0
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      stop_at_step = k;
      testing::setCheckpointHook(stopHere);
      try {
        saveMap(generation(2), stem);
      } catch (...) {
      }
      ::_exit(1);  // not reached when the hook stops the save
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    EXPECT_TRUE(loadMap(stem) == generation(k >= 4 ? 2 : 1));
    EXPECT_TRUE(loadMap(previousMapStem(stem)) == generation(k >= 3 ? 1 : 0));
    // The dead writer's temporaries are removed by the next writer.
    EXPECT_EQ(temporariesIn(dir_), leftovers[k]);
    EXPECT_EQ(removeStaleMapTemporaries(stem), leftovers[k]);
    EXPECT_EQ(temporariesIn(dir_), 0);
    saveMap(generation(2), stem);  // and the map is writable again
    EXPECT_TRUE(loadMap(stem) == generation(2));
  }
}

TEST_F(MapCheckpointTest, RandomKillsWhileSavingLeaveALoadableMap) {
  const std::string stem = (dir_ / "map").string();
  saveMap(generation(0), stem);
  std::uint64_t seed = 12345;
  for (int round = 0; round < 30; ++round) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      for (int i = 0;; ++i) saveMap(generation(i % 3), stem);
    }
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    std::this_thread::sleep_for(std::chrono::microseconds(2000 + (seed >> 33) % 30000));
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    const VoxelGrid g = loadMap(stem);  // throws (and fails the test) when not loadable
    EXPECT_TRUE(g == generation(0) || g == generation(1) || g == generation(2)) << "round " << round;
    removeStaleMapTemporaries(stem);
    EXPECT_EQ(temporariesIn(dir_), 0);
  }
}

// A small tmpfs over the test folder, where the machine lets the test mount one (root).
class FullDiskTest : public test_support::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    mounted_ = ::mount("tmpfs", dir_.c_str(), "tmpfs", 0, "size=16m") == 0;
  }
  void TearDown() override {
    if (mounted_) ::umount(dir_.c_str());
    TempDirTest::TearDown();
  }
  std::int64_t freeBytes() const {
    struct statvfs s {};
    ::statvfs(dir_.c_str(), &s);
    return static_cast<std::int64_t>(s.f_bavail) * static_cast<std::int64_t>(s.f_bsize);
  }
  // Fills the file system up to `free_bytes` left.
  void leaveFree(std::int64_t free_bytes) {
    fs::remove(dir_ / "filler");
    const std::int64_t fill = freeBytes() - free_bytes;
    ASSERT_GT(fill, 0);
    std::ofstream(dir_ / "filler", std::ios::binary) << std::string(static_cast<std::size_t>(fill), 'x');
  }
  bool mounted_ = false;
};

TEST_F(FullDiskTest, AFullFileSystemLeavesTheLastCheckpoint) {
  if (!mounted_) GTEST_SKIP() << "cannot mount a tmpfs here (not root?)";
  const std::string stem = (dir_ / "map").string();
  saveMap(generation(0), stem);
  const std::int64_t vmap = static_cast<std::int64_t>(fs::file_size(stem + ".vmap"));
  const std::int64_t ot = static_cast<std::int64_t>(fs::file_size(stem + ".ot"));
  ASSERT_GT(vmap, 64 * 1024);
  // No room for the new .vmap: the save fails naming it, the map is the last checkpoint.
  leaveFree(vmap / 2);
  try {
    saveMap(generation(1), stem);
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), stem + ".vmap: cannot write: No space left on device");
  }
  EXPECT_TRUE(loadMap(stem) == generation(0));
  EXPECT_EQ(temporariesIn(dir_), 0);
  // Room for the .vmap but not the .ot: the checkpoint is committed, the warning names the .ot.
  leaveFree(vmap + ot / 2);
  EXPECT_EQ(saveMap(generation(1), stem), stem + ".ot: cannot write: No space left on device (the checkpoint " +
                                              stem + ".vmap was written; " + stem +
                                              ".ot, octovis' copy, is the previous one)");
  EXPECT_TRUE(loadMap(stem) == generation(1));
  EXPECT_TRUE(loadMap(previousMapStem(stem)) == generation(0));
  EXPECT_EQ(temporariesIn(dir_), 0);
  fs::remove(dir_ / "filler");
  saveMap(generation(2), stem);
  EXPECT_TRUE(loadMap(stem) == generation(2));
}

TEST_F(FullDiskTest, AFullFileSystemLeavesAFileSetAsItWas) {
  // The parts of a Litchi mission: all new or all old.
  if (!mounted_) GTEST_SKIP() << "cannot mount a tmpfs here (not root?)";
  const std::string a = (dir_ / "m_1.csv").string(), b = (dir_ / "m_2.csv").string();
  writeFilesAtomic({{a, "old 1"}, {b, "old 2"}});
  const std::string big(256 * 1024, 'n');
  leaveFree(static_cast<std::int64_t>(big.size()) * 3 / 2);  // room for the first part only
  try {
    writeFilesAtomic({{a, big}, {b, big}});
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), b + ": cannot write: No space left on device");
  }
  EXPECT_EQ(readFile(a), "old 1");
  EXPECT_EQ(readFile(b), "old 2");
  EXPECT_EQ(temporariesIn(dir_), 0);
  fs::remove(dir_ / "filler");
  writeFilesAtomic({{a, big}, {b, "new 2"}});
  EXPECT_EQ(readFile(a), big);
  EXPECT_EQ(readFile(b), "new 2");
}

using MapLockTest = test_support::TempDirTest;

TEST_F(MapLockTest, OneWriterAtATime) {
  const std::string stem = (dir_ / "map").string();
  {
    const MapLock held = MapLock::acquire(stem);
    try {
      MapLock::acquire(stem + ".vmap");
      ADD_FAILURE() << "a second writer got the lock";
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("map " + stem + " is being written by pid " + std::to_string(::getpid())), std::string::npos)
          << m;
      EXPECT_NE(m.find("--wait SECONDS"), std::string::npos) << m;
    }
  }
  // Released with its holder: the next writer gets it.
  { const MapLock again = MapLock::acquire(stem); }
  // A writer that waits gets the lock once the holder lets go.
  auto held = std::make_unique<MapLock>(MapLock::acquire(stem));
  std::thread release([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    held.reset();
  });
  const auto t0 = std::chrono::steady_clock::now();
  const MapLock waited = MapLock::acquire(stem, 10.0);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  release.join();
  EXPECT_GE(s, 0.15);
  EXPECT_LT(s, 5.0);
}

TEST_F(MapLockTest, AMissingFolderIsNamed) {
  const std::string stem = (dir_ / "no" / "map").string();
  try {
    MapLock::acquire(stem);
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), stem + ".lock: cannot create the map's lock file: No such file or directory (the folder " +
                                         (dir_ / "no").string() + " does not exist)");
  }
}

TEST_F(MapLockTest, TakingTheLockRemovesOnlyDeadWritersTemporaries) {
  const std::string stem = (dir_ / "map").string();
  const pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  ::waitpid(dead, nullptr, 0);  // a pid no process has now
  const std::string dead_tmp = stem + ".vmap.tmp." + std::to_string(dead);
  const std::string live_tmp = stem + ".vmap.tmp.1";  // init: alive
  std::ofstream(dead_tmp) << "x";
  std::ofstream(live_tmp) << "x";
  std::ofstream(stem + ".vmap.tmpfoo") << "x";  // not a temporary of ours
  { const MapLock lock = MapLock::acquire(stem); }
  EXPECT_FALSE(fs::exists(dead_tmp));
  EXPECT_TRUE(fs::exists(live_tmp));
  EXPECT_TRUE(fs::exists(stem + ".vmap.tmpfoo"));
}

}  // namespace
}  // namespace vantage::io
