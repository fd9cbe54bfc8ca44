// The in-flight map under faults, as an operator would meet them: `vantage integrate` killed at
// random moments, a full disk, two writers, and a session fed broken lines.
#include <signal.h>
#include <sys/mount.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "io/map_io.h"
#include "tests/cli/replan_test_support.h"

namespace fs = std::filesystem;

namespace {

using namespace replan_test;

// Four gz_house_1 frames, rendered once for the whole program.
const std::vector<std::string>& houseFrames() {
  static const std::vector<std::string> frames = [] {
    const std::string dir = tempDir("safety_frames");
    const char* poses[] = {"0,-14,5,90", "6,-13,5,110", "-6,-13,5,70", "12,-6,5,150"};
    std::vector<std::string> out;
    for (int i = 0; i < 4; ++i) {
      const std::string f = dir + "/f" + std::to_string(i);
      renderHouse(f, poses[i]);
      out.push_back(f + "/depth.png");
    }
    return out;
  }();
  return frames;
}

std::string join(const std::vector<std::string>& v, std::size_t n) {
  std::string s;
  for (std::size_t i = 0; i < n; ++i) s += " " + v[i];
  return s;
}

int temporariesIn(const std::string& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().filename().string().find(".tmp.") != std::string::npos;
  return n;
}

// Starts vantage with `args` (split on spaces), stdout and stderr to `log`.
pid_t spawnVantage(const std::string& args, const std::string& log) {
  std::vector<std::string> words;
  std::istringstream in(args);
  for (std::string w; in >> w;) words.push_back(w);
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    std::vector<char*> argv{const_cast<char*>(VANTAGE_BINARY)};
    for (auto& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    execv(VANTAGE_BINARY, argv.data());
    _exit(127);
  }
  return pid;
}

int exitCodeOf(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The .vmap bytes after integrating the first k frames (k = 1..4), each map made from scratch.
const std::vector<std::string>& referenceMaps(const std::string& mission) {
  static std::vector<std::string> refs;
  if (refs.empty()) {
    const std::string dir = tempDir("safety_refs");
    refs.push_back("");
    for (std::size_t k = 1; k <= houseFrames().size(); ++k) {
      const std::string map = dir + "/ref" + std::to_string(k);
      const Outcome r = runVantage("integrate -q --map " + map + " --mission " + mission + join(houseFrames(), k));
      EXPECT_EQ(r.code, 0) << r.out;
      refs.push_back(readBytes(map + ".vmap"));
    }
  }
  return refs;
}

TEST(MapSafety, RandomKillsDuringIntegrateLeaveAMapOfWholeFrames) {
  const std::string dir = tempDir("kills");
  const std::string mission = writeFile(dir + "/m.yaml", kHouseMission);
  const std::vector<std::string>& refs = referenceMaps(mission);
  const std::string args =
      "integrate -q --checkpoint-frames 1 --mission " + mission + join(houseFrames(), houseFrames().size());
  // How long one whole run takes, to spread the kills over it.
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(exitCodeOf(spawnVantage(args + " --map " + dir + "/timed", dir + "/log")), 0);
  const double run_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  std::mt19937 rng(7);
  std::set<std::size_t> seen;  // frames held by the maps the kills left
  for (int round = 0; round < 40; ++round) {
    const std::string round_dir = dir + "/r" + std::to_string(round);
    fs::create_directories(round_dir);
    const pid_t pid = spawnVantage(args + " --map " + round_dir + "/map", round_dir + "/log");
    std::this_thread::sleep_for(std::chrono::microseconds(
        static_cast<long>(std::uniform_real_distribution<double>(0.2, 1.05)(rng) * run_us)));
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
    if (!fs::exists(round_dir + "/map.vmap")) {  // killed before the first checkpoint
      seen.insert(0);
      continue;
    }
    const std::string bytes = readBytes(round_dir + "/map.vmap");
    std::size_t held = 0;
    for (std::size_t k = 1; k < refs.size(); ++k)
      if (bytes == refs[k]) held = k;
    EXPECT_GT(held, 0u) << "round " << round << ": the map is no checkpoint of whole frames";
    seen.insert(held);
    // The next writer opens it, cleans the dead writer's temporaries and goes on.
    const Outcome r = runVantage("integrate -q --map " + round_dir + "/map " + houseFrames()[0]);
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_EQ(temporariesIn(round_dir), 0) << "round " << round;
  }
  EXPECT_GE(seen.size(), 2u) << "the kills all fell at the same point: the test does not test";
}

TEST(MapSafety, ASecondWriterIsRefusedWithTheHoldersPidOrWaits) {
  const std::string dir = tempDir("writers");
  const std::string mission = writeFile(dir + "/m.yaml", kHouseMission);
  const std::string map = dir + "/map";
  {
    const vantage::io::MapLock held = vantage::io::MapLock::acquire(map);
    const Outcome r = runVantage("integrate --map " + map + " --mission " + mission + " " + houseFrames()[0]);
    EXPECT_EQ(r.code, 3) << r.out;
    EXPECT_EQ(errorLine(r.out), "map " + map + " is being written by pid " + std::to_string(getpid()) +
                                    " (cli_tests) (lock " + map + ".lock): one writer at a time; wait for it "
                                    "to finish, or give --wait SECONDS");
    EXPECT_FALSE(fs::exists(map + ".vmap"));
    // A session is refused the same way.
    const Outcome s = runVantage("session --map " + map + " --mission " + mission);
    EXPECT_EQ(s.code, 3) << s.out;
    EXPECT_NE(s.out.find("is being written by pid " + std::to_string(getpid())), std::string::npos) << s.out;
  }
  // Two writers with --wait: both finish and the map holds the frames of both.
  const std::vector<std::string>& refs = referenceMaps(mission);
  const pid_t a = spawnVantage("integrate -q --wait 60 --map " + map + " --mission " + mission + join(houseFrames(), 2),
                               dir + "/a.log");
  const pid_t b = spawnVantage("integrate -q --wait 60 --map " + map + " --mission " + mission + " " +
                                   houseFrames()[2] + " " + houseFrames()[3],
                               dir + "/b.log");
  EXPECT_EQ(exitCodeOf(a), 0) << readBytes(dir + "/a.log");
  EXPECT_EQ(exitCodeOf(b), 0) << readBytes(dir + "/b.log");
  // Frames 0 1 then 2 3 is the reference of all four; 2 3 then 0 1 is made here.
  const std::string other = dir + "/other";
  ASSERT_EQ(runVantage("integrate -q --map " + other + " --mission " + mission + " " + houseFrames()[2] + " " +
                       houseFrames()[3] + " " + houseFrames()[0] + " " + houseFrames()[1])
                .code,
            0);
  const std::string bytes = readBytes(map + ".vmap");
  EXPECT_TRUE(bytes == refs[4] || bytes == readBytes(other + ".vmap")) << "a writer's frames were lost";
}

// A tmpfs where the test may mount one (root), else the test is skipped.
struct SmallDisk {
  std::string dir;
  bool mounted = false;
  explicit SmallDisk(const std::string& d) : dir(d) {
    mounted = ::mount("tmpfs", dir.c_str(), "tmpfs", 0, "size=8m") == 0;
  }
  ~SmallDisk() {
    if (mounted) ::umount(dir.c_str());
  }
  std::int64_t freeBytes() const {
    struct statvfs s {};
    ::statvfs(dir.c_str(), &s);
    return static_cast<std::int64_t>(s.f_bavail) * static_cast<std::int64_t>(s.f_bsize);
  }
  void leaveFree(std::int64_t bytes) const {
    fs::remove(dir + "/filler");
    const std::int64_t fill = freeBytes() - bytes;
    std::ofstream(dir + "/filler", std::ios::binary) << std::string(static_cast<std::size_t>(std::max<std::int64_t>(fill, 0)), 'x');
  }
};

TEST(MapSafety, AFullDiskDuringIntegrateLeavesTheLastCheckpoint) {
  const std::string dir = tempDir("full_disk");
  const std::string mission = writeFile(dir + "/m.yaml", kHouseMission);
  const std::vector<std::string>& refs = referenceMaps(mission);
  fs::create_directories(dir + "/disk");
  const SmallDisk disk(dir + "/disk");
  if (!disk.mounted) GTEST_SKIP() << "cannot mount a tmpfs here (not root?)";
  const std::string map = disk.dir + "/map";
  ASSERT_EQ(runVantage("integrate -q --map " + map + " --mission " + mission + " " + houseFrames()[0]).code, 0);
  disk.leaveFree(static_cast<std::int64_t>(refs[3].size()) / 2);
  const Outcome r =
      runVantage("integrate -q --checkpoint-frames 1 --map " + map + " " + houseFrames()[1] + " " + houseFrames()[2]);
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_EQ(errorLine(r.out), map + ".vmap: cannot write: No space left on device (the map on disk is the last "
                                    "checkpoint: it holds 0 of the 2 frames of this call)");
  EXPECT_EQ(readBytes(map + ".vmap"), refs[1]);
  EXPECT_EQ(temporariesIn(disk.dir), 0);
  fs::remove(disk.dir + "/filler");
  ASSERT_EQ(runVantage("integrate -q --map " + map + " " + houseFrames()[1]).code, 0);
  EXPECT_EQ(readBytes(map + ".vmap"), refs[2]);
}

// Every file under `dir` with its bytes.
std::map<std::string, std::string> folderContents(const std::string& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = readBytes(e.path().string());
  return out;
}

TEST(MapSafety, APlanOnAFullDiskLeavesThePreviousSetWhole) {
  // Before: the new .plan, .waypoints, .kml and .geojson beside the old .kmz, Litchi CSV,
  // plan.json and timeline.csv.
  const std::string dir = tempDir("plan_full_disk");
  const std::string home = "home:\n  latitude_deg: 50.7260\n  longitude_deg: 7.0863\n  altitude_amsl_m: 60.0\n";
  const std::string m1 = writeFile(dir + "/m1.yaml", home + "mission:\n  time_limit_s: 300.0\n");
  const std::string m2 = writeFile(dir + "/m2.yaml", home + "mission:\n  time_limit_s: 600.0\n");
  fs::create_directories(dir + "/disk");
  const SmallDisk disk(dir + "/disk");
  if (!disk.mounted) GTEST_SKIP() << "cannot mount a tmpfs here (not root?)";
  const std::string out = disk.dir + "/out";
  ASSERT_EQ(runVantage("plan --mission " + m1 + " --out " + out).code, 0);
  std::ofstream(out + "/notes.txt") << "the operator's own file";
  const auto before = folderContents(out);
  ASSERT_GE(before.size(), 9u);
  std::int64_t set_bytes = 0;
  for (const auto& [name, bytes] : before) set_bytes += static_cast<std::int64_t>(bytes.size());
  for (const double part : {0.1, 0.5, 0.9}) {  // the disk fills at different files of the set
    disk.leaveFree(static_cast<std::int64_t>(part * static_cast<double>(set_bytes)));
    const Outcome r = runVantage("plan --mission " + m2 + " --out " + out);
    EXPECT_EQ(r.code, 3) << r.out;
    EXPECT_NE(errorLine(r.out).find("No space left on device"), std::string::npos) << r.out;
    EXPECT_EQ(folderContents(out), before) << "disk filled at " << part << " of the set";
    for (const auto& e : fs::directory_iterator(disk.dir))
      EXPECT_EQ(e.path().filename().string().find("out.tmp."), std::string::npos) << e.path();
  }
  fs::remove(disk.dir + "/filler");
  ASSERT_EQ(runVantage("plan --mission " + m2 + " --out " + out).code, 0);
  const auto after = folderContents(out);
  EXPECT_NE(after.at("plan.json"), before.at("plan.json"));
  EXPECT_EQ(after.at("notes.txt"), "the operator's own file");
}

TEST(MapSafety, IntegrateChecksTheMapFolderBeforeTheWork) {
  const std::string dir = tempDir("folder");
  const std::string mission = writeFile(dir + "/m.yaml", kHouseMission);
  writeFile(dir + "/file", "x");
  const Outcome r = runVantage("integrate --map " + dir + "/file/map --mission " + mission + " " + houseFrames()[0]);
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(errorLine(r.out).find(dir + "/file"), std::string::npos) << r.out;
  // A new map in a folder that does not exist yet: the folder is made.
  const Outcome ok = runVantage("integrate -q --map " + dir + "/new/sub/map --mission " + mission + " " + houseFrames()[0]);
  EXPECT_EQ(ok.code, 0) << ok.out;
  EXPECT_TRUE(fs::exists(dir + "/new/sub/map.vmap"));
}

TEST(MapSafety, IntegrateCheckpointsAsItGoes) {
  const std::string dir = tempDir("checkpoints");
  const std::string mission = writeFile(dir + "/m.yaml", kHouseMission);
  const Outcome r = runVantage("integrate -q --checkpoint-frames 3 --map " + dir + "/map --mission " + mission +
                               join(houseFrames(), 4));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("2 checkpoint(s)"), std::string::npos) << r.out;  // after frames 3 and 4
  EXPECT_EQ(readBytes(dir + "/map.vmap"), referenceMaps(mission)[4]);
  EXPECT_EQ(readBytes(dir + "/map.prev.vmap"), referenceMaps(mission)[3]);
}

// Lines a fuzzer would try: each valid line with bytes flipped, cut, doubled, or given invalid
// UTF-8.
std::vector<std::string> mutatedLines(const std::vector<std::string>& valid, int count, unsigned seed) {
  std::mt19937 rng(seed);
  const std::vector<std::string> bad_bytes = {"\xff", "\xc3\x28", "\xe2\x82", "\xf0\x28\x8c\xbc", "\xed\xa0\x80",
                                              "\x80", "\\ud800", "\\u0000", "\x01", "\""};
  std::vector<std::string> out;
  while (static_cast<int>(out.size()) < count) {
    std::string s = valid[rng() % valid.size()];
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits && !s.empty(); ++e) {
      const std::size_t at = rng() % s.size();
      switch (rng() % 5) {
        case 0: s[at] = static_cast<char>(rng() % 256); break;
        case 1: s.insert(at, bad_bytes[rng() % bad_bytes.size()]); break;
        case 2: s.erase(at, 1 + rng() % 8); break;
        case 3: s = s.substr(0, at); break;
        default: s.insert(at, s.substr(at, 1 + rng() % 16)); break;
      }
    }
    if (s.find('\n') != std::string::npos || s.find("quit") != std::string::npos) continue;
    if (s.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank lines get no reply
    out.push_back(s);
  }
  return out;
}

TEST(MapSafety, ASessionAnswersEveryLineWithValidJson) {
  const std::string dir = tempDir("session_fuzz");
  const std::string mission = writeFile(dir + "/m.yaml", kHouseMission);
  const std::string frame = houseFrames()[0];
  const std::string json = frame.substr(0, frame.size() - 4) + ".json";
  // A .pcd of garbage whose bytes an error message might echo.
  writeFile(dir + "/garbage.pcd", std::string("VERSION \xff\xfe\x01\x1b[31m\n") + std::string(300, '\xc3'));
  const std::vector<std::string> valid = {
      R"({"type":"frame","depth_png":")" + frame + R"(","depth_json":")" + json + R"("})",
      R"({"type":"cloud","pcd":")" + dir + R"(/garbage.pcd"})",
      R"({"type":"next","state":{"position_m":[0,-14,5],"elapsed_s":40},"count":1})",
      R"({"type":"cloud","ply":"/no/such.ply"})"};
  Session s({"session", "--map", dir + "/map", "--mission", mission});
  ASSERT_GT(s.pid, 0);
  ASSERT_EQ(nlohmann::json::parse(s.readLine()).at("type"), "ready");
  std::vector<std::string> lines = mutatedLines(valid, 300, 3);
  lines.push_back(std::string((std::size_t{1} << 20) + 10, 'x'));  // over the line limit
  lines.push_back(valid[1]);
  int errors = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    s.send(lines[i]);
    const std::string reply = s.readLine();
    ASSERT_FALSE(reply.empty()) << "no reply to line " << i << ": the session died";
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(reply);  // throws on invalid UTF-8
    } catch (const std::exception& e) {
      FAIL() << "line " << i << ": reply is not valid JSON: " << e.what();
    }
    ASSERT_TRUE(j.contains("type")) << reply;
    errors += j.at("type") == "error";
    if (i == lines.size() - 2) {
      EXPECT_EQ(j.at("message"), "request line longer than 1048576 bytes: refused (docs/session.md)");
    }
  }
  EXPECT_GT(errors, 150);
  s.send(valid[2]);  // still deciding
  EXPECT_EQ(nlohmann::json::parse(s.readLine()).at("type"), "next");
  s.send(R"({"type":"quit"})");
  EXPECT_EQ(nlohmann::json::parse(s.readLine()).at("type"), "bye");
  const int status = s.finish();
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
}

}  // namespace
