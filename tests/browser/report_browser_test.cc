// report.html in a real browser (headless Chromium through tests/browser/headless.sh): each kind
// of report (simulate, plan, compare, a live update, a page without three.js) is loaded, the page
// says through #vantage-status what it drew, and the counts are checked against counts taken
// here from the folder's own files (map.vmap, timeline.csv, candidates.csv, the run folders).
// A screenshot must show the voxels (pixel statistics, not an exact image). Without Chromium
// every test is skipped, saying so.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <png.h>
#include <nlohmann/json.hpp>

#include "core/voxel_grid.h"
#include "io/map_io.h"

namespace {

namespace fs = std::filesystem;

constexpr int kNoBrowser = 77;  // headless.sh: no Chromium installed

struct Shell {
  int code = -1;
  std::string out;
};

Shell shell(const std::string& command) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  Shell r;
  std::array<char, 4096> buf{};
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), pipe)) r.out.append(buf.data(), n);
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string vantage(const std::string& args) {
  const Shell r = shell(std::string(VANTAGE_BINARY) + " " + args);
  EXPECT_EQ(r.code, 0) << args << "\n" << r.out;
  return r.out;
}

// vantage with `lines` on standard input (each without a single quote).
std::string vantage(const std::string& args, const std::vector<std::string>& lines) {
  std::string input = "printf '%s\\n'";
  for (const std::string& l : lines) input += " '" + l + "'";
  const Shell r = shell(input + " | " + VANTAGE_BINARY + " " + args);
  EXPECT_EQ(r.code, 0) << args << "\n" << r.out;
  return r.out;
}

const std::string kSmall =
    "--scene gz_house_1 --size 32 --frame-rate 2 --candidates 30 --rays 16 --seed 7 --config " +
    std::string(VANTAGE_TEST_DATA_DIR) + "/small_sim.yaml";

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Rows of a CSV file after its header, optionally only those whose first field is `first`.
int csvRows(const std::string& path, const std::string& first = "") {
  std::ifstream in(path);
  std::string line;
  int n = -1;
  while (std::getline(in, line))
    if (!line.empty() && (n < 0 || first.empty() || line.rfind(first + ",", 0) == 0)) ++n;
  return n < 0 ? 0 : n;
}

// The rows of the newest decision in candidates.csv (its first field is the decision number).
int newestDecisionRows(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  std::getline(in, line);
  while (std::getline(in, line))
    if (!line.empty()) last = line.substr(0, line.find(','));
  return last.empty() ? 0 : csvRows(path, last);
}

// Surface voxels as docs/report.md states the rule, counted here on the saved map: occupied,
// outside the ground layer, with a face neighbour that is not occupied (or beyond the grid).
int surfaceVoxels(const std::string& map_path) {
  const vantage::VoxelGrid g = vantage::io::loadMap(map_path);
  auto occupied = [&](int x, int y, int z) {
    return x >= 0 && y >= 0 && z >= 0 && x < g.nx() && y < g.ny() && z < g.nz() &&
           g.state(g.index(x, y, z)) == vantage::VoxelState::Occupied;
  };
  int n = 0;
  for (int z = 0; z < g.nz(); ++z)
    for (int y = 0; y < g.ny(); ++y)
      for (int x = 0; x < g.nx(); ++x)
        if (z != g.groundLayer() && occupied(x, y, z) &&
            !(occupied(x - 1, y, z) && occupied(x + 1, y, z) && occupied(x, y - 1, z) &&
              occupied(x, y + 1, z) && occupied(x, y, z - 1) && occupied(x, y, z + 1)))
          ++n;
  return n;
}

// A fresh folder per test under the system's temporary directory, removed afterwards.
class TempFolderTest : public ::testing::Test {
 protected:
  explicit TempFolderTest(std::string prefix) : prefix_(std::move(prefix)) {}
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / (prefix_ + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;

 private:
  std::string prefix_;
};

class ReportBrowserTest : public TempFolderTest {
 protected:
  ReportBrowserTest() : TempFolderTest("vantage_browser_") {}
  void SetUp() override {
    TempFolderTest::SetUp();
    const Shell probe = shell(script() + " check");
    if (probe.code == kNoBrowser)
      GTEST_SKIP() << "no Chromium installed (apt-get install chromium, or make deps): "
                   << probe.out;
    ASSERT_EQ(probe.code, 0) << probe.out;
  }

