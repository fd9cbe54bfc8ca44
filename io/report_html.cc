#include "io/report_html.h"

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/check.h"
#include "core/error.h"
#include "core/metrics.h"
#include "geometry/hull.h"
#include "io/atomic_file.h"
#include "io/config_io.h"
#include "io/export_common.h"
#include "io/map_io.h"
#include "io/plan_io.h"
#include "io/report.h"
#include "io/scene.h"
#include "io/svg_plot.h"
#include "io/timeline.h"

namespace vantage::io {

const char* const kCandidatesCsvHeader = "decision,x_m,y_m,z_m,gain,utility,is_home";

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

constexpr const char* kFramesCsvHeader = "frame,x_m,y_m,z_m";
constexpr const char* kPoseCsvHeader = "t_s,x_m,y_m,z_m,yaw_deg,pitch_deg";
constexpr const char* kDefaultThreeDir = "/usr/share/javascript/three";
constexpr int kDataVersion = 1;
constexpr int kGoodClasses = 2;  // uncertainty classes 0 and 1: sigma <= 0.1 m (MODEL 8 "good")

std::string join(const std::string& dir, const std::string& name) {
  return (fs::path(dir) / name).string();
}

bool isFile(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}
bool isFolder(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// Numbers as the page gets them: positions to the millimetre, other values to 6 significant digits.
double mm(double v) { return std::round(v * 1000.0) / 1000.0; }
double sig6(double v) {
  if (!std::isfinite(v) || v == 0.0) return v;
  const double scale = std::pow(10.0, 5 - static_cast<int>(std::floor(std::log10(std::fabs(v)))));
  return std::round(v * scale) / scale;
}
ordered_json num(double v) {
  return std::isfinite(v) ? ordered_json(sig6(v)) : ordered_json(nullptr);
}
ordered_json milli(double v) {
  return std::isfinite(v) ? ordered_json(mm(v)) : ordered_json(nullptr);
}  // s or m
ordered_json point(const Eigen::Vector3d& p) {
  return ordered_json::array({mm(p.x()), mm(p.y()), mm(p.z())});
}

// Summary values: fixed decimals with a unit, "n/a" when not finite.
std::string fixed(double v, int decimals, const std::string& unit = "") {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return std::string(buf) + (unit.empty() ? "" : " " + unit);
}
std::string percent(double frac) {
  return std::isfinite(frac) ? fixed(100.0 * frac, 1, "%") : "n/a";
}
std::string vecText(const Eigen::Vector3d& p) {
  return "(" + fixed(p.x(), 1) + ", " + fixed(p.y(), 1) + ", " + fixed(p.z(), 1) + ") m";
}
std::string count(std::int64_t n) {  // 12 345 678
  std::string s = std::to_string(n), out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (i > 0 && (s.size() - i) % 3 == 0 && s[i - 1] != '-') out += ' ';
    out += s[i];
  }
  return out;
}

std::string inQuotes(const std::string& s) { return "'" + s + "'"; }

// --- files in ------------------------------------------------------------------------------

struct Csv {
  std::string path;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> lines;  // line number of each row
};

std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

// A CSV file of Vantage's (no quoting): the header, then rows of as many fields. `expected`
// (when not empty) is the exact header line.
Csv readCsv(const std::string& path, const std::string& expected = "") {
  Csv csv;
  csv.path = path;
  std::istringstream in(readFile(path));
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (number == 1) {
      if (!expected.empty() && line != expected)
        throw InputError(path + ":1: header " + inQuotes(line) + ": must be " + inQuotes(expected));
      csv.header = splitCsvLine(line);
      continue;
    }
    if (line.empty()) continue;
    std::vector<std::string> cells = splitCsvLine(line);
    if (cells.size() != csv.header.size())
      throw InputError(path + ":" + std::to_string(number) + ": " + std::to_string(cells.size()) +
                       " fields: must be " + std::to_string(csv.header.size()) +
                       ", as in the header");
    csv.rows.push_back(std::move(cells));
    csv.lines.push_back(number);
  }
  if (number == 0) throw InputError(path + ": empty file: must start with a header line");
  return csv;
}

int column(const Csv& csv, const std::string& name) {
  const auto it = std::find(csv.header.begin(), csv.header.end(), name);
  if (it == csv.header.end())
    throw InputError(csv.path + ":1: no column " + inQuotes(name) + " in the header");
  return static_cast<int>(it - csv.header.begin());
}

// The cell as a number; empty cells are NaN unless `finite` (then an error like any non-number).
double cellNumber(const Csv& csv, std::size_t row, int col, bool finite = true) {
  const std::string& s = csv.rows[row][static_cast<std::size_t>(col)];
  if (s.empty() && !finite) return std::numeric_limits<double>::quiet_NaN();
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || (finite && !std::isfinite(v)))
    throw InputError(csv.path + ":" + std::to_string(csv.lines[row]) + ": " +
                     csv.header[static_cast<std::size_t>(col)] + " = " + inQuotes(s) +
                     ": must be a " + (finite ? "finite " : "") + "number");
  return v;
}

Eigen::Vector3d cellPoint(const Csv& csv, std::size_t row, int col_x) {
  return {cellNumber(csv, row, col_x), cellNumber(csv, row, col_x + 1),
          cellNumber(csv, row, col_x + 2)};
}

json readJson(const std::string& path) {
  try {
    return json::parse(readFile(path));
  } catch (const json::exception& e) {
    throw InputError(path + ": not valid JSON: " + e.what());
  }
}

