#include "cli/replan_support.h"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "cli/sim_setup.h"
#include "core/camera.h"
#include "core/check.h"
#include "core/error.h"
#include "core/flight_area.h"
#include "io/atomic_file.h"
#include "io/config_io.h"
#include "io/export_all.h"
#include "io/flight_area_io.h"
#include "io/frame_io.h"
#include "io/geodetic.h"
#include "io/map_io.h"
#include "io/output_folder.h"
#include "io/pcd_io.h"
#include "io/plan_io.h"
#include "mission/routing.h"
#include "mission/site.h"
#include "mission/survey.h"

namespace vantage::cli {

namespace {

bool fileExists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}


std::string vec3Text(const Eigen::Vector3d& v) { return formatValue(v); }

}  // namespace

void checkMission(const MissionSetup& s) { mission::checkSite(s.config.mission, s.polygon_m); }

MissionSetup loadMission(const std::string& path, const std::optional<Box>& prior_box,
                         const std::string& geo_use, bool survey) {
  return loadMission(path, PriorBox([&](mission::Config&, bool&) { return prior_box; }), geo_use, survey);
}

MissionSetup loadMission(const std::string& path, const PriorBox& prior,
                         const std::string& geo_use, bool survey) {
  MissionSetup s;
  std::string text;
  const std::string name = path == "-" ? "<stdin>" : path;
  bool start_given = false;
  if (path.empty() && !geo_use.empty()) io::requireHome({}, "", "", geo_use);  // no file: no home
  if (!path.empty()) {
    text = io::readFile(path);
    const auto keys = io::overlayConfig(s.config, text, name);
    // Geo-referenced output, or a flight area in lat/lon, with the example home would be wrong
    // silently: the file must give its home (before a prior is read or placed with it).
    if (!geo_use.empty()) io::requireHome(keys, text, name, geo_use);
    const mission::AreaOptions& area_set = s.config.area;
    if (!area_set.polygon_file.empty() || !area_set.polygon_latlon.empty())
      io::requireHome(keys, text, name,
                      std::string("with a flight area (area.") +
                          (area_set.polygon_file.empty() ? "polygon_latlon" : "polygon_file") + ")");
    s.box_given = keys.count("mission.box_min_m") + keys.count("mission.box_max_m") > 0;
    start_given = keys.count("mission.start_m") > 0;
    // A relative flight area file is beside the mission file, wherever vantage runs from (made
    // absolute, so that run.yaml still finds it).
    std::filesystem::path area(s.config.area.polygon_file);
    if (path != "-" && !area.empty() && area.is_relative())
      s.config.area.polygon_file =
          std::filesystem::absolute(std::filesystem::path(path).parent_path() / area).lexically_normal().string();
  }
  const std::optional<Box> prior_box = prior ? prior(s.config, start_given) : std::nullopt;
  // The structure's box: the file's, else the prior's, else the flight area's rule.
  if (!s.box_given && prior_box) {
    s.config.mission.box = *prior_box;
    s.box_given = true;
    if (!start_given) s.config.mission.start_m = defaultStart(*prior_box, s.config.hull.offset_m);
  }
  // Errors of the mission file's own values name its line (an inline polygon is one of them).
  const auto located = [&](const ConfigError& e) {
    return io::locateConfigError(e, path.empty() ? "" : name, text);
  };
  const mission::AreaOptions& a = s.config.area;
  try {
    if (!a.polygon_file.empty() || !a.polygon_latlon.empty()) {
      const bool inline_polygon = a.polygon_file.empty();
      const std::string origin = inline_polygon ? std::string("area.polygon_latlon") : a.polygon_file;
      std::vector<Eigen::Vector2d> local;
      try {
        const std::vector<io::LatLon> ll =
            inline_polygon ? io::parseLatLonList(a.polygon_latlon, origin) : io::readPolygonFile(a.polygon_file);
        local = io::polygonToLocal(ll, io::GeodeticFrame(s.config.home), origin);  // validates
      } catch (const InputError& e) {
        if (!inline_polygon) throw;  // a flight area file: an input error naming it (exit 3)
        throw ConfigError("area.polygon_latlon", e.what());  // a value of the mission file
      }
      const Eigen::Vector2d home_xy = s.config.mission.start_m.head<2>();
      for (auto& p : local) p += home_xy;
      s.polygon_m = std::move(local);
      if (!s.box_given) {
        s.config.mission.box =
            mission::structureBoxFromArea(s.polygon_m, s.config.mission.start_m, a, mission::areaInsetM(s.config),
                                          s.config.map.voxel_size_m, origin);
        s.box_given = true;
      }
    }
    io::validateConfig(s.config, path.empty() ? "" : name, text);
    checkMission(s);
    if (survey) mission::checkStartOutsideBox(s.config.mission);
  } catch (const ConfigError& e) {
    throw located(e);
  }
  return s;
}

bool mapExists(const std::string& map_path) {
  return io::mapFileExists(map_path) || fileExists(io::previousMapStem(map_path) + ".vmap");
}