  static std::string script() { return std::string(VANTAGE_BROWSER_DIR) + "/headless.sh"; }

  // The attributes of #vantage-status after the page ran (with `png`, a screenshot of the same
  // load is written there).
  std::map<std::string, std::string> status(const std::string& html,
                                            const std::string& fragment = "",
                                            const std::string& png = "") {
    const Shell r = shell(script() + " dom 'file://" + html + fragment + "' " + png);
    EXPECT_EQ(r.code, 0) << r.out;
    dom_ = r.out;
    std::map<std::string, std::string> out;
    const std::size_t at = r.out.find("id=\"vantage-status\"");
    EXPECT_NE(at, std::string::npos) << r.out.substr(0, 2000);
    if (at == std::string::npos) return out;
    const std::string tag = r.out.substr(at, r.out.find('>', at) - at);
    const std::regex attribute("data-([a-z-]+)=\"([^\"]*)\"");
    for (auto it = std::sregex_iterator(tag.begin(), tag.end(), attribute);
         it != std::sregex_iterator(); ++it)
      out[(*it)[1]] = (*it)[2];
    return out;
  }

  // The share of a screenshot's pixels in the blues of the two well-triangulated classes
  // (#253494, #2c7fb8 under the page's shading: blue well above red), and the number of
  // distinct colours.
  static std::pair<double, int> pixelStatistics(const std::string& png) {
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&image, png.c_str())) {
      ADD_FAILURE() << png << ": not a readable PNG";
      return {0.0, 0};
    }
    image.format = PNG_FORMAT_RGB;
    std::vector<unsigned char> rgb(PNG_IMAGE_SIZE(image));
    EXPECT_TRUE(png_image_finish_read(&image, nullptr, rgb.data(), 0, nullptr));
    std::size_t blue = 0;
    std::vector<bool> seen(1 << 15, false);
    int distinct = 0;
    const std::size_t pixels = static_cast<std::size_t>(image.width) * image.height;
    for (std::size_t i = 0; i < pixels; ++i) {
      const int red = rgb[3 * i], green = rgb[3 * i + 1], b = rgb[3 * i + 2];
      if (b - red > 45 && b > 70 && green < b) ++blue;
      const int key = (red >> 3) << 10 | (green >> 3) << 5 | (b >> 3);
      if (!seen[key]) {
        seen[key] = true;
        ++distinct;
      }
    }
    return {static_cast<double>(blue) / static_cast<double>(pixels), distinct};
  }

  std::string dom_;
};

