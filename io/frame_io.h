#pragma once
// Frame files: the output of `vantage render` and the input of in-flight replanning, so that
// simulated and real data share one format (docs/frames.md):
//   <stem>depth.png   16-bit greyscale PNG, depth along the optical axis in millimetres, 0 = no return
//   <stem>depth.json  width, height, fx, fy, cx, cy, depth_unit "mm", max_range_m, image, cloud,
//                     pose {position_m, yaw_deg, pitch_deg, T_world_camera (4x4 row-major),
//                     quaternion_wxyz}
//   <stem>cloud.ply   binary little-endian PLY of the returns in world coordinates (float x y z),
//                     header comment "origin x y z" (the camera centre) and "max_range_m r"
// Writers are atomic (temp name + rename); readers throw InputError naming the file and field.

#include <string>
#include <vector>

#include "core/frame.h"

namespace vantage::io {

// The returns of a depth frame as world points (pixel centres back-projected), origin = camera.
PointCloudFrame depthFrameToCloud(const DepthFrame& frame);

// Depth image alone. Depths are rounded to whole millimetres; InputError for a depth above
// 65.535 m, a negative or non-finite depth, or a size that disagrees with depth_m.
void writeDepthPng(const std::string& path, const DepthFrame& frame);
// Reads a 16-bit greyscale PNG into width, height and depth_m (metres); other fields untouched.
void readDepthPng(const std::string& path, DepthFrame& frame);

// The JSON sidecar; `image_file` and `cloud_file` are stored as given (relative to the JSON's
// folder). InputError for a non-finite intrinsic or pose.
void writeDepthJson(const std::string& path, const DepthFrame& frame, const std::string& image_file,
                    const std::string& cloud_file);
// Reads the JSON and the PNG it names. InputError for missing fields, wrong types, non-finite
// numbers (NaN is stored as null), a non-rigid T_world_camera, a position or quaternion that
// disagrees with T_world_camera, depth_unit other than "mm", or a PNG whose size disagrees.
DepthFrame readDepthFrame(const std::string& json_path);

void writePointCloudPly(const std::string& path, const PointCloudFrame& cloud);
// InputError when the "origin" comment is missing or not three finite numbers.
PointCloudFrame readPointCloudPly(const std::string& path);

struct FrameFiles {
  std::string png, json, cloud;
};
// The three file names in `dir` for `stem` ("" gives depth.png, depth.json, cloud.ply).
FrameFiles frameFiles(const std::string& dir, const std::string& stem = "");
// Writes all three files into `dir` (created if needed) and returns their paths.
FrameFiles writeFrameFiles(const std::string& dir, const DepthFrame& frame, const std::string& stem = "");

}  // namespace vantage::io