// Typed fields of a JSON object read from `path`, with messages naming the field and the rule.
class JsonFields {
 public:
  JsonFields(json j, std::string path) : j_(std::move(j)), path_(std::move(path)) {
    if (!j_.is_object()) throw InputError(path_ + ": must be a JSON object");
  }
  bool has(const std::string& key) const { return j_.contains(key); }
  const json& at(const std::string& key) const {
    if (!j_.contains(key)) throw InputError(path_ + ": field " + key + " is missing");
    return j_.at(key);
  }
  std::string string(const std::string& key) const {
    const json& v = at(key);
    if (!v.is_string()) fail(key, v, "must be a string");
    return v.get<std::string>();
  }
  double number(const std::string& key) const {  // null (not finite when written) is NaN
    const json& v = at(key);
    if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (!v.is_number()) fail(key, v, "must be a number or null");
    return v.get<double>();
  }
  double optionalNumber(const std::string& key) const {
    return has(key) ? number(key) : std::numeric_limits<double>::quiet_NaN();
  }
  std::int64_t integer(const std::string& key) const {
    const json& v = at(key);
    if (!v.is_number_integer()) fail(key, v, "must be an integer");
    return v.get<std::int64_t>();
  }
  bool boolean(const std::string& key) const {
    const json& v = at(key);
    if (!v.is_boolean()) fail(key, v, "must be true or false");
    return v.get<bool>();
  }
  Eigen::Vector3d point(const std::string& key) const {
    const json& v = at(key);
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() ||
        !v[2].is_number())
      fail(key, v, "must be an array of 3 numbers");
    return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
  }
  std::vector<Eigen::Vector3d> points(const std::string& key) const {
    const json& v = at(key);
    std::vector<Eigen::Vector3d> out;
    if (!v.is_array()) fail(key, v, "must be an array of [x, y, z] points");
    for (const json& p : v) {
      if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() ||
          !p[2].is_number())
        fail(key, p, "must be an array of [x, y, z] points");
      out.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
    }
    return out;
  }
  JsonFields object(const std::string& key) const {
    return JsonFields(at(key), path_ + ": field " + key);
  }

 private:
  [[noreturn]] void fail(const std::string& key, const json& v, const std::string& rule) const {
    std::string text = v.dump(-1, ' ', false, json::error_handler_t::replace);
    if (text.size() > 60) text = text.substr(0, 57) + "...";
    throw InputError(path_ + ": field " + key + " = " + text + ": " + rule);
  }
  json j_;
  std::string path_;
};

mission::Config readRunConfig(const std::string& dir) {
  const std::string path = join(dir, "run.yaml");
  if (!isFile(path))
    throw InputError(
        path +
        ": missing: the effective configuration of the run (box, start, hull options) is needed");
  try {
    return loadConfig(path);
  } catch (const ConfigError& e) {
    throw InputError(e.what());  // a file of the folder: input to the report
  }
}

std::vector<DecisionCandidates> readCandidates(const std::string& path) {
  const Csv csv = readCsv(path, kCandidatesCsvHeader);
  std::vector<DecisionCandidates> out;
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    const double d = cellNumber(csv, r, 0);
    if (d < 1 || d != std::floor(d) || d > 1e9)
      throw InputError(csv.path + ":" + std::to_string(csv.lines[r]) +
                       ": decision = " + inQuotes(csv.rows[r][0]) + ": must be an integer >= 1");
    const std::string& home = csv.rows[r][6];
    if (home != "0" && home != "1")
      throw InputError(csv.path + ":" + std::to_string(csv.lines[r]) +
                       ": is_home = " + inQuotes(home) + ": must be 0 or 1");
    mission::CandidateSummary c;
    c.position_m = cellPoint(csv, r, 1);
    c.gain = cellNumber(csv, r, 4);
    c.utility = cellNumber(csv, r, 5);
    c.is_home = home == "1";
    if (out.empty() || out.back().decision != static_cast<int>(d)) {
      if (!out.empty() && out.back().decision > static_cast<int>(d))
        throw InputError(csv.path + ":" + std::to_string(csv.lines[r]) +
                         ": decision = " + inQuotes(csv.rows[r][0]) +
                         ": must not decrease (rows are grouped by decision)");
      out.push_back({static_cast<int>(d), {}});
    }
    out.back().candidates.push_back(c);
  }
  return out;
}

std::vector<Eigen::Vector3d> readPoints(const std::string& path, const std::string& header) {
  const Csv csv = readCsv(path, header);
  const int x = column(csv, "x_m");
  std::vector<Eigen::Vector3d> out;
  for (std::size_t r = 0; r < csv.rows.size(); ++r) out.push_back(cellPoint(csv, r, x));
  return out;
}

// --- the page's data ------------------------------------------------------------------------

struct Page {
  std::string kind, title, folder;
  bool live = false;
  ordered_json data;
  ReportWritten written;
};

void summaryRow(Page& p, const std::string& label, const std::string& value) {
  p.data["summary"].push_back({label, value});
}
void note(Page& p, const std::string& text) { p.data["notes"].push_back(text); }

ordered_json voxelKeys(const DrawnVoxels& v) {
  ordered_json keys = ordered_json::array();
  for (const Eigen::Vector3i& k : v.keys) {
    keys.push_back(k.x());
    keys.push_back(k.y());
    keys.push_back(k.z());
  }
  return keys;
}

std::string capRule(const DrawnVoxels& v, std::int64_t max_drawn, const std::string& what) {
  const std::int64_t drawn = static_cast<std::int64_t>(v.keys.size());
  if (v.stride == 1)
    return "all " + count(v.total) + " " + what + " are drawn (at most " + count(max_drawn) +
           "; beyond that every k-th in index order)";
  return count(drawn) + " of the " + count(v.total) + " " + what + " are drawn: every " +
         std::to_string(v.stride) + "-th in index order, k = ceil(" + count(v.total) + " / " +
         count(max_drawn) + "), to draw at most " + count(max_drawn);
}

