#include "io/export_photogrammetry.h"

#include <algorithm>
#include <cmath>

#include "core/camera.h"
#include "core/check.h"
#include "core/error.h"
#include "io/export_common.h"
#include "io/geodetic.h"

namespace vantage::io {
namespace {

constexpr std::size_t kMaxShots = 1000000;

void requireName(const std::string& field, const std::string& value) {
  for (unsigned char c : value)
    if (c <= ' ' || c == 0x7f || c == ',' || c == '"' || c == '\'')
      throw ConfigError(
          field, field + " = \"" + value +
                     "\": must not contain whitespace, commas, quotes or control characters");
}

int digitsOf(long long n) {
  int d = 1;
  while (n >= 10) {
    n /= 10;
    ++d;
  }
  return d;
}

// `timed`: the ETAs place frames in time, so they must be finite and must not decrease.
void checkWaypoints(const mission::MissionPlan& plan, bool timed) {
  const auto& wps = plan.waypoints;
  for (std::size_t i = 0; i < wps.size(); ++i) {
    const mission::Waypoint& w = wps[i];
    if (!w.position_m.allFinite() || !std::isfinite(w.yaw_rad) ||
        !std::isfinite(w.gimbal_pitch_rad) || (timed && !std::isfinite(w.eta_s)))
      throw InputError("mission plan: waypoint " + std::to_string(i) +
                       " has a position, yaw, gimbal pitch or eta_s that is not finite");
    if (timed && i > 0 && w.eta_s < wps[i - 1].eta_s)
      throw InputError("mission plan: waypoint " + std::to_string(i) + " has eta_s = " +
                       formatValue(w.eta_s) + ", before waypoint " + std::to_string(i - 1) + "'s " +
                       formatValue(wps[i - 1].eta_s) + ": ETAs must not decrease");
  }
}

// Seconds of the step into waypoint j (> 0) spent moving: the leg's flight time (the mission
// clock, mission::legTimeS), at most the ETA step; the rest of the step is the hover at waypoint j
// (mission/timeline.h).
double movingS(const mission::MissionPlan& plan, std::size_t j) {
  const mission::Waypoint& a = plan.waypoints[j - 1];
  const mission::Waypoint& b = plan.waypoints[j];
  const double step_s = b.eta_s - a.eta_s;
  if (!(plan.cruise_speed_mps > 0) || !std::isfinite(plan.cruise_speed_mps)) return step_s;
  return std::min(step_s, mission::legTimeS(a.position_m, b.position_m, plan.cruise_speed_mps, plan.climb_speed_mps,
                                            plan.descent_speed_mps));
}

void addLegFrames(const mission::MissionPlan& plan, std::size_t num_views,
                  std::vector<CameraShot>& shots) {
  const auto& wps = plan.waypoints;
  const double rate = plan.leg_frame_rate_hz;
  if (rate == 0 || wps.size() < 2) return;
  if (!plan.camera_axis_xy_m.allFinite())
    throw InputError(
        "mission plan: camera_axis_xy_m is unknown (a plan.json written before 2026-12-17): the "
        "frames along the legs (leg_frame_rate_hz = " +
        formatValue(rate) + ") need the axis the camera faces");
  if (!(plan.cruise_speed_mps > 0) || !std::isfinite(plan.cruise_speed_mps))
    throw InputError("mission plan: cruise_speed_mps = " + formatValue(plan.cruise_speed_mps) +
                     ": must be > 0 for the frames along the legs");
  const double t0 = wps.front().eta_s, t1 = wps.back().eta_s;
  if ((t1 - t0) * rate + static_cast<double>(num_views) > static_cast<double>(kMaxShots))
    throw InputError("mission plan: " + formatValue(t1 - t0) +
                     " s of flight at leg_frame_rate_hz = " + formatValue(rate) + " is more than " +
                     std::to_string(kMaxShots) + " camera poses");
  long long k = static_cast<long long>(std::ceil(t0 * rate));
  while (static_cast<double>(k) / rate < t0) ++k;
  while (static_cast<double>(k - 1) / rate >= t0) --k;
  std::size_t j = 1;
  for (;; ++k) {
    const double t = static_cast<double>(k) / rate;
    if (!(t < t1)) break;
    while (j + 1 < wps.size() && t >= wps[j].eta_s) ++j;  // wps[j-1].eta <= t < wps[j].eta
    const mission::Waypoint& a = wps[j - 1];
    const mission::Waypoint& b = wps[j];
    const double moving_s = movingS(plan, j);
    const double into_s = t - a.eta_s;
    Eigen::Vector3d p = b.position_m;
    double pitch = b.gimbal_pitch_rad;
    if (moving_s > 0 && into_s < moving_s) {
      const double s = into_s / moving_s;
      p = a.position_m + s * (b.position_m - a.position_m);
      pitch = a.gimbal_pitch_rad + s * (b.gimbal_pitch_rad - a.gimbal_pitch_rad);
    }
    CameraShot shot;
    shot.kind = ShotKind::Leg;
    shot.time_s = t;
    shot.enu_m = relativeToHome(plan, p);
    shot.yaw_rad = yawTowardsAxis(p, plan.camera_axis_xy_m);
    shot.pitch_rad = pitch;
    shot.waypoint = j;
    shots.push_back(shot);
  }
}

// A heading printed with 9 decimals, 360 wrapped to 0.
std::string headingText(double heading_deg) {
  std::string s = formatFixed(heading_deg, 9);
  return s == "360.000000000" ? "0.000000000" : s;
}

struct GeoShot {
  const CameraShot* shot;
  GeodeticPoint geo;
  Eigen::Vector3d ypr_deg;
};

std::vector<GeoShot> geoShots(const mission::MissionPlan& plan,
                              const std::vector<CameraShot>& shots) {
  const GeodeticFrame frame = planFrame(plan);
  std::vector<GeoShot> out;
  out.reserve(shots.size());
  for (const CameraShot& s : shots)
    out.push_back({&s, frame.toGeodetic(s.enu_m), droneYawPitchRollDeg(s.yaw_rad, s.pitch_rad)});
  return out;
}

std::string odmText(const std::vector<GeoShot>& shots) {
  std::string out =
      "EPSG:4326\n"
      "# Vantage planned camera poses: image_name longitude latitude altitude_amsl_m yaw_deg "
      "pitch_deg roll_deg "
      "(yaw: compass heading of the optical axis; pitch: 0 = nadir, 90 = horizontal)\n";
  for (const GeoShot& g : shots)
    out += g.shot->image_name + " " + formatFixed(g.geo.longitude_deg, 10) + " " +
           formatFixed(g.geo.latitude_deg, 10) + " " + formatFixed(g.geo.altitude_amsl_m, 4) + " " +
           headingText(g.ypr_deg.x()) + " " + formatFixed(g.ypr_deg.y(), 9) + " " +
           formatFixed(g.ypr_deg.z(), 9) + "\n";
  return out;
}

std::string csvText(const std::vector<GeoShot>& shots) {
  std::string out = "label,latitude,longitude,altitude,yaw,pitch,roll\n";
  for (const GeoShot& g : shots)
    out += g.shot->image_name + "," + formatFixed(g.geo.latitude_deg, 10) + "," +
           formatFixed(g.geo.longitude_deg, 10) + "," + formatFixed(g.geo.altitude_amsl_m, 4) +
           "," + headingText(g.ypr_deg.x()) + "," + formatFixed(g.ypr_deg.y(), 9) + "," +
           formatFixed(g.ypr_deg.z(), 9) + "\n";
  return out;
}

std::string colmapText(const mission::MissionPlan& plan, const std::vector<CameraShot>& shots) {
  const GeodeticPoint home = planFrame(plan).home();
  std::string out =
      "# Vantage planned camera poses (priors, not a reconstruction). World: local ENU metres, x "
      "east,\n"
      "# y north, z up, origin at home (latitude " +
      formatFixed(home.latitude_deg, 10) + ", longitude " + formatFixed(home.longitude_deg, 10) +
      ", altitude AMSL " + formatFixed(home.altitude_amsl_m, 4) +
      " m).\n"
      "# Image list with two lines of data per image:\n"
      "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
      "#   POINTS2D[] as (X, Y, POINT3D_ID)\n"
      "# Number of images: " +
      std::to_string(shots.size()) + "\n";
  for (std::size_t i = 0; i < shots.size(); ++i) {
    const CameraShot& s = shots[i];
    const Eigen::Quaterniond q = colmapRotation(s.yaw_rad, s.pitch_rad);
    const Eigen::Vector3d t = colmapTranslation(s.enu_m, s.yaw_rad, s.pitch_rad);
    out += std::to_string(i + 1) + " " + formatFixed(q.w(), 12) + " " + formatFixed(q.x(), 12) +
           " " + formatFixed(q.y(), 12) + " " + formatFixed(q.z(), 12) + " " +
           formatFixed(t.x(), 6) + " " + formatFixed(t.y(), 6) + " " + formatFixed(t.z(), 6) +
           " 1 " + s.image_name + "\n\n";
  }
  return out;
}

std::string positionsText(const std::vector<CameraShot>& shots) {
  std::string out;
  for (const CameraShot& s : shots)
    out += s.image_name + " " + formatFixed(s.enu_m.x(), 6) + " " + formatFixed(s.enu_m.y(), 6) +
           " " + formatFixed(s.enu_m.z(), 6) + "\n";
  return out;
}

}  // namespace

void PhotoOptions::validate() const {
  requireName("photo.image_prefix", image_prefix);
  requireName("photo.image_suffix", image_suffix);
  if (first_number < 0 || first_number >= 1000000000)
    failOption("photo.first_number", first_number, "must be in [0, 999999999]");
  if (min_digits < 1 || min_digits > 9)
    failOption("photo.min_digits", min_digits, "must be in [1, 9]");
}

std::string PhotoOptions::imageName(long long number, int digits) const {
  std::string n = std::to_string(number);
  if (static_cast<int>(n.size()) < digits)
    n.insert(0, static_cast<std::size_t>(digits) - n.size(), '0');
  return image_prefix + n + image_suffix;
}

std::vector<CameraShot> cameraShots(const mission::MissionPlan& plan, const PhotoOptions& options) {
  options.validate();
  const double rate = plan.leg_frame_rate_hz;
  if (!std::isfinite(rate) || rate < 0)
    throw InputError("mission plan: leg_frame_rate_hz = " + formatValue(rate) +
                     ": must be >= 0 and finite");
  checkWaypoints(plan, rate > 0);
  std::vector<CameraShot> shots;
  const auto& wps = plan.waypoints;
  for (std::size_t j = 0; j < wps.size(); ++j) {
    const mission::Waypoint& w = wps[j];
    if (w.kind != mission::WaypointKind::View || !w.trigger_camera) continue;
    CameraShot shot;
    shot.kind = ShotKind::View;
    shot.time_s = j == 0 ? w.eta_s : wps[j - 1].eta_s + movingS(plan, j);
    shot.enu_m = relativeToHome(plan, w.position_m);
    shot.yaw_rad = w.yaw_rad;
    shot.pitch_rad = w.gimbal_pitch_rad;
    shot.waypoint = j;
    shots.push_back(shot);
  }
  // Without frames the views stay in flight (waypoint) order, whatever their ETAs.
  if (rate > 0) {
    addLegFrames(plan, shots.size(), shots);
    std::stable_sort(shots.begin(), shots.end(), [](const CameraShot& a, const CameraShot& b) {
      if (a.time_s != b.time_s) return a.time_s < b.time_s;
      return a.kind == ShotKind::View && b.kind == ShotKind::Leg;
    });
  }
  if (shots.size() > kMaxShots)
    throw InputError("mission plan: " + std::to_string(shots.size()) + " camera poses, more than " +
                     std::to_string(kMaxShots));
  const long long first = options.first_number;
  const long long last = first + static_cast<long long>(shots.size()) - 1;
  const int digits = std::max(options.min_digits, digitsOf(std::max(first, last)));
  for (std::size_t i = 0; i < shots.size(); ++i)
    shots[i].image_name = options.imageName(first + static_cast<long long>(i), digits);
  return shots;
}

Eigen::Vector3d droneYawPitchRollDeg(double yaw_rad, double pitch_rad) {
  return {compassHeadingDeg(yaw_rad), 90.0 - radToDeg(pitch_rad), 0.0};
}

Eigen::Quaterniond colmapRotation(double yaw_rad, double pitch_rad) {
  Eigen::Quaterniond q(Eigen::Matrix3d(rotationWorldCamera(yaw_rad, pitch_rad).transpose()));
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  return q;
}

Eigen::Vector3d colmapTranslation(const Eigen::Vector3d& enu_m, double yaw_rad, double pitch_rad) {
  return -(rotationWorldCamera(yaw_rad, pitch_rad).transpose() * enu_m);
}

std::string odmGeoText(const mission::MissionPlan& plan, const PhotoOptions& options) {
  const std::vector<CameraShot> shots = cameraShots(plan, options);
  return odmText(geoShots(plan, shots));
}

std::string colmapImagesText(const mission::MissionPlan& plan, const PhotoOptions& options) {
  return colmapText(plan, cameraShots(plan, options));
}

std::string colmapPositionsText(const mission::MissionPlan& plan, const PhotoOptions& options) {
  return positionsText(cameraShots(plan, options));
}

std::string photoReferenceCsv(const mission::MissionPlan& plan, const PhotoOptions& options) {
  const std::vector<CameraShot> shots = cameraShots(plan, options);
  return csvText(geoShots(plan, shots));
}

std::vector<std::pair<std::string, std::string>> photogrammetryFiles(
    const mission::MissionPlan& plan, const PhotoOptions& options) {
  const std::vector<CameraShot> shots = cameraShots(plan, options);
  const std::vector<GeoShot> geo = geoShots(plan, shots);
  return {{"geo.txt", odmText(geo)},
          {"colmap_images.txt", colmapText(plan, shots)},
          {"colmap_positions.txt", positionsText(shots)},
          {"camera_poses.csv", csvText(geo)}};
}

}  // namespace vantage::io