VoxelGrid openMap(const std::string& map_path, const MissionSetup& setup, bool have_mission,
                  bool& created) {
  created = false;
  if (mapExists(map_path)) return io::loadMap(map_path);
  if (!have_mission)
    throw ConfigError("--mission",
                      "--map " + map_path +
                          ": no such map (no .ot or .vmap); give --mission to create a "
                          "new empty map over the mission box");
  created = true;
  return VoxelGrid(setup.config.mission.box, setup.config.map);
}

FrameInput readDepthInput(const std::string& json_path, const std::string& png_path) {
  FrameInput f;
  f.file = png_path.empty() ? json_path : png_path;
  f.depth = io::readDepthFrame(json_path);
  if (!png_path.empty()) {
    DepthFrame image;
    io::readDepthPng(png_path, image);
    if (image.width != f.depth.width || image.height != f.depth.height)
      throw InputError(png_path + ": depth image is " + std::to_string(image.width) + "x" +
                       std::to_string(image.height) + " but its metadata " + json_path + " says " +
                       std::to_string(f.depth.width) + "x" + std::to_string(f.depth.height));
    f.depth.depth_m = std::move(image.depth_m);
  }
  return f;
}

Eigen::Vector3d FrameInput::origin_m() const {
  return is_cloud ? cloud.origin_m : depth.T_world_camera.translation();
}
double FrameInput::max_range_m() const { return is_cloud ? cloud.max_range_m : depth.max_range_m; }

FrameInput readFrameInput(const std::string& path) {
  FrameInput f;
  f.file = path;
  if (io::hasSuffix(path, ".ply")) {
    f.is_cloud = true;
    f.cloud = io::readPointCloudPly(path);
  } else if (io::hasSuffix(path, ".pcd")) {
    f.is_cloud = true;
    f.cloud = io::readPointCloudPcd(path);
  } else if (io::hasSuffix(path, ".json")) {
    f = readDepthInput(path, "");
  } else if (io::hasSuffix(path, ".png")) {
    const std::string json = path.substr(0, path.size() - 4) + ".json";
    if (!fileExists(json))
      throw InputError(path + ": no metadata " + json +
                       " beside the depth image (intrinsics and pose)");
    f = readDepthInput(json, path);
  } else {
    throw InputError(path +
                     ": unknown frame type: give a depth image (.png with its .json, or the "
                     ".json) or a point cloud (.ply or .pcd)");
  }
  return f;
}

void checkFrameNearBox(const FrameInput& frame, const Box& box) {
  const Eigen::Vector3d o = frame.origin_m();
  const Eigen::Vector3d nearest = o.cwiseMax(box.min_m).cwiseMin(box.max_m);
  const double d = (o - nearest).norm();
  if (d > frame.max_range_m())
    throw InputError(frame.file + ": the sensor origin " + vec3Text(o) + " is " + formatValue(d) +
                     " m from the box, beyond the max range " + formatValue(frame.max_range_m()) +
                     " m: a frame from far outside the box (wrong pose or wrong map?)");
}

mission::Config configForMap(const MissionSetup& setup, const VoxelGrid& map) {
  mission::Config c = setup.config;
  c.mission.box = map.box();
  c.map = map.options();
  return c;
}

namespace {

nlohmann::json vecJson(const Eigen::Vector3d& v) {
  return nlohmann::json::array({v.x(), v.y(), v.z()});
}

nlohmann::json candidateJson(const mission::RankedCandidate& c) {
  nlohmann::json j;
  j["pose"] = {{"position_m", vecJson(c.pose.position_m)},
               {"yaw_deg", radToDeg(c.pose.yaw_rad)},
               {"pitch_deg", radToDeg(c.pose.pitch_rad)}};
  j["is_home"] = c.is_home;
  nlohmann::json path = nlohmann::json::array();
  for (const auto& p : c.path_m) path.push_back(vecJson(p));
  j["path_m"] = path;
  j["path_length_m"] = c.path_length_m;
  j["gain"] = c.gain;
  j["cost"] = {{"distance", c.cost.distance},
               {"turn", c.cost.turn},
               {"obstacle_below", c.cost.obstacle_below},
               {"start_distance", c.cost.start_distance},
               {"altitude", c.cost.altitude},
               {"total", c.cost.total}};
  j["utility"] = c.utility;
  j["gain_exact"] = c.gain_exact;  // false: gain.evaluation's screen estimate (not choosable)
  j["below_gain_floor"] = c.below_gain_floor;  // true: under gain.min_gain_share (not choosable)
  j["return_time_s"] = c.return_time_s;
  return j;
}

}  // namespace