void addMap(Page& p, const VoxelGrid& grid, const std::string& map_name,
            const mission::Config& config, const ReportOptions& options) {
  const DrawnVoxels surface = surfaceVoxels(grid, options.max_surface_voxels);
  const DrawnVoxels frontier = frontierVoxels(grid, options.max_frontier_voxels);
  ordered_json v;
  v["voxel_size_m"] = grid.voxelSize();
  v["origin_m"] = point(grid.origin());
  v["total"] = surface.total;
  v["stride"] = surface.stride;
  v["keys"] = voxelKeys(surface);
  v["classes"] = surface.classes;
  p.data["voxels"] = v;
  ordered_json f;
  f["total"] = frontier.total;
  f["stride"] = frontier.stride;
  f["keys"] = voxelKeys(frontier);
  p.data["frontier"] = f;
  p.written.surface_voxels_drawn = static_cast<std::int64_t>(surface.keys.size());
  p.written.frontier_voxels_drawn = static_cast<std::int64_t>(frontier.keys.size());
  summaryRow(p, "map",
             map_name + ": " + count(surface.total) + " surface voxels, " +
                 count(exploredVoxels(grid)) + " explored of " + count(grid.size()) + ", voxel " +
                 fixed(grid.voxelSize(), 2, "m"));
  note(p,
       "Voxels: the surface of the map (occupied voxels outside the ground layer with a face to a "
       "voxel that is not occupied), coloured by sigma = sqrt(lambda_max) of the surface point's "
       "covariance; " +
           capRule(surface, options.max_surface_voxels, "surface voxels") + ".");
  note(p, "Frontier (hidden until shown): unknown voxels with a free face neighbour; " +
              capRule(frontier, options.max_frontier_voxels, "frontier voxels") + ".");
  try {
    const geometry::Hull hull = geometry::buildHull(grid, config.hull);
    ordered_json h;
    ordered_json vertices = ordered_json::array(), triangles = ordered_json::array();
    for (const Eigen::Vector3d& q : hull.vertices)
      for (int a = 0; a < 3; ++a) vertices.push_back(mm(q[a]));
    for (const Eigen::Vector3i& t : hull.triangles)
      for (int a = 0; a < 3; ++a) triangles.push_back(t[a]);
    h["vertices_m"] = vertices;
    h["triangles"] = triangles;
    p.data["hull"] = h;
    note(p, "Hull: the alpha wrap of this map (offset " + fixed(config.hull.offset_m, 1, "m") +
                ", alpha " + fixed(config.hull.alpha_m, 1, "m") +
                "), as the next decision would build it; " +
                count(static_cast<std::int64_t>(hull.triangles.size())) + " triangles, " +
                fixed(hull.areaM2(), 0, "m^2") + ".");
  } catch (const Error& e) {
    note(p, std::string("No hull: ") + e.what());
  }
}

void addNoMap(Page& p, const std::string& why) {
  summaryRow(p, "map", "none drawn: " + why);
  note(p, "No map is drawn: " + why + ".");
}

void addBox(Page& p, const Box& box) {
  p.data["box"] = {{"min_m", point(box.min_m)}, {"max_m", point(box.max_m)}};
}

// Waypoints (with their timing), the planned path through them and the geofence of a plan.
void addPlan(Page& p, const mission::MissionPlan& plan, const std::string& name) {
  ordered_json wps = ordered_json::array();
  for (std::size_t i = 0; i < plan.waypoints.size(); ++i) {
    const mission::Waypoint& w = plan.waypoints[i];
    ordered_json o;
    o["index"] = static_cast<int>(i);
    o["kind"] = waypointKindName(w.kind);
    o["position_m"] = point(w.position_m);
    o["yaw_deg"] = num(radToDeg(w.yaw_rad));
    o["gimbal_pitch_deg"] = num(radToDeg(w.gimbal_pitch_rad));
    o["eta_s"] = milli(w.eta_s);
    o["distance_m"] = milli(w.distance_m);
    o["time_home_s"] = milli(w.time_home_s);
    o["margin_s"] = milli(w.margin_s);
    o["after_critical"] = w.after_critical;
    wps.push_back(o);
  }
  p.data["waypoints"] = wps;
  p.data["waypoints_source"] = name;
  p.written.waypoints = static_cast<int>(plan.waypoints.size());
  if (plan.geofence_m.size() >= 3) {
    ordered_json poly = ordered_json::array();
    for (const Eigen::Vector2d& q : plan.geofence_m) poly.push_back({mm(q.x()), mm(q.y())});
    p.data["geofence"] = {
        {"polygon_m", poly}, {"z_min_m", 0.0}, {"z_max_m", mm(plan.max_altitude_m)}};
  }
}

void addPlanSummary(Page& p, const mission::MissionPlan& plan) {
  int views = 0;
  double min_margin = std::numeric_limits<double>::infinity();
  for (const mission::Waypoint& w : plan.waypoints) {
    views += w.kind == mission::WaypointKind::View ? 1 : 0;
    min_margin = std::min(min_margin, w.margin_s);
  }
  summaryRow(p, "waypoints",
             std::to_string(plan.waypoints.size()) + " (" + std::to_string(views) + " views)");
  if (!plan.waypoints.empty()) {
    const mission::Waypoint& last = plan.waypoints.back();
    summaryRow(p, "predicted duration",
               fixed(last.eta_s, 1, "s") + " of " + fixed(plan.time_limit_s, 0, "s"));
    summaryRow(p, "distance", fixed(last.distance_m, 1, "m"));
    summaryRow(
        p, "margin",
        fixed(last.margin_s, 1, "s") + " at the end, " + fixed(min_margin, 1, "s") + " at least");
  }
  summaryRow(p, "t_critical", fixed(plan.t_critical_s, 1, "s"));
  summaryRow(p, "return home",
             plan.return_planned ? "planned" : "none: no clear return could be planned");
}

void addPath(Page& p, const std::string& name, const std::string& colour,
             const std::vector<Eigen::Vector3d>& pts, bool dashed = false) {
  ordered_json flat = ordered_json::array();
  for (const Eigen::Vector3d& q : pts)
    for (int a = 0; a < 3; ++a) flat.push_back(mm(q[a]));
  p.data["paths"].push_back(
      {{"name", name}, {"colour", colour}, {"dashed", dashed}, {"points_m", flat}});
}