TEST_F(ReportBrowserTest, SimulateDrawsTheMapTheWaypointsAndTheCandidatesOfTheRun) {
  const std::string run = path("sim");
  vantage("simulate " + kSmall + " -q --views 3 --out " + run);
  const auto s = status(run + "/report.html", "#waypoint=2", path("shot.png"));
  ASSERT_FALSE(s.empty());
  EXPECT_EQ(s.at("state"), "drawn");
  EXPECT_EQ(s.at("errors"), "0") << s.at("error-text");
  EXPECT_EQ(s.at("kind"), "simulate");
  EXPECT_EQ(std::stoi(s.at("voxels")), surfaceVoxels(run + "/map"));
  EXPECT_GT(std::stoi(s.at("voxels")), 100);
  EXPECT_EQ(std::stoi(s.at("waypoints")), csvRows(run + "/mission/timeline.csv"));
  EXPECT_EQ(std::stoi(s.at("candidates")), newestDecisionRows(run + "/candidates.csv"));
  EXPECT_GT(std::stoi(s.at("candidates")), 0);
  EXPECT_EQ(s.at("paths"), "1");
  EXPECT_GT(std::stoi(s.at("hull-triangles")), 100);
  EXPECT_EQ(s.at("plots"), "6");
  EXPECT_EQ(s.at("selected-waypoint"), "2");
  // The details of waypoint 2 (as a click shows them) agree with timeline.csv's row.
  std::ifstream timeline(run + "/mission/timeline.csv");
  std::string row;
  while (std::getline(timeline, row) && row.rfind("2,", 0) != 0) {
  }
  std::vector<std::string> cells;
  std::stringstream split(row);
  for (std::string c; std::getline(split, c, ',');) cells.push_back(c);
  ASSERT_EQ(cells.size(), 15u) << "no row of waypoint 2 in timeline.csv";
  const std::smatch m = [&] {
    std::smatch found;
    std::regex_search(
        dom_, found,
        std::regex("waypoint 2: ([a-z]+)[^|]* \\| ETA ([0-9.]+) s \\| time to home ([0-9.]+) s "
                   "\\| margin ([0-9.-]+) s"));
    return found;
  }();
  ASSERT_EQ(m.size(), 5u) << "no details of waypoint 2 in the page";
  EXPECT_EQ(m[1].str(), cells[1]);
  EXPECT_NEAR(std::stod(m[2].str()), std::stod(cells[10]), 0.051);
  EXPECT_NEAR(std::stod(m[3].str()), std::stod(cells[12]), 0.051);
  EXPECT_NEAR(std::stod(m[4].str()), std::stod(cells[13]), 0.051);

  const auto [blue, colours] = pixelStatistics(path("shot.png"));
  EXPECT_GT(blue, 0.01) << "the screenshot shows almost none of the map's voxels";
  std::cout << "screenshot: " << 100 * blue << " % voxel blue, " << colours << " colours\n";
  EXPECT_GT(colours, 200);
}

TEST_F(ReportBrowserTest, WithoutThreeJsThePageSaysSoAndShowsTheRest) {
  const std::string run = path("sim");
  vantage("simulate " + kSmall + " -q --views 2 --out " + run);
  const Shell r =
      shell("VANTAGE_THREE_DIR=" + path("no_three") + " " + VANTAGE_BINARY + " report " + run);
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(
      r.out.find(
          "vantage: error: report.html has no 3-D view: " + path("no_three") +
          "/build/three.min.js is missing (Debian's libjs-three: apt-get install libjs-three, or "
          "make deps; then vantage report " +
          run + ")"),
      std::string::npos)
      << r.out;
  const auto s = status(run + "/report.html", "", path("shot.png"));
  EXPECT_EQ(s.at("state"), "no-three");
  EXPECT_EQ(s.at("errors"), "0") << s.at("error-text");
  EXPECT_EQ(s.at("plots"), "6");
  EXPECT_GT(std::stoi(s.at("summary-rows")), 5);
  EXPECT_NE(dom_.find("has no 3-D view"), std::string::npos);
  // The control of the screenshot statistic: without the 3-D view there is next to no voxel blue.
  const auto [blue, colours] = pixelStatistics(path("shot.png"));
  std::cout << "screenshot without the 3-D view: " << 100 * blue << " % voxel blue, " << colours
            << " colours\n";
  EXPECT_LT(blue, 0.005);
}

TEST_F(ReportBrowserTest, PlanDrawsTheSurveyOnTheHullOfTheUnknownBox) {
  vantage("config --print-defaults > " + path("mission.yaml"));
  const std::string plan = path("plan");
  vantage("plan --mission " + path("mission.yaml") + " --out " + plan);
  const auto s = status(plan + "/report.html");
  EXPECT_EQ(s.at("state"), "drawn");
  EXPECT_EQ(s.at("errors"), "0") << s.at("error-text");
  EXPECT_EQ(s.at("kind"), "plan");
  EXPECT_EQ(std::stoi(s.at("waypoints")), csvRows(plan + "/timeline.csv"));
  EXPECT_GT(std::stoi(s.at("waypoints")), 3);
  EXPECT_EQ(s.at("voxels"), "0");  // nothing is known before the flight
  EXPECT_EQ(s.at("candidates"), "0");
  EXPECT_GT(std::stoi(s.at("hull-triangles")), 100);
}

