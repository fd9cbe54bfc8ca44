#include "io/plan_io.h"

#include <filesystem>
#include <utility>

#include <nlohmann/json.hpp>

#include "core/check.h"
#include "core/error.h"
#include "io/atomic_file.h"
#include "io/export_common.h"

namespace vantage::io {
namespace {

using nlohmann::json;

constexpr const char* kFormat = "vantage-plan";
constexpr int kVersion = 1;

json vec3(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

class Reader {
 public:
  explicit Reader(std::string origin) : origin_(std::move(origin)) {}

  const json& member(const json& obj, const std::string& key, const std::string& where) const {
    if (!obj.is_object()) fail(where, "is not a JSON object");
    const auto it = obj.find(key);
    if (it == obj.end()) fail(where.empty() ? key : where + "." + key, "is missing");
    return *it;
  }
  double number(const json& obj, const std::string& key, const std::string& where) const {
    const json& v = member(obj, key, where);
    if (!v.is_number()) fail(path(where, key), "must be a number");
    return v.get<double>();
  }
  bool boolean(const json& obj, const std::string& key, const std::string& where) const {
    const json& v = member(obj, key, where);
    if (!v.is_boolean()) fail(path(where, key), "must be true or false");
    return v.get<bool>();
  }
  std::string string(const json& obj, const std::string& key, const std::string& where) const {
    const json& v = member(obj, key, where);
    if (!v.is_string()) fail(path(where, key), "must be a string");
    return v.get<std::string>();
  }
  Eigen::VectorXd numbers(const json& v, int n, const std::string& where) const {
    if (!v.is_array() || static_cast<int>(v.size()) != n)
      fail(where, "must be an array of " + std::to_string(n) + " numbers");
    Eigen::VectorXd out(n);
    for (int k = 0; k < n; ++k) {
      if (!v[k].is_number()) fail(where, "must be an array of " + std::to_string(n) + " numbers");
      out[k] = v[k].get<double>();
    }
    return out;
  }
  Eigen::Vector3d vector3(const json& obj, const std::string& key, const std::string& where) const {
    return numbers(member(obj, key, where), 3, path(where, key));
  }
  [[noreturn]] void fail(const std::string& where, const std::string& rule) const {
    throw InputError(origin_ + ": " + where + " " + rule);
  }
  static std::string path(const std::string& where, const std::string& key) {
    return where.empty() ? key : where + "." + key;
  }
  const std::string& origin() const { return origin_; }

 private:
  std::string origin_;
};

}  // namespace

std::string planJsonText(const mission::MissionPlan& plan) {
  json waypoints = json::array();
  for (const mission::Waypoint& w : plan.waypoints)
    waypoints.push_back({{"kind", waypointKindName(w.kind)},
                         {"position_m", vec3(w.position_m)},
                         {"yaw_rad", w.yaw_rad},
                         {"gimbal_pitch_rad", w.gimbal_pitch_rad},
                         {"eta_s", w.eta_s},
                         {"distance_m", w.distance_m},
                         {"time_home_s", w.time_home_s},
                         {"margin_s", w.margin_s},
                         {"after_critical", w.after_critical},
                         {"trigger_camera", w.trigger_camera}});
  json fence = json::array();
  for (const Eigen::Vector2d& p : plan.geofence_m) fence.push_back(json::array({p.x(), p.y()}));
  json root = {{"format", kFormat},
               {"version", kVersion},
               {"home",
                {{"latitude_deg", plan.home.latitude_deg},
                 {"longitude_deg", plan.home.longitude_deg},
                 {"altitude_amsl_m", plan.home.altitude_amsl_m}}},
               {"start_m", vec3(plan.start_m)},
               {"time_limit_s", plan.time_limit_s},
               {"cruise_speed_mps", plan.cruise_speed_mps},
               {"climb_speed_mps", plan.climb_speed_mps},
               {"descent_speed_mps", plan.descent_speed_mps},
               {"t_critical_s", plan.t_critical_s},
               {"geofence_m", fence},
               {"max_altitude_m", plan.max_altitude_m},
               {"return_planned", plan.return_planned},
               {"leg_frame_rate_hz", plan.leg_frame_rate_hz},
               {"waypoints", waypoints}};
  if (plan.camera_axis_xy_m.allFinite())  // unknown (NaN) for plans read from older files
    root["camera_axis_xy_m"] = json::array({plan.camera_axis_xy_m.x(), plan.camera_axis_xy_m.y()});
  return root.dump(2) + "\n";
}

mission::MissionPlan parsePlanJson(const std::string& text, const std::string& origin) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, out_of_range (1e999)
    throw InputError(origin + ": not valid JSON: " + e.what());
  }
  const Reader r(origin);
  if (!root.is_object()) r.fail("the document", "is not a JSON object");
  if (r.string(root, "format", "") != kFormat)
    r.fail("format", "must be \"" + std::string(kFormat) + "\" (not a Vantage plan file)");
  if (r.number(root, "version", "") != kVersion)
    r.fail("version", "must be " + std::to_string(kVersion));
  mission::MissionPlan plan;
  const json& home = r.member(root, "home", "");
  plan.home.latitude_deg = r.number(home, "latitude_deg", "home");
  plan.home.longitude_deg = r.number(home, "longitude_deg", "home");
  plan.home.altitude_amsl_m = r.number(home, "altitude_amsl_m", "home");
  plan.start_m = r.vector3(root, "start_m", "");
  plan.time_limit_s = r.number(root, "time_limit_s", "");
  plan.cruise_speed_mps = r.number(root, "cruise_speed_mps", "");
  // Written since 2026-12-17 (evening); older plans flew every leg at the cruise speed (0: MODEL's clock).
  for (auto [key, value] : {std::pair<const char*, double*>{"climb_speed_mps", &plan.climb_speed_mps},
                            std::pair<const char*, double*>{"descent_speed_mps", &plan.descent_speed_mps}}) {
    if (!root.contains(key)) continue;
    *value = r.number(root, key, "");
    if (!(*value >= 0 && *value <= 100))
      r.fail(key, "must be in [0, 100] m/s, 0 for legs at the cruise speed (got " + formatValue(*value) + ")");
  }
  plan.t_critical_s = r.number(root, "t_critical_s", "");
  plan.max_altitude_m = r.number(root, "max_altitude_m", "");
  // Written since 2026-12-17; older plans always ended with a return.
  plan.return_planned = root.contains("return_planned") ? r.boolean(root, "return_planned", "") : true;
  // Written since 2026-12-17; older plans had photos at the views only and no recorded axis.
  if (root.contains("camera_axis_xy_m"))
    plan.camera_axis_xy_m = r.numbers(root.at("camera_axis_xy_m"), 2, "camera_axis_xy_m");
  if (root.contains("leg_frame_rate_hz")) {
    plan.leg_frame_rate_hz = r.number(root, "leg_frame_rate_hz", "");
    if (!(plan.leg_frame_rate_hz >= 0 && plan.leg_frame_rate_hz <= 1000))
      r.fail("leg_frame_rate_hz",
             "must be in [0, 1000] Hz (got " + formatValue(plan.leg_frame_rate_hz) + ")");
    if (plan.leg_frame_rate_hz > 0 && !plan.camera_axis_xy_m.allFinite())
      r.fail("camera_axis_xy_m", "is missing (needed when leg_frame_rate_hz > 0)");
  }
  const json& fence = r.member(root, "geofence_m", "");
  if (!fence.is_array()) r.fail("geofence_m", "must be an array of [x, y] pairs");
  for (std::size_t i = 0; i < fence.size(); ++i)
    plan.geofence_m.push_back(r.numbers(fence[i], 2, "geofence_m[" + std::to_string(i) + "]"));
  const json& wps = r.member(root, "waypoints", "");
  if (!wps.is_array()) r.fail("waypoints", "must be an array");
  for (std::size_t i = 0; i < wps.size(); ++i) {
    const std::string where = "waypoints[" + std::to_string(i) + "]";
    const json& j = wps[i];
    if (!j.is_object()) r.fail(where, "is not a JSON object");
    mission::Waypoint w;
    w.kind = parseWaypointKind(r.string(j, "kind", where), origin + ": " + where);
    w.position_m = r.vector3(j, "position_m", where);
    w.yaw_rad = r.number(j, "yaw_rad", where);
    w.gimbal_pitch_rad = r.number(j, "gimbal_pitch_rad", where);
    w.eta_s = r.number(j, "eta_s", where);
    w.distance_m = r.number(j, "distance_m", where);
    w.time_home_s = r.number(j, "time_home_s", where);
    w.margin_s = r.number(j, "margin_s", where);
    w.after_critical = r.boolean(j, "after_critical", where);
    w.trigger_camera = r.boolean(j, "trigger_camera", where);
    plan.waypoints.push_back(w);
  }
  try {
    plan.home.validate();
  } catch (const ConfigError& e) {
    throw InputError(origin + ": " + e.what());
  }
  return plan;
}

std::string savePlan(const mission::MissionPlan& plan, const std::string& dir) {
  makeDirectories(dir);
  const std::string path = (std::filesystem::path(dir) / "plan.json").string();
  writeFileAtomic(path, planJsonText(plan));
  return path;
}

mission::MissionPlan loadPlan(const std::string& dir_or_file) {
  std::error_code ec;
  const std::string path = std::filesystem::is_directory(dir_or_file, ec)
                               ? (std::filesystem::path(dir_or_file) / "plan.json").string()
                               : dir_or_file;
  return parsePlanJson(readFile(path), path);
}

}  // namespace vantage::io
