#pragma once
// Camera model and pose convention (MODEL.md section 1).
//
// World frame: ENU metres, z up. Camera frame: optical (z forward, x right, y down), pinhole,
// square image. A Pose is a position plus yaw (rad, about world z, 0 = looking east, counter-
// clockwise positive) and pitch (rad, below the horizontal positive; the mount gives 45 deg).
// Roll is always 0. Pixel (col, row) has its centre at (col + 0.5, row + 0.5); the principal
// point is (W/2, H/2).

#include <cmath>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/check.h"

namespace vantage {

constexpr double kPi = 3.14159265358979323846;
inline double degToRad(double deg) { return deg * kPi / 180.0; }
inline double radToDeg(double rad) { return rad * 180.0 / kPi; }

struct CameraOptions {
  double fov_deg = 86.0;            // both axes (paper 4.1)
  int model_image_size_px = 2040;   // W = H of the uncertainty model: f = (W/2)/tan(FOV/2)
  int render_image_size_px = 256;   // resolution of the simulated depth frames
  double mount_pitch_deg = 45.0;    // below horizontal (paper 4.1)
  double max_range_m = 20.0;        // sensor range (paper 4.1)
  double frame_rate_hz = 20.0;      // (paper 4.1)
  bool record_legs = false;         // the camera records along the legs (photogrammetry poses)
  double sigma_img_px = 1.0;        // image-point std (paper 3.3)
  bool depth_noise = false;         // stereo-like noise on simulated depth
  double depth_noise_coeff_per_m = 0.001;  // noise std = coeff * range^2 (m)

  // Focal length in pixels of the uncertainty model (1093.8 px by default).
  double modelFocalPx() const {
    return 0.5 * model_image_size_px / std::tan(0.5 * degToRad(fov_deg));
  }
  double focalPx(int image_size_px) const {
    return 0.5 * image_size_px / std::tan(0.5 * degToRad(fov_deg));
  }

  void validate() const {
    requireOpenRange("camera.fov_deg", fov_deg, 0.0, 180.0);
    requireRange("camera.model_image_size_px", model_image_size_px, 1, 100000);
    requireRange("camera.render_image_size_px", render_image_size_px, 1, 8192);
    requireRange("camera.mount_pitch_deg", mount_pitch_deg, -90.0, 90.0);
    requirePositive("camera.max_range_m", max_range_m);
    requireAtMost("camera.max_range_m", max_range_m, 1000.0, "m (1 km)");
    requirePositive("camera.frame_rate_hz", frame_rate_hz);
    requireAtMost("camera.frame_rate_hz", frame_rate_hz, 1000.0, "Hz");
    requirePositive("camera.sigma_img_px", sigma_img_px);
    requireAtMost("camera.sigma_img_px", sigma_img_px, 1000.0, "px");
    requireNonNegative("camera.depth_noise_coeff_per_m", depth_noise_coeff_per_m);
    requireAtMost("camera.depth_noise_coeff_per_m", depth_noise_coeff_per_m, 1.0, "per m");
  }

  template <class V>
  void fields(V& v) {
    v("fov_deg", fov_deg, "field of view, both axes (paper 4.1)");
    v("model_image_size_px", model_image_size_px,
      "image size of the uncertainty model; f = (W/2)/tan(FOV/2)");
    v("render_image_size_px", render_image_size_px, "resolution of simulated depth frames");
    v("mount_pitch_deg", mount_pitch_deg, "camera mount pitch below horizontal");
    v("max_range_m", max_range_m, "sensor range");
    v("frame_rate_hz", frame_rate_hz, "frame rate");
    v("record_legs", record_legs,
      "the camera records along the legs at frame_rate_hz (photogrammetry poses for every frame); "
      "false: photos at the views only");
    v("sigma_img_px", sigma_img_px, "image-point standard deviation (paper 3.3)");
    v("depth_noise", depth_noise, "add stereo-like noise to simulated depth");
    v("depth_noise_coeff_per_m", depth_noise_coeff_per_m, "noise std = coeff * range^2");
  }
};

struct Pose {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
  double pitch_rad = 0.0;  // below horizontal positive
};

// Rotation taking camera-frame vectors to the world frame (columns: camera x, y, z in world).
inline Eigen::Matrix3d rotationWorldCamera(double yaw_rad, double pitch_rad) {
  const double cy = std::cos(yaw_rad), sy = std::sin(yaw_rad);
  const double cp = std::cos(pitch_rad), sp = std::sin(pitch_rad);
  const Eigen::Vector3d z(cp * cy, cp * sy, -sp);  // forward
  const Eigen::Vector3d x(sy, -cy, 0.0);           // right
  const Eigen::Vector3d y = z.cross(x);            // down
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = z;
  return r;
}

inline Eigen::Isometry3d worldFromCamera(const Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = rotationWorldCamera(pose.yaw_rad, pose.pitch_rad);
  t.translation() = pose.position_m;
  return t;
}

// Yaw that looks from `position` towards the vertical axis through `axis_xy` (paper 3.2).
inline double yawTowardsAxis(const Eigen::Vector3d& position, const Eigen::Vector2d& axis_xy) {
  const Eigen::Vector2d d = axis_xy - position.head<2>();
  if (d.norm() < 1e-9) return 0.0;
  return std::atan2(d.y(), d.x());
}

}  // namespace vantage