TEST_F(ReportBrowserTest, CompareDrawsEveryRunAndTheTablesAndFigures) {
  const std::string out = path("cmp");
  vantage("compare " + kSmall +
          " --methods expected_uncertainty,proximity_count --starts 1 --views 2 --out " + out);
  const auto s = status(out + "/report.html");
  EXPECT_EQ(s.at("state"), "drawn");
  EXPECT_EQ(s.at("errors"), "0") << s.at("error-text");
  EXPECT_EQ(s.at("kind"), "compare");
  int runs = 0;
  for (const auto& m : fs::directory_iterator(out + "/runs"))
    for (const auto& r : fs::directory_iterator(m.path()))
      runs += fs::exists(r.path() / "trajectory.csv") ? 1 : 0;
  EXPECT_EQ(runs, 2);
  EXPECT_EQ(std::stoi(s.at("paths")), runs);
  EXPECT_EQ(std::stoi(s.at("voxels")),
            surfaceVoxels(out + "/runs/expected_uncertainty/start_1/map"));
  EXPECT_EQ(s.at("plots"), "6");
  EXPECT_EQ(s.at("tables"), "4");  // summary.md, two methods' per-view tables, the runs
}

TEST_F(ReportBrowserTest, AnOpenLivePageShowsTheNewestDecision) {
  for (const auto& [name, pose] :
       {std::pair<std::string, std::string>{"f1", "0,-22,6,90"}, {"f2", "6,-21,6,110"}})
    vantage("render --scene gz_house_1 --pose " + pose + " --size 64 --out " + path(name));
  vantage("config --print-defaults > " + path("mission.yaml"));
  const std::string live = path("live"), map = path("flight/map");
  const std::string session =
      "session --map " + map + " --mission " + path("mission.yaml") + " --report " + live;
  auto frame = [&](const std::string& f) {
    return "{\"type\":\"frame\",\"depth_png\":\"" + path(f + "/depth.png") +
           "\",\"depth_json\":\"" + path(f + "/depth.json") + "\"}";
  };
  // The page as an operator opened it after the first frame: no decision yet.
  vantage(session, {frame("f1"), "{\"type\":\"quit\"}"});
  fs::copy_file(live + "/report.html", live + "/opened.html");
  const auto before = status(live + "/opened.html");
  EXPECT_EQ(before.at("state"), "drawn");
  EXPECT_EQ(before.at("candidates"), "0");
  // Then a second frame and a decision: the session rewrites report_data.js.
  vantage(session,
          {frame("f2"),
           "{\"type\":\"next\",\"state\":{\"position_m\":[6,-21,6],\"elapsed_s\":60},\"count\":2}",
           "{\"type\":\"quit\"}"});
  const std::string js = readText(live + "/report_data.js");
  const std::string head = "vantageReportUpdate(";
  ASSERT_EQ(js.rfind(head, 0), 0u);
  const nlohmann::json data =
      nlohmann::json::parse(js.substr(head.size(), js.rfind(");") - head.size()));
  ASSERT_GT(data["generated_ms"].get<std::int64_t>(), std::stoll(before.at("generated-ms")));
  // The page opened before reloads it on its timer and draws the newest state.
  const auto s = status(live + "/opened.html");
  EXPECT_EQ(s.at("errors"), "0") << s.at("error-text");
  EXPECT_GE(std::stoi(s.at("updates")), 1);
  EXPECT_EQ(s.at("generated-ms"), std::to_string(data["generated_ms"].get<std::int64_t>()));
  EXPECT_EQ(std::stoi(s.at("candidates")), csvRows(live + "/candidates.csv"));
  EXPECT_GT(std::stoi(s.at("candidates")), 0);
  EXPECT_EQ(std::stoi(s.at("waypoints")), csvRows(live + "/timeline.csv"));
  EXPECT_EQ(csvRows(live + "/frames.csv"), 2);
  EXPECT_EQ(s.at("paths"), "2");  // the frames' sensor origins, the planned return
  EXPECT_EQ(std::stoi(s.at("voxels")), surfaceVoxels(map));
  EXPECT_NE(dom_.find(" update(s) since the page opened"), std::string::npos);
}

