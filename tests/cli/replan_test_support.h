#pragma once
// What the tests of plan, integrate, next and session share: temporary folders, files, rendered
// gz_house_1 frames, and a session child process with pipes.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/cli/run_vantage.h"
#include "tests/temp_dir.h"

namespace replan_test {

// A fresh folder, removed when the test program ends (tests/temp_dir.h).
inline std::string tempDir(const std::string& name) {
  return vantage_test::freshTempDir("replan", name);
}

inline std::string writeFile(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

inline std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The gz_house_1 exploration box and a start south of it; small and fast settings.
inline const char* kHouseMission =
    "mission:\n"
    "  box_min_m: [-10.24, -8.47, 0.0]\n"
    "  box_max_m: [10.24, 8.47, 9.69]\n"
    "  start_m: [0.0, -14.0, 0.0]\n"
    "candidates:\n"
    "  count: 20\n"
    "gain:\n"
    "  rays_per_axis: 8\n";

// Renders one gz_house_1 frame into `dir` (depth.png, depth.json, cloud.ply).
inline void renderHouse(const std::string& dir, const std::string& pose, int size_px = 48) {
  const Outcome r =
      runVantage("render --scene gz_house_1 --pose " + pose + " --pitch-deg 20 --size " +
                 std::to_string(size_px) + " --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
}

// The one line "vantage: error: ..." of a failed command.
inline std::string errorLine(const std::string& out) {
  const auto at = out.find("vantage: error: ");
  if (at == std::string::npos) return "";
  const auto end = out.find('\n', at);
  return out.substr(at + 16, end == std::string::npos ? std::string::npos : end - at - 16);
}

// A session child process with pipes on its stdin and stdout.
struct Session {
  pid_t pid = -1;
  int to = -1, from = -1;
  std::string buffered;

  explicit Session(const std::vector<std::string>& args) {
    int in[2], out[2];
    if (pipe(in) != 0 || pipe(out) != 0) return;
    pid = fork();
    if (pid == 0) {
      dup2(in[0], 0);
      dup2(out[1], 1);
      close(in[1]);
      close(out[0]);
      std::vector<char*> argv;
      argv.push_back(const_cast<char*>(VANTAGE_BINARY));
      for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execv(VANTAGE_BINARY, argv.data());
      _exit(127);
    }
    close(in[0]);
    close(out[1]);
    to = in[1];
    from = out[0];
  }
  void send(const std::string& line) {
    const std::string l = line + "\n";
    ASSERT_EQ(write(to, l.data(), l.size()), static_cast<ssize_t>(l.size()));
  }
  std::string readLine() {
    while (true) {
      const auto nl = buffered.find('\n');
      if (nl != std::string::npos) {
        std::string line = buffered.substr(0, nl);
        buffered.erase(0, nl + 1);
        return line;
      }
      char buf[4096];
      const ssize_t n = read(from, buf, sizeof buf);
      if (n <= 0) return "";
      buffered.append(buf, static_cast<std::size_t>(n));
    }
  }
  int finish() {
    close(to);
    close(from);
    int status = 0;
    waitpid(pid, &status, 0);
    return status;
  }
};

}  // namespace replan_test
