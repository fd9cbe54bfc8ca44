#pragma once
// Sensor data entering the map: a depth image with intrinsics and pose, or a point cloud with its
// sensor origin. World frame ENU metres; camera frame optical (see camera.h).

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vantage {

// depth_m[row * width + col] is the z-depth along the optical axis in metres; 0 means no return.
struct DepthFrame {
  int width = 0;
  int height = 0;
  double fx_px = 0, fy_px = 0, cx_px = 0, cy_px = 0;  // pixel centres at (col + 0.5, row + 0.5)
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
  double max_range_m = 20.0;  // returns beyond this are clipped to free space up to it
  std::vector<float> depth_m;
};

// Points in the world frame, measured from `origin_m`.
struct PointCloudFrame {
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3f> points_m;
  double max_range_m = 20.0;
};

}  // namespace vantage