void addDecisions(Page& p, const std::vector<DecisionCandidates>& decisions,
                  const std::string& label_prefix) {
  for (const DecisionCandidates& d : decisions) {
    std::vector<mission::CandidateSummary> ranked = d.candidates;  // best utility first
    std::stable_sort(ranked.begin(), ranked.end(),
                     [](const auto& a, const auto& b) { return a.utility > b.utility; });
    ordered_json cands = ordered_json::array();
    for (const mission::CandidateSummary& c : ranked)
      cands.push_back({mm(c.position_m.x()), mm(c.position_m.y()), mm(c.position_m.z()),
                       num(c.gain), num(c.utility), c.is_home ? 1 : 0});
    p.data["decisions"].push_back({{"decision", d.decision},
                                   {"label", label_prefix + std::to_string(d.decision)},
                                   {"candidates", cands}});
  }
  p.written.candidates =
      decisions.empty() ? 0 : static_cast<int>(decisions.back().candidates.size());
}

void addPlot(Page& p, const std::string& dir, const std::string& name) {
  const std::string path = join(dir, name);
  if (!isFile(path)) {
    note(p, name + " is not in the folder.");
    return;
  }
  p.data["plots"].push_back({{"name", name}, {"svg", readFile(path)}});
}

void addCsvTable(Page& p, const std::string& title, const std::string& path,
                 const std::vector<std::string>& columns) {
  const Csv csv = readCsv(path);
  std::vector<int> cols;
  for (const std::string& c : columns) cols.push_back(column(csv, c));
  if (columns.empty())
    for (std::size_t c = 0; c < csv.header.size(); ++c) cols.push_back(static_cast<int>(c));
  ordered_json t;
  t["title"] = title;
  t["columns"] = ordered_json::array();
  for (int c : cols) t["columns"].push_back(csv.header[static_cast<std::size_t>(c)]);
  t["rows"] = ordered_json::array();
  for (const auto& row : csv.rows) {
    ordered_json r = ordered_json::array();
    for (int c : cols) r.push_back(row[static_cast<std::size_t>(c)]);
    t["rows"].push_back(r);
  }
  p.data["tables"].push_back(t);
}

// Draws the map (ReportOptions::map, else DIR/map.vmap), or says `missing` where it would be.
void addMapOf(Page& p, const std::string& dir, const ReportOptions& options, const mission::Config& config,
              const std::string& missing) {
  if (options.map) {
    addMap(p, *options.map, options.map_name.empty() ? "the map" : options.map_name, config, options);
  } else if (isFile(join(dir, "map.vmap"))) {
    addMap(p, loadMap(join(dir, "map")), "map.vmap", config, options);
  } else {
    addNoMap(p, missing);
  }
}

// --- the kinds of folder --------------------------------------------------------------------

void buildSimulate(Page& p, const std::string& dir, const ReportOptions& options) {
  const std::string summary_path = join(dir, "summary.json");
  const JsonFields s(readJson(summary_path), summary_path);
  const mission::Config config = readRunConfig(dir);
  summaryRow(p, "status", s.string("status") + " (" + s.string("reason") + ")");
  summaryRow(p, "views", std::to_string(s.integer("views")));
  summaryRow(p, "mission time",
             fixed(s.number("mission_time_s"), 1, "s") + " of " +
                 fixed(config.mission.time_limit_s, 0, "s"));
  summaryRow(p, "path length", fixed(s.number("path_length_m"), 1, "m"));
  if (s.has("landed")) summaryRow(p, "landed", s.boolean("landed") ? "yes" : "no");
  if (s.has("t_critical_s")) summaryRow(p, "t_critical", fixed(s.number("t_critical_s"), 1, "s"));
  if (s.has("return_trigger")) summaryRow(p, "return trigger", s.string("return_trigger"));
  if (s.has("final_global_uncertainty"))
    summaryRow(p, "global uncertainty", fixed(s.number("final_global_uncertainty"), 4));
  if (s.has("final_surface_observed_frac"))
    summaryRow(p, "coverage",
               "visible surface observed " + percent(s.number("final_surface_observed_frac")) +
                   " (sigma <= 0.1 m: " + percent(s.optionalNumber("final_surface_good_frac")) +
                   "), all surface " +
                   percent(s.optionalNumber("final_surface_observed_all_frac")));
  if (s.has("decision_wall_median_s"))
    summaryRow(p, "decision time",
               "median " + fixed(s.number("decision_wall_median_s"), 3, "s") + ", p90 " +
                   fixed(s.optionalNumber("decision_wall_p90_s"), 3, "s"));
  if (s.has("min_clearance_to_mesh_m"))
    summaryRow(p, "min clearance to the mesh", fixed(s.number("min_clearance_to_mesh_m"), 2, "m"));

  addBox(p, config.mission.box);
  p.data["home_m"] = point(config.mission.start_m);
  addMapOf(p, dir, options, config, join(dir, "map.vmap") + " is missing");

  const std::string trajectory = join(dir, "trajectory.csv");
  if (!isFile(trajectory)) throw InputError(trajectory + ": missing: the flown path of the run");
  addPath(p, "flown path", "#222222", readPoints(trajectory, kPoseCsvHeader));
  const std::string plan_path = join(dir, "mission/plan.json");
  if (isFile(plan_path))
    addPlan(p, loadPlan(plan_path), "mission/plan.json");
  else
    note(p,
         "No waypoints: mission/plan.json is not in the folder (written by simulate since issue "
         "20).");
  const std::string cands = join(dir, "candidates.csv");
  if (isFile(cands))
    addDecisions(p, readCandidates(cands), "view ");
  else
    note(
        p,
        "No candidates: candidates.csv is not in the folder (written by simulate since issue 20).");
  for (const char* name : {"uncertainty.svg", "explored.svg", "path_length.svg",
                           "direction_histogram.svg", "path_top.svg", "path_side.svg"})
    addPlot(p, dir, name);
  const std::string metrics = join(dir, "metrics.csv");
  if (isFile(metrics))
    addCsvTable(p, "Views (metrics.csv; docs/outputs.md has every column)", metrics,
                {"view", "mission_time_s", "path_length_m", "global_uncertainty", "explored_voxels",
                 "surface_observed_frac", "gain", "utility", "margin_s", "decision_wall_s",
                 "candidates_reachable"});
}