// The commands around the page, without a browser: `vantage report`'s exit codes and messages,
// and the files simulate and the live --report folders hold for it.
class ReportCommand : public TempFolderTest {
 protected:
  ReportCommand() : TempFolderTest("vantage_report_cmd_") {}
};

TEST_F(ReportCommand, BadFoldersAndFlagsAreRefusedWithTheRule) {
  fs::create_directories(path("empty"));
  Shell r = shell(std::string(VANTAGE_BINARY) + " report " + path("empty"));
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(
      r.out,
      "vantage: error: " + path("empty") +
          ": not a Vantage output folder: it holds none of summary.json (simulate), plan.json "
          "(plan, "
          "next --out), frames.csv (a live --report folder) or summary.md with runs/ (compare)\n");
  r = shell(std::string(VANTAGE_BINARY) + " report " + path("empty") + " --max-voxels 0");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "vantage: error: --max-voxels = 0: must be >= 1\n");
  r = shell(std::string(VANTAGE_BINARY) + " report " + path("empty") + " --map " + path("nomap"));
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.out.find(path("nomap")), std::string::npos) << r.out;
}

TEST_F(ReportCommand, SimulateWritesThePageAndWhatItIsRebuiltFrom) {
  const std::string run = path("sim");
  const std::string out = vantage("simulate " + kSmall + " -q --views 2 --out " + run);
  EXPECT_NE(out.find("report: " + run + "/report.html (open it in a browser)\n"), std::string::npos)
      << out;
  for (const char* f : {"report.html", "candidates.csv", "mission/plan.json"})
    EXPECT_TRUE(fs::exists(run + "/" + f)) << f;
  EXPECT_NE(readText(run + "/.vantage_outputs").find("report.html"), std::string::npos);
  EXPECT_EQ(
      readText(run + "/candidates.csv").rfind("decision,x_m,y_m,z_m,gain,utility,is_home\n1,", 0),
      0u);
  // mission/plan.json makes the flown mission exportable again.
  vantage("export --plan " + run + "/mission --format litchi --out " + path("again.csv"));
  const std::string rebuilt = vantage("report " + run);
  EXPECT_EQ(rebuilt.rfind("report: " + run + "/report.html (simulate, ", 0), 0u) << rebuilt;
}

TEST_F(ReportCommand, IntegrateAndNextKeepALiveFolder) {
  vantage("render --scene gz_house_1 --pose 0,-22,6,90 --size 48 --out " + path("f1"));
  vantage("render --scene gz_house_1 --pose 6,-21,6,110 --size 48 --out " + path("f2"));
  vantage("config --print-defaults > " + path("mission.yaml"));
  const std::string live = path("live"), map = path("flight/map");
  vantage("integrate -q --map " + map + " --mission " + path("mission.yaml") + " --report " + live +
          " " + path("f1/depth.json") + " " + path("f2/depth.json"));
  EXPECT_EQ(csvRows(live + "/frames.csv"), 2);
  EXPECT_TRUE(fs::exists(live + "/report_data.js"));
  EXPECT_FALSE(fs::exists(live + "/decision.json"));
  std::ofstream(path("state.json")) << R"({"position_m": [6, -21, 6], "elapsed_s": 60})";
  const nlohmann::json reply = nlohmann::json::parse(
      vantage("next --map " + map + " --mission " + path("mission.yaml") + " --state " +
              path("state.json") + " --count 2 --report " + live));
  EXPECT_EQ(reply.at("report"), live + "/report.html");
  EXPECT_EQ(csvRows(live + "/candidates.csv"), reply.at("candidates_valid").get<int>());
  const nlohmann::json decision = nlohmann::json::parse(readText(live + "/decision.json"));
  EXPECT_EQ(decision.at("reply").at("views"), reply.at("views"));
  EXPECT_EQ(decision.at("state").at("elapsed_s"), 60);
  EXPECT_GE(csvRows(live + "/timeline.csv"), 3);  // the views, the return, the landing
  EXPECT_EQ(csvRows(live + "/frames.csv"), 2);    // a decision adds no frame
}

}  // namespace