nlohmann::json decideJson(const mission::Config& config,
                          const std::vector<Eigen::Vector2d>& polygon_m, const VoxelGrid& map,
                          const mission::VehicleState& state, int count,
                          std::vector<mission::RankedCandidate>* chosen, int threads,
                          std::vector<mission::CandidateSummary>* valid) {
  mission::Explorer explorer(config, map, threads);
  explorer.setGeofence(polygon_m);
  const mission::Decision d = explorer.decideNext(state);
  FlightArea area;
  area.polygon_m = polygon_m;
  nlohmann::json views = nlohmann::json::array();
  std::vector<mission::RankedCandidate> picked;
  for (const auto& c : d.ranked) {
    if (static_cast<int>(picked.size()) >= count) break;
    if (!area.containsXY(c.pose.position_m.head<2>())) continue;
    bool path_inside = true;
    for (const auto& p : c.path_m) path_inside = path_inside && area.containsXY(p.head<2>());
    if (!path_inside) continue;
    picked.push_back(c);
    views.push_back(candidateJson(c));
  }
  nlohmann::json j;
  j["status"] = mission::decisionStatusName(d.status);
  j["reason"] = d.message;
  if (d.status == mission::DecisionStatus::Ok && views.empty()) {  // all outside the flight area
    j["status"] = mission::decisionStatusName(mission::DecisionStatus::NoView);
    j["reason"] = "none of the " + std::to_string(d.ranked.size()) +
                  " valid candidates lies inside the flight area polygon with its whole path";
  }
  j["views"] = views;
  j["candidates_sampled"] = d.sampled;
  j["candidates_valid"] = static_cast<int>(d.ranked.size());
  j["t_critical_s"] = d.t_critical_s;
  if (d.status == mission::DecisionStatus::Ok) j["return_time_s"] = d.return_time_s;
  nlohmann::json back = nlohmann::json::array();
  for (const auto& p : d.return_path_m) back.push_back(vecJson(p));
  j["return_path_m"] = back;
  j["time_cost_active"] = d.time_cost_active;
  j["decision_wall_s"] = d.wall_s;
  if (chosen) *chosen = std::move(picked);
  if (valid) {
    std::vector<mission::RankedCandidate> inside;
    for (const auto& c : d.ranked)
      if (area.containsXY(c.pose.position_m.head<2>())) inside.push_back(c);
    *valid = io::candidateSummaries(inside);
  }
  return j;
}

std::vector<Eigen::Vector2d> geofenceFor(const mission::Config& config,
                                         const std::vector<Eigen::Vector2d>& polygon_m) {
  if (polygon_m.size() >= 3) return polygon_m;
  const Box b = mission::planningBounds(config);
  return {
      b.min_m.head<2>(), {b.max_m.x(), b.min_m.y()}, b.max_m.head<2>(), {b.min_m.x(), b.max_m.y()}};
}

io::ReportWritten writePlanOutputs(const mission::MissionPlan& plan, const mission::Config& config,
                                   const std::string& dir, io::Firmware firmware,
                                   const PlanReport& report) {
  io::OutputFolder out(dir);  // the whole set, or the previous one
  io::exportAll(plan, out.path(), firmware);
  io::savePlan(plan, out.path());
  io::writeConfig(config, out.path() + "/run.yaml");
  if (!report.candidates.empty())
    io::writeFileAtomic(out.path() + "/candidates.csv", io::candidatesCsv(report.candidates));
  io::ReportOptions page;
  page.map = report.map;
  page.map_name = report.map_name;
  page.shown_dir = dir;
  io::ReportWritten written = io::writeReport(out.path(), page);
  written.html_path = dir + "/report.html";
  out.commit();
  return written;
}

io::LiveDecision liveDecision(const mission::Config& config,
                              const std::vector<Eigen::Vector2d>& polygon_m, const VoxelGrid& map,
                              const mission::VehicleState& state, const nlohmann::json& reply,
                              const std::vector<mission::RankedCandidate>& chosen,
                              std::vector<mission::CandidateSummary> valid) {
  io::LiveDecision live;
  live.reply_json = reply.dump();
  live.vehicle_m = state.position_m;
  live.elapsed_s = state.elapsed_s;
  live.candidates = std::move(valid);
  if (reply["status"] == "ok" || reply["status"] == "explored") {
    try {
      live.remaining = mission::remainingPlan(config, polygon_m, map, state, chosen);
      live.has_remaining = true;
    } catch (const PlanningError& e) {
      live.remaining_note = std::string("none: ") + e.what();
    }
  }
  return live;
}

io::ReportWritten writeLiveReport(const std::string& dir, const VoxelGrid& map,
                                  const std::string& map_name, const mission::Config& config,
                                  const std::vector<Eigen::Vector3d>& new_frames,
                                  const io::LiveDecision* decision) {
  io::appendLiveFrames(dir, new_frames, config);
  if (decision) io::writeLiveDecision(dir, *decision, config);
  io::ReportOptions page;
  page.map = &map;
  page.map_name = map_name;
  return io::writeReport(dir, page);
}

void warnReport(const io::ReportWritten& report) {
  if (!report.warning.empty()) std::cerr << "vantage: warning: " << report.warning << "\n";
}

}  // namespace vantage::cli