void buildPlan(Page& p, const std::string& dir, const ReportOptions& options) {
  const mission::MissionPlan plan = loadPlan(join(dir, "plan.json"));
  const mission::Config config = readRunConfig(dir);
  addPlanSummary(p, plan);
  addBox(p, config.mission.box);
  p.data["home_m"] = point(plan.start_m);
  addPlan(p, plan, "plan.json");
  addMapOf(p, dir, options, config, "the folder holds no map (vantage report DIR --map MAP draws one)");
  const std::string cands = join(dir, "candidates.csv");
  if (isFile(cands)) {
    const std::vector<DecisionCandidates> d = readCandidates(cands);
    addDecisions(p, d, "decision ");
    summaryRow(p, "candidates",
               std::to_string(p.written.candidates) + " valid (the newest decision)");
  } else {
    note(p,
         "No candidates: this plan was not chosen among scored candidates (an initial survey), or "
         "candidates.csv is not in the folder.");
  }
}

void buildLive(Page& p, const std::string& dir, const ReportOptions& options) {
  const mission::Config config = readRunConfig(dir);
  const std::vector<Eigen::Vector3d> frames = readPoints(join(dir, "frames.csv"), kFramesCsvHeader);
  p.live = true;
  const std::string decision_path = join(dir, "decision.json");
  if (isFile(decision_path)) {
    const json j = readJson(decision_path);
    const JsonFields d(j, decision_path);
    const JsonFields state = d.object("state");
    const JsonFields reply = d.object("reply");
    const Eigen::Vector3d vehicle = state.point("position_m");
    summaryRow(p, "decision",
               reply.string("status") +
                   (reply.string("reason").empty() ? "" : " (" + reply.string("reason") + ")"));
    summaryRow(p, "vehicle", vecText(vehicle) + " at " + fixed(state.number("elapsed_s"), 1, "s"));
    summaryRow(p, "candidates",
               std::to_string(reply.integer("candidates_valid")) + " valid of " +
                   std::to_string(reply.integer("candidates_sampled")) + " sampled");
    summaryRow(p, "t_critical at the decision",
               fixed(reply.number("t_critical_s"), 1, "s") +
                   (reply.boolean("time_cost_active") ? " (time cost on)" : " (time cost off)"));
    summaryRow(p, "decision time", fixed(reply.number("decision_wall_s"), 3, "s"));
    p.data["vehicle_m"] = point(vehicle);
    const std::vector<Eigen::Vector3d> back = reply.points("return_path_m");
    if (!back.empty()) addPath(p, "planned return from the vehicle", "#d62728", back, true);
    if (d.has("remaining_note") && !d.string("remaining_note").empty())
      summaryRow(p, "remaining mission", d.string("remaining_note"));
  } else {
    summaryRow(p, "decision", "none yet");
  }
  summaryRow(p, "frames", std::to_string(frames.size()) + " integrated");
  addBox(p, config.mission.box);
  p.data["home_m"] = point(config.mission.start_m);
  if (!frames.empty()) addPath(p, "frames integrated (sensor origins)", "#1f77b4", frames);
  const std::string plan_path = join(dir, "plan.json");
  if (isFile(plan_path)) {
    const mission::MissionPlan plan = loadPlan(plan_path);
    addPlan(p, plan, "plan.json (the remaining mission)");
    addPlanSummary(p, plan);
  }
  addMapOf(p, dir, options, config, "no map was given (vantage report DIR --map MAP draws one)");
  const std::string cands = join(dir, "candidates.csv");
  if (isFile(cands)) addDecisions(p, readCandidates(cands), "decision ");
}

// A markdown table of summary.md: rows of "| a | b |", the second one the separator.
void addMarkdownTable(Page& p, const std::string& path) {
  std::istringstream in(readFile(path));
  ordered_json t;
  t["title"] = "Summary (summary.md)";
  t["columns"] = ordered_json::array();
  t["rows"] = ordered_json::array();
  std::string line;
  int number = 0, table_lines = 0;
  auto cells = [](const std::string& l) {
    std::vector<std::string> out;
    std::string s = l.substr(1, l.size() - (l.back() == '|' ? 2 : 1));
    std::istringstream parts(s);
    for (std::string c; std::getline(parts, c, '|');) {
      const std::size_t a = c.find_first_not_of(' '), b = c.find_last_not_of(' ');
      out.push_back(a == std::string::npos ? "" : c.substr(a, b - a + 1));
    }
    return out;
  };
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] != '|') {
      if (!line.empty() && line[0] != '#') note(p, line);
      continue;
    }
    ++table_lines;
    const std::vector<std::string> c = cells(line);
    if (table_lines == 1) {
      for (const std::string& h : c) t["columns"].push_back(h);
    } else if (table_lines > 2) {
      if (c.size() != t["columns"].size())
        throw InputError(path + ":" + std::to_string(number) + ": " + std::to_string(c.size()) +
                         " cells: must be " + std::to_string(t["columns"].size()) +
                         ", as in the table's header");
      t["rows"].push_back(c);
    }
  }
  if (table_lines < 3)
    throw InputError(path + ": no table (a header, a separator and a row of '|' cells)");
  p.data["tables"].push_back(t);
}

