// `vantage export` end to end: a saved plan converted to each format; bad input exit codes.

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../io/export_test_plan.h"
#include "io/plan_io.h"

namespace vantage::cli {
namespace {

struct ExportRun {
  int exit_code = -1;
  std::string output;  // stdout + stderr
};

ExportRun runVantage(const std::string& args) {
  ExportRun r;
  const std::string cmd = std::string(VANTAGE_BINARY) + " " + args + " 2>&1";
  if (FILE* p = ::popen(cmd.c_str(), "r")) {
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
    const int status = ::pclose(p);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  return r;
}

TEST(ExportCommand, ConvertsASavedPlan) {
  const std::string dir = io::test::tempDir("cli_export");
  io::savePlan(io::test::squarePlan(), dir + "/planned");
  const ExportRun plan = runVantage("export --plan " + dir + "/planned --format plan --out " + dir +
                       "/m.plan --firmware ardupilot");
  ASSERT_EQ(plan.exit_code, 0) << plan.output;
  EXPECT_EQ(plan.output, "wrote " + dir + "/m.plan\n");
  const nlohmann::json j = nlohmann::json::parse(io::test::readText(dir + "/m.plan"));
  EXPECT_EQ(j["mission"]["firmwareType"], 3);
  for (const char* format : {"wpl", "litchi", "kml", "geojson", "wpml"}) {
    const ExportRun r = runVantage("export --plan " + dir + "/planned/plan.json --format " + format + " --out " +
                      dir + "/m." + format);
    EXPECT_EQ(r.exit_code, 0) << format << ": " << r.output;
    EXPECT_FALSE(io::test::readText(dir + "/m." + format).empty()) << format;
  }
  std::filesystem::remove_all(dir);
}

TEST(ExportCommand, BadInputExitCodes) {
  const std::string dir = io::test::tempDir("cli_export_bad");
  io::savePlan(io::test::squarePlan(), dir);
  const ExportRun format = runVantage("export --plan " + dir + " --format gpx --out " + dir + "/m.gpx");
  EXPECT_EQ(format.exit_code, 2);
  EXPECT_EQ(format.output,
            "vantage: error: --format = \"gpx\": must be one of plan, wpl, litchi, kml, geojson, wpml, "
            "odm, colmap, colmap-positions, metashape\n");
  const ExportRun missing = runVantage("export --plan " + dir + "/none --format kml --out " + dir + "/m.kml");
  EXPECT_EQ(missing.exit_code, 3);
  EXPECT_EQ(missing.output, "vantage: error: " + dir + "/none: no such file\n");
  std::FILE* f = std::fopen((dir + "/broken.json").c_str(), "w");
  std::fputs("{\"format\": \"vantage-plan\", \"version\": 1", f);
  std::fclose(f);
  const ExportRun broken = runVantage("export --plan " + dir + "/broken.json --format kml --out " + dir + "/m.kml");
  EXPECT_EQ(broken.exit_code, 3);
  EXPECT_EQ(broken.output.rfind("vantage: error: " + dir + "/broken.json: not valid JSON", 0), 0u)
      << broken.output;
  EXPECT_EQ(runVantage("export --plan " + dir).exit_code, 2);  // required flags missing
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vantage::cli
