#pragma once
// Camera poses for photogrammetry (docs/formats.md, "Camera poses for photogrammetry"): the shots
// Vantage planned, a photo at every camera-trigger view and, when the plan records along the legs
// (leg_frame_rate_hz > 0), a frame at every multiple of 1/rate of mission time from the first
// waypoint to the landing, named in capture order, written as
//   OpenDroneMap geo.txt:  EPSG:4326, "name lon lat alt_amsl yaw pitch roll" (ODM >= 2.8.7),
//   COLMAP images.txt:     world-to-camera quaternion and translation in the local ENU frame at
//                          home, plus "name x y z" for model_aligner --ref_is_gps 0,
//   Metashape / RealityCapture CSV: label,latitude,longitude,altitude,yaw,pitch,roll.
// Drone angles (ODM, Metashape): yaw = compass heading of the view (deg clockwise from north),
// pitch 0 = nadir, 90 = horizontal, roll 0. Altitudes are AMSL like the home altitude.

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "mission/mission_plan.h"

namespace vantage::io {

// Image names "<prefix><number><suffix>", numbers from `first_number` in capture order, zero-padded
// to `min_digits` (wider for every name when the last number needs more, so names sort in order).
struct PhotoOptions {
  std::string image_prefix = "IMG_";
  std::string image_suffix = ".JPG";
  int first_number = 1;
  int min_digits = 4;

  // ConfigError "photo.image_prefix = \"a b\": ..." (no whitespace, commas, quotes or control
  // characters: the names go into space- and comma-separated files), first_number in
  // [0, 10^9), min_digits in [1, 9].
  void validate() const;
  std::string imageName(long long number, int digits) const;
};

enum class ShotKind { View, Leg };

struct CameraShot {
  std::string image_name;
  ShotKind kind = ShotKind::View;
  double time_s = 0.0;                              // mission time of the shot
  Eigen::Vector3d enu_m = Eigen::Vector3d::Zero();  // ENU metres relative to home
  double yaw_rad = 0.0;                             // ENU yaw (0 = east, counter-clockwise)
  double pitch_rad = 0.0;                           // below horizontal positive
  std::size_t waypoint = 0;  // View: its waypoint; Leg: the waypoint the leg (or hover) ends at
};

// Every shot in capture order (time, a view's photo before a leg frame of the same instant).
// Views: waypoints of kind View with trigger_camera, at their pose, at the arrival time (previous
// ETA + leg / cruise speed: a view's ETA includes its hover). Leg frames: at t = k / rate in
// [first ETA, last ETA), linear in time along each straight leg at cruise speed, still while
// hovering, yaw towards camera_axis_xy_m, pitch linear between the waypoints' gimbal pitches.
// Without leg frames the photos are in waypoint order and the ETAs only time them. InputError
// (naming the waypoint or field) for a non-finite waypoint, a leg_frame_rate_hz < 0 or not
// finite, and, with leg frames, non-finite or decreasing ETAs, no camera axis, a cruise speed
// <= 0, or more than 10^6 shots.
std::vector<CameraShot> cameraShots(const mission::MissionPlan& plan,
                                    const PhotoOptions& options = {});

// The drone convention of ODM, Metashape, Pix4D: yaw = compass heading of the optical axis in
// [0, 360), pitch = 90 - pitch below the horizon (0 = nadir, 90 = horizontal), roll = 0; degrees.
Eigen::Vector3d droneYawPitchRollDeg(double yaw_rad, double pitch_rad);
// COLMAP's cam_from_world: x_cam = q * x_world + t (Hamilton, qw >= 0), camera x right, y down,
// z forward, world = local ENU; `enu_m` is the camera centre (= -R^T t).
Eigen::Quaterniond colmapRotation(double yaw_rad, double pitch_rad);
Eigen::Vector3d colmapTranslation(const Eigen::Vector3d& enu_m, double yaw_rad, double pitch_rad);

std::string odmGeoText(const mission::MissionPlan& plan, const PhotoOptions& options = {});
std::string colmapImagesText(const mission::MissionPlan& plan, const PhotoOptions& options = {});
std::string colmapPositionsText(const mission::MissionPlan& plan, const PhotoOptions& options = {});
std::string photoReferenceCsv(const mission::MissionPlan& plan, const PhotoOptions& options = {});

// The four texts from one list of shots, keyed by their file names in exportAll: geo.txt,
// colmap_images.txt, colmap_positions.txt, camera_poses.csv.
std::vector<std::pair<std::string, std::string>> photogrammetryFiles(
    const mission::MissionPlan& plan, const PhotoOptions& options = {});

}  // namespace vantage::io