void buildCompare(Page& p, const std::string& dir, const ReportOptions& options) {
  addMarkdownTable(p, join(dir, "summary.md"));
  std::vector<std::string> methods;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    const std::string suffix = "_per_view.csv";
    if (n.size() > suffix.size() && n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0)
      methods.push_back(n.substr(0, n.size() - suffix.size()));
  }
  std::sort(methods.begin(), methods.end());
  if (methods.empty())
    throw InputError(dir + ": no <method>_per_view.csv: not the output folder of vantage compare");
  summaryRow(p, "methods", std::to_string(methods.size()));
  int runs_total = 0;
  ordered_json runs_table;
  runs_table["title"] = "Runs (each folder is a simulate output: vantage report FOLDER draws it)";
  runs_table["columns"] = {
      "method", "start", "status", "views", "path length [m]", "global uncertainty", "folder"};
  runs_table["rows"] = ordered_json::array();
  bool map_drawn = false;
  for (std::size_t m = 0; m < methods.size(); ++m) {
    addCsvTable(p, methods[m] + ": mean and std per view (" + methods[m] + "_per_view.csv)",
                join(dir, methods[m] + "_per_view.csv"), {});
    const std::string method_dir = join(join(dir, "runs"), methods[m]);
    if (!isFolder(method_dir))
      throw InputError(method_dir + ": missing: the runs of method " + methods[m]);
    std::vector<int> starts;
    for (const auto& e : fs::directory_iterator(method_dir)) {
      const std::string n = e.path().filename().string();
      if (n.rfind("start_", 0) == 0 && n.size() > 6 &&
          n.find_first_not_of("0123456789", 6) == std::string::npos)
        starts.push_back(std::stoi(n.substr(6)));
    }
    std::sort(starts.begin(), starts.end());
    for (int k : starts) {
      const std::string run = join(method_dir, "start_" + std::to_string(k));
      const std::string summary_path = join(run, "summary.json");
      const JsonFields s(readJson(summary_path), summary_path);
      const std::string trajectory = join(run, "trajectory.csv");
      if (!isFile(trajectory))
        throw InputError(trajectory + ": missing: the flown path of the run");
      addPath(p, methods[m] + ", start " + std::to_string(k), seriesColour(static_cast<int>(m)),
              readPoints(trajectory, kPoseCsvHeader));
      runs_table["rows"].push_back({methods[m], std::to_string(k), s.string("status"),
                                    std::to_string(s.integer("views")),
                                    fixed(s.number("path_length_m"), 1),
                                    fixed(s.optionalNumber("final_global_uncertainty"), 4),
                                    "runs/" + methods[m] + "/start_" + std::to_string(k)});
      ++runs_total;
      if (!map_drawn) {
        const mission::Config config = readRunConfig(run);
        addBox(p, config.mission.box);
        const std::string name = "runs/" + methods[m] + "/start_" + std::to_string(k) + "/map.vmap (for context)";
        if (options.map) {
          addMap(p, *options.map, name, config, options);
          map_drawn = true;
        } else if (isFile(join(run, "map.vmap"))) {
          addMap(p, loadMap(join(run, "map")), name, config, options);
          map_drawn = true;
        }
      }
    }
  }
  summaryRow(p, "runs", std::to_string(runs_total) + " (one flown path each, coloured by method)");
  p.data["tables"].push_back(runs_table);
  if (!map_drawn) addNoMap(p, "no run folder holds map.vmap");
  for (const char* name : {"fig7a_uncertainty.svg", "fig7b_explored.svg",
                           "fig8_direction_histogram.svg", "fig9a_path_length.svg",
                           "fig9b_uncertainty_vs_distance.svg", "fig10_uncertainty_vs_time.svg"})
    addPlot(p, dir, name);
}

// --- the page -------------------------------------------------------------------------------

std::string threeDir(const ReportOptions& options) {
  if (!options.three_dir.empty()) return options.three_dir;
  const char* env = std::getenv("VANTAGE_THREE_DIR");
  return env && *env ? env : kDefaultThreeDir;
}

// Code safe inside <script>: "</" written as "<\/" (the same in a JavaScript string or regex).
std::string scriptSafe(std::string code) {
  for (std::size_t at = code.find("</"); at != std::string::npos; at = code.find("</", at + 3))
    code.insert(at + 1, "\\");
  return code;
}
// JSON safe inside <script>: every "<" (only in strings) written as the escape \u003c, so that
// no "</script" or "<!--" of a file's text can end or garble the script element.
std::string jsonScriptSafe(const std::string& json_text) {
  std::string out;
  out.reserve(json_text.size());
  for (char c : json_text) {
    if (c == '<')
      out += "\\u003c";
    else
      out += c;
  }
  return out;
}

// The template with each placeholder replaced once (InputError naming the template when one
// is missing or repeated: a broken installation).
std::string fillTemplate(const std::string& path, const std::string& text,
                         const std::vector<std::pair<std::string, std::string>>& values) {
  std::vector<std::pair<std::size_t, std::size_t>> at;  // position, value index
  for (std::size_t k = 0; k < values.size(); ++k) {
    const std::size_t pos = text.find(values[k].first);
    if (pos == std::string::npos || text.find(values[k].first, pos + 1) != std::string::npos)
      throw InputError(path + ": placeholder " + values[k].first +
                       " must appear exactly once (a broken installation)");
    at.emplace_back(pos, k);
  }
  std::sort(at.begin(), at.end());
  std::string out;
  std::size_t from = 0;
  for (const auto& [pos, k] : at) {
    out.append(text, from, pos - from);
    out += values[k].second;
    from = pos + values[k].first.size();
  }
  out.append(text, from, std::string::npos);
  return out;
}

std::int64_t nowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string utcText(std::int64_t ms) {
  const std::time_t t = static_cast<std::time_t>(ms / 1000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return buf;
}

std::string kindOf(const std::string& dir) {
  if (isFile(join(dir, "summary.md")) && isFolder(join(dir, "runs"))) return "compare";
  if (isFile(join(dir, "summary.json"))) return "simulate";
  if (isFile(join(dir, "frames.csv"))) return "live";
  if (isFile(join(dir, "plan.json"))) return "plan";
  if (!isFolder(dir)) throw InputError(dir + ": no such folder");
  throw InputError(
      dir +
      ": not a Vantage output folder: it holds none of summary.json (simulate), plan.json "
      "(plan, next --out), frames.csv (a live --report folder) or summary.md with runs/ (compare)");
}

// A page written into a folder replaced as a set (io/output_folder.h) after the set was made
// (`vantage report` on a compare run) joins the set's list, so that the next set does not carry
// it over as the operator's own file.
void listInOutputSet(const std::string& dir, const std::string& name) {
  const std::string manifest = join(dir, ".vantage_outputs");
  if (!isFile(manifest)) return;
  std::string text = readFile(manifest);
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);)
    if (line == name) return;
  if (!text.empty() && text.back() != '\n') text += '\n';
  writeFileAtomic(manifest, text + name + "\n");
}

