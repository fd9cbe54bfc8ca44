#pragma once
// Temporary folders for the tests, under $TMPDIR (or /tmp), removed when the test program that
// made them ends (not by a forked child; kept when VANTAGE_KEEP_TEST_DIRS is
// set, to look into a failure).

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace vantage_test {

struct TempDirs {
  pid_t owner = ::getpid();
  std::vector<std::filesystem::path> made;
  ~TempDirs() {
    if (::getpid() != owner || std::getenv("VANTAGE_KEEP_TEST_DIRS") != nullptr) return;
    std::error_code ec;
    for (const auto& p : made) std::filesystem::remove_all(p, ec);
  }
};
inline TempDirs& tempDirs() {
  static TempDirs dirs;
  return dirs;
}

// "$TMPDIR/vantage_<group>_<pid>_<name>", the same folder for the same name within a process;
// emptied at its first call (a stale folder of an earlier process with this pid).
inline std::string freshTempDir(const std::string& group, const std::string& name) {
  const std::filesystem::path p =
      std::filesystem::temp_directory_path() /
      ("vantage_" + group + "_" + std::to_string(::getpid()) + "_" + name);
  std::vector<std::filesystem::path>& made = tempDirs().made;
  if (std::find(made.begin(), made.end(), p) == made.end()) {
    std::error_code ec;
    std::filesystem::remove_all(p, ec);
    made.push_back(p);
  }
  std::filesystem::create_directories(p);
  return p.string();
}

}  // namespace vantage_test