void ensureFramesCsv(const std::string& dir) {
  const std::string path = join(dir, "frames.csv");
  if (!isFile(path)) writeFileAtomic(path, std::string(kFramesCsvHeader) + "\n");
}

}  // namespace

std::string candidatesCsv(const std::vector<DecisionCandidates>& decisions) {
  std::string out = std::string(kCandidatesCsvHeader) + "\n";
  char line[256];
  for (const DecisionCandidates& d : decisions)
    for (const mission::CandidateSummary& c : d.candidates) {
      std::snprintf(line, sizeof line, "%d,%.4f,%.4f,%.4f,%.10g,%.10g,%d\n", d.decision,
                    c.position_m.x(), c.position_m.y(), c.position_m.z(), c.gain, c.utility,
                    c.is_home ? 1 : 0);
      out += line;
    }
  return out;
}

std::vector<DecisionCandidates> missionCandidates(const mission::MissionResult& result) {
  std::vector<DecisionCandidates> out;
  for (const mission::ViewRecord& v : result.views) out.push_back({v.view, v.candidates});
  return out;
}

std::vector<mission::CandidateSummary> candidateSummaries(
    const std::vector<mission::RankedCandidate>& ranked) {
  std::vector<mission::CandidateSummary> out;
  for (const mission::RankedCandidate& c : ranked) {
    mission::CandidateSummary s;
    s.position_m = c.pose.position_m;
    s.gain = c.gain;
    s.utility = c.utility;
    s.is_home = c.is_home;
    s.gain_exact = c.gain_exact;
    out.push_back(s);
  }
  return out;
}

namespace {

// Every voxel passing `keep`, capped as DrawnVoxels says; `neighbour` tells whether a
// 6-neighbour makes the voxel count (`outside`: what a neighbour beyond the grid counts as).
template <class Keep, class Neighbour>
DrawnVoxels collectVoxels(const VoxelGrid& grid, std::int64_t max_drawn, bool outside, Keep keep,
                          Neighbour neighbour) {
  const int nx = grid.nx(), ny = grid.ny(), nz = grid.nz();
  const std::int64_t sx = 1, sy = nx, sz = static_cast<std::int64_t>(nx) * ny;
  std::vector<std::int64_t> found;
  for (int iz = 0; iz < nz; ++iz)
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < nx; ++ix) {
        const std::int64_t i = grid.index(ix, iy, iz);
        if (!keep(i, iz)) continue;
        const bool hit =
            (ix > 0 ? neighbour(i - sx) : outside) || (ix + 1 < nx ? neighbour(i + sx) : outside) ||
            (iy > 0 ? neighbour(i - sy) : outside) || (iy + 1 < ny ? neighbour(i + sy) : outside) ||
            (iz > 0 ? neighbour(i - sz) : outside) || (iz + 1 < nz ? neighbour(i + sz) : outside);
        if (hit) found.push_back(i);
      }
  DrawnVoxels out;
  out.total = static_cast<std::int64_t>(found.size());
  const std::int64_t cap = std::max<std::int64_t>(1, max_drawn);
  out.stride = out.total > cap ? (out.total + cap - 1) / cap : 1;
  for (std::int64_t r = 0; r < out.total; r += out.stride)
    out.keys.push_back(grid.key(found[static_cast<std::size_t>(r)]));
  return out;
}

}  // namespace

DrawnVoxels surfaceVoxels(const VoxelGrid& grid, std::int64_t max_drawn) {
  const int ground = grid.groundLayer();
  DrawnVoxels out = collectVoxels(
      grid, max_drawn, true,
      [&](std::int64_t i, int iz) { return iz != ground && grid.state(i) == VoxelState::Occupied; },
      [&](std::int64_t j) { return grid.state(j) != VoxelState::Occupied; });
  const double sigma_max_sq = grid.options().sigma_max_sq_m2;
  for (const Eigen::Vector3i& k : out.keys)
    out.classes.push_back(
        uncertaintyClass(voxelUncertainty(grid, grid.index(k.x(), k.y(), k.z())), sigma_max_sq));
  return out;
}

DrawnVoxels frontierVoxels(const VoxelGrid& grid, std::int64_t max_drawn) {
  return collectVoxels(
      grid, max_drawn, false,
      [&](std::int64_t i, int) { return grid.state(i) == VoxelState::Unknown; },
      [&](std::int64_t j) { return grid.state(j) == VoxelState::Free; });
}

ReportWritten writeReport(const std::string& dir, const ReportOptions& options) {
  Page p;
  p.kind = kindOf(dir);
  p.folder = options.shown_dir.empty() ? dir : options.shown_dir;
  p.data["format"] = "vantage-report";
  p.data["version"] = kDataVersion;
  p.data["summary"] = ordered_json::array();
  p.data["notes"] = ordered_json::array();
  for (const char* absent :
       {"box", "geofence", "home_m", "vehicle_m", "voxels", "frontier", "hull"})
    p.data[absent] = nullptr;
  p.data["paths"] = ordered_json::array();
  p.data["waypoints"] = ordered_json::array();
  p.data["decisions"] = ordered_json::array();
  p.data["plots"] = ordered_json::array();
  p.data["tables"] = ordered_json::array();
  if (p.kind == "simulate") buildSimulate(p, dir, options);
  if (p.kind == "plan") buildPlan(p, dir, options);
  if (p.kind == "live") buildLive(p, dir, options);
  if (p.kind == "compare") buildCompare(p, dir, options);
  static const std::map<std::string, std::string> kTitles = {
      {"simulate", "simulated exploration"},
      {"plan", "planned mission"},
      {"live", "in flight (live)"},
      {"compare", "comparison of gain models"}};
  p.title = "Vantage: " + kTitles.at(p.kind) + ", " + p.folder;

  // The page's own files (share/report/, ours) and three.js (Debian's libjs-three, MIT).
  const std::string share = join(shareDir(), "report");
  const std::string template_path = join(share, "report.html");
  const std::string page_template = readFile(template_path);
  const std::string css = readFile(join(share, "report.css"));
  const std::string app = readFile(join(share, "report.js"));
  const std::string three_root = threeDir(options);
  const std::string three_path = join(three_root, "build/three.min.js");
  const std::string orbit_path = join(three_root, "examples/js/controls/OrbitControls.js");
  std::string three;
  ordered_json three_info;
  if (isFile(three_path) && isFile(orbit_path)) {
    three = readFile(three_path) + "\n" + readFile(orbit_path);
    const std::size_t r = three.find("REVISION=\"");
    three_info = {
        {"available", true},
        {"revision",
         r == std::string::npos ? "" : three.substr(r + 10, three.find('"', r + 10) - r - 10)},
        {"message", ""}};
  } else {
    const std::string missing = isFile(three_path) ? orbit_path : three_path;
    p.written.warning =
        "report.html has no 3-D view: " + missing +
        " is missing (Debian's libjs-three: apt-get install libjs-three, or make deps; then "
        "vantage report " +
        p.folder + ")";
    three_info = {{"available", false}, {"revision", ""}, {"message", p.written.warning}};
  }
  const std::int64_t generated_ms = nowMs();
  p.data["kind"] = p.kind;
  p.data["title"] = p.title;
  p.data["folder"] = p.folder;
  p.data["generated_ms"] = generated_ms;
  p.data["generated_utc"] = utcText(generated_ms);
  p.data["live"] = p.live;
  p.data["refresh_s"] = options.refresh_s;
  p.data["three"] = three_info;
  ordered_json classes = ordered_json::array();
  for (int c = 0; c < kUncertaintyClasses; ++c)
    classes.push_back({{"label", uncertaintyClassLabel(c)}, {"colour", uncertaintyClassColour(c)}});
  p.data["classes"] = classes;
  p.data["good_classes"] = kGoodClasses;

  const std::string data_text =
      jsonScriptSafe(p.data.dump(-1, ' ', false, json::error_handler_t::replace));
  const std::string html = fillTemplate(template_path, page_template,
                                        {{"@VANTAGE_TITLE@", xmlEscape(p.title)},
                                         {"/*@VANTAGE_CSS@*/", css},
                                         {"@VANTAGE_DATA@", data_text},
                                         {"/*@VANTAGE_THREE@*/", scriptSafe(three)},
                                         {"/*@VANTAGE_APP@*/", scriptSafe(app)}});
  p.written.kind = p.kind;
  p.written.html_path = join(dir, "report.html");
  p.written.html_bytes = static_cast<std::int64_t>(html.size());
  if (p.live)
    writeFilesAtomic({{join(dir, "report_data.js"), "vantageReportUpdate(" + data_text + ");\n"},
                      {p.written.html_path, html}});
  else
    writeFileAtomic(p.written.html_path, html);
  listInOutputSet(dir, "report.html");
  return p.written;
}

void appendLiveFrames(const std::string& dir, const std::vector<Eigen::Vector3d>& origins_m,
                      const mission::Config& config) {
  makeDirectories(dir);
  const std::string path = join(dir, "frames.csv");
  std::string text = isFile(path) ? readFile(path) : std::string(kFramesCsvHeader) + "\n";
  if (text.rfind(std::string(kFramesCsvHeader) + "\n", 0) != 0)
    throw InputError(path + ":1: header must be " + inQuotes(kFramesCsvHeader) +
                     " (a live folder's frames)");
  if (!text.empty() && text.back() != '\n') text += '\n';
  std::int64_t n = std::count(text.begin(), text.end(), '\n') - 1;
  char line[160];
  for (const Eigen::Vector3d& o : origins_m) {
    std::snprintf(line, sizeof line, "%lld,%.4f,%.4f,%.4f\n", static_cast<long long>(++n), o.x(),
                  o.y(), o.z());
    text += line;
  }
  writeFileAtomic(path, text);
  writeConfig(config, join(dir, "run.yaml"));
}

void writeLiveDecision(const std::string& dir, const LiveDecision& decision,
                       const mission::Config& config) {
  makeDirectories(dir);
  json reply;
  try {
    reply = json::parse(decision.reply_json);
  } catch (const json::exception& e) {
    throw InputError(std::string("live report: the decision's reply is not valid JSON: ") +
                     e.what());
  }
  json d;
  d["state"] = {
      {"position_m", {decision.vehicle_m.x(), decision.vehicle_m.y(), decision.vehicle_m.z()}},
      {"elapsed_s", decision.elapsed_s}};
  d["reply"] = reply;
  d["remaining_note"] = decision.remaining_note;
  std::vector<std::pair<std::string, std::string>> files = {
      {join(dir, "decision.json"), d.dump(2, ' ', false, json::error_handler_t::replace) + "\n"},
      {join(dir, "candidates.csv"), candidatesCsv({{1, decision.candidates}})}};
  if (decision.has_remaining) {
    files.emplace_back(join(dir, "plan.json"), planJsonText(decision.remaining));
    files.emplace_back(join(dir, "timeline.csv"), timelineCsv(decision.remaining));
  }
  writeFilesAtomic(files);
  if (!decision.has_remaining)
    for (const char* stale : {"plan.json", "timeline.csv"}) std::remove(join(dir, stale).c_str());
  writeConfig(config, join(dir, "run.yaml"));
  ensureFramesCsv(dir);
}

}  // namespace vantage::io
