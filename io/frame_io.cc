#include "io/frame_io.h"

#include <png.h>

#include <cmath>
#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/json_message.h"
#include "io/mesh_io.h"

namespace vantage::io {
namespace {

using nlohmann::json;

constexpr double kMmPerM = 1000.0;

std::string num(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

// ---------------------------------------------------------------- PNG through memory

struct PngWriteBuffer {
  std::string bytes;
};
void pngWrite(png_structp png, png_bytep data, png_size_t n) {
  auto* b = static_cast<PngWriteBuffer*>(png_get_io_ptr(png));
  b->bytes.append(reinterpret_cast<const char*>(data), n);
}
void pngFlush(png_structp) {}

struct PngReadBuffer {
  const std::string* bytes;
  std::size_t pos;
};
void pngRead(png_structp png, png_bytep data, png_size_t n) {
  auto* b = static_cast<PngReadBuffer*>(png_get_io_ptr(png));
  if (b->pos + n > b->bytes->size()) png_error(png, "truncated file");
  std::memcpy(data, b->bytes->data() + b->pos, n);
  b->pos += n;
}

thread_local char g_png_message[256];
void pngErrorFn(png_structp png, png_const_charp msg) {
  std::snprintf(g_png_message, sizeof g_png_message, "%s", msg ? msg : "libpng error");
  png_longjmp(png, 1);
}
void pngWarningFn(png_structp, png_const_charp) {}

// Encodes 16-bit samples (row-major) as a greyscale PNG. Returns false with `error` on failure.
bool encodePng16(const std::vector<std::uint16_t>& mm, int w, int h, std::string& out, std::string& error) {
  PngWriteBuffer buffer;
  std::vector<png_bytep> rows(static_cast<std::size_t>(h));
  std::vector<std::uint8_t> be(mm.size() * 2);
  for (std::size_t i = 0; i < mm.size(); ++i) {  // PNG stores 16-bit samples big-endian
    be[2 * i] = static_cast<std::uint8_t>(mm[i] >> 8);
    be[2 * i + 1] = static_cast<std::uint8_t>(mm[i] & 0xFF);
  }
  for (int r = 0; r < h; ++r) rows[static_cast<std::size_t>(r)] = be.data() + static_cast<std::size_t>(r) * w * 2;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, pngErrorFn, pngWarningFn);
  if (!png) {
    error = "cannot create a PNG writer";
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    error = g_png_message;
    return false;
  }
  png_set_write_fn(png, &buffer, pngWrite, pngFlush);
  png_set_IHDR(png, info, static_cast<png_uint_32>(w), static_cast<png_uint_32>(h), 16, PNG_COLOR_TYPE_GRAY,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, 3);
  png_write_info(png, info);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  out.swap(buffer.bytes);
  return true;
}

// Decodes a 16-bit greyscale PNG. Returns false with `error` on failure.
bool decodePng16(const std::string& bytes, int& w, int& h, std::vector<std::uint16_t>& mm, std::string& error) {
  if (bytes.size() < 8 || png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8) != 0) {
    error = "not a PNG file";
    return false;
  }
  PngReadBuffer buffer{&bytes, 0};
  std::vector<std::uint8_t> raw;
  std::vector<png_bytep> rows;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, pngErrorFn, pngWarningFn);
  if (!png) {
    error = "cannot create a PNG reader";
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    error = std::string("corrupt PNG: ") + g_png_message;
    return false;
  }
  png_set_read_fn(png, &buffer, pngRead);
  png_read_info(png, info);
  const png_uint_32 width = png_get_image_width(png, info), height = png_get_image_height(png, info);
  const int depth = png_get_bit_depth(png, info), color = png_get_color_type(png, info);
  if (depth != 16 || color != PNG_COLOR_TYPE_GRAY || width > 65536 || height > 65536) {
    png_destroy_read_struct(&png, &info, nullptr);
    error = "expected a 16-bit greyscale PNG, got bit depth " + std::to_string(depth) + ", colour type " +
            std::to_string(color);
    return false;
  }
  // Rows of 2 bytes per pixel and a filter byte, deflated: at most 1032 times the file's bytes.
  if (static_cast<std::uint64_t>(height) * (2 * static_cast<std::uint64_t>(width) + 1) >
      1032 * static_cast<std::uint64_t>(bytes.size())) {
    png_destroy_read_struct(&png, &info, nullptr);
    error = "the header declares " + std::to_string(width) + "x" + std::to_string(height) +
            " pixels, more than " + std::to_string(bytes.size()) +
            " bytes can hold (deflate expands at most 1032 times)";
    return false;
  }
  w = static_cast<int>(width);
  h = static_cast<int>(height);
  raw.resize(static_cast<std::size_t>(w) * h * 2);
  rows.resize(static_cast<std::size_t>(h));
  for (int r = 0; r < h; ++r) rows[static_cast<std::size_t>(r)] = raw.data() + static_cast<std::size_t>(r) * w * 2;
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  mm.resize(static_cast<std::size_t>(w) * h);
  for (std::size_t i = 0; i < mm.size(); ++i)
    mm[i] = static_cast<std::uint16_t>((raw[2 * i] << 8) | raw[2 * i + 1]);
  return true;
}

// ---------------------------------------------------------------- JSON fields

class JsonFields {
 public:
  JsonFields(const std::string& path, const json& root) : path_(path), root_(root) {}

  const json& node(const std::string& dotted) const {
    const json* j = &root_;
    std::size_t start = 0;
    while (true) {
      const std::size_t dot = dotted.find('.', start);
      const std::string key = dotted.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
      if (!j->is_object() || !j->contains(key)) fail(dotted, "is missing");
      j = &(*j)[key];
      if (dot == std::string::npos) return *j;
      start = dot + 1;
    }
  }
  double number(const std::string& field) const { return toNumber(field, node(field)); }
  int positiveInt(const std::string& field) const {
    const json& j = node(field);
    if (!j.is_number_integer() || j.get<long long>() < 1 || j.get<long long>() > 65535)
      fail(field, "must be an integer in [1, 65535] (got " + detail::jsonForMessage(j) + ")");
    return j.get<int>();
  }
  std::string text(const std::string& field) const {
    const json& j = node(field);
    if (!j.is_string()) fail(field, "must be a string (got " + detail::jsonForMessage(j) + ")");
    return j.get<std::string>();
  }
  std::vector<double> numbers(const std::string& field, std::size_t n) const {
    const json& j = node(field);
    if (!j.is_array() || j.size() != n) fail(field, "must be an array of " + std::to_string(n) + " numbers");
    std::vector<double> out;
    for (std::size_t i = 0; i < n; ++i) out.push_back(toNumber(field + "[" + std::to_string(i) + "]", j[i]));
    return out;
  }
  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw InputError(path_ + ": field \"" + field + "\" " + what);
  }

 private:
  double toNumber(const std::string& field, const json& j) const {
    if (j.is_null()) fail(field, "is not a finite number (got null; NaN is written as null)");
    if (!j.is_number()) fail(field, "must be a number (got " + detail::jsonForMessage(j) + ")");
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(field, "is not a finite number");
    return v;
  }
  const std::string& path_;
  const json& root_;
};

}  // namespace

PointCloudFrame depthFrameToCloud(const DepthFrame& frame) {
  PointCloudFrame cloud;
  cloud.origin_m = frame.T_world_camera.translation();
  cloud.max_range_m = frame.max_range_m;
  const Eigen::Matrix3d r = frame.T_world_camera.linear();
  const Eigen::Vector3d t = frame.T_world_camera.translation();
  for (int row = 0; row < frame.height; ++row) {
    for (int col = 0; col < frame.width; ++col) {
      const double d = frame.depth_m[static_cast<std::size_t>(row) * frame.width + col];
      if (!(d > 0)) continue;
      const Eigen::Vector3d pc((col + 0.5 - frame.cx_px) / frame.fx_px * d,
                               (row + 0.5 - frame.cy_px) / frame.fy_px * d, d);
      cloud.points_m.push_back((r * pc + t).cast<float>());
    }
  }
  return cloud;
}

void writeDepthPng(const std::string& path, const DepthFrame& frame) {
  if (frame.width < 1 || frame.height < 1 ||
      frame.depth_m.size() != static_cast<std::size_t>(frame.width) * frame.height)
    throw InputError(path + ": depth frame is " + std::to_string(frame.width) + "x" + std::to_string(frame.height) +
                     " but holds " + std::to_string(frame.depth_m.size()) + " depths");
  std::vector<std::uint16_t> mm(frame.depth_m.size());
  for (std::size_t i = 0; i < mm.size(); ++i) {
    const double d = frame.depth_m[i];
    if (!std::isfinite(d) || d < 0)
      throw InputError(path + ": depth at pixel " + std::to_string(i % frame.width) + "," +
                       std::to_string(i / frame.width) + " is " + num(d) + ": must be a finite number >= 0");
    const double v = std::round(d * kMmPerM);
    if (v > 65535)
      throw InputError(path + ": depth at pixel " + std::to_string(i % frame.width) + "," +
                       std::to_string(i / frame.width) + " is " + num(d) +
                       " m: a 16-bit millimetre PNG holds at most 65.535 m");
    mm[i] = static_cast<std::uint16_t>(d > 0 && v < 1 ? 1 : v);  // a return never becomes "no return"
  }
  std::string bytes, error;
  if (!encodePng16(mm, frame.width, frame.height, bytes, error)) throw InputError(path + ": " + error);
  writeFileAtomic(path, bytes);
}

void readDepthPng(const std::string& path, DepthFrame& frame) {
  const std::string bytes = readFile(path);
  int w = 0, h = 0;
  std::vector<std::uint16_t> mm;
  std::string error;
  if (!decodePng16(bytes, w, h, mm, error)) throw InputError(path + ": " + error);
  frame.width = w;
  frame.height = h;
  frame.depth_m.resize(mm.size());
  for (std::size_t i = 0; i < mm.size(); ++i) frame.depth_m[i] = static_cast<float>(mm[i] / kMmPerM);
}

namespace {
void requireFiniteFrame(const std::string& path, const DepthFrame& frame) {
  if (!frame.T_world_camera.matrix().allFinite() || !std::isfinite(frame.fx_px) || !std::isfinite(frame.fy_px) ||
      !std::isfinite(frame.cx_px) || !std::isfinite(frame.cy_px) || !std::isfinite(frame.max_range_m))
    throw InputError(path + ": the frame's intrinsics or pose are not finite numbers");
}
}  // namespace

void writeDepthJson(const std::string& path, const DepthFrame& frame, const std::string& image_file,
                    const std::string& cloud_file) {
  requireFiniteFrame(path, frame);
  const Eigen::Matrix4d t = frame.T_world_camera.matrix();
  const Eigen::Matrix3d r = frame.T_world_camera.linear();
  const Eigen::Vector3d z = r.col(2);  // optical axis in the world
  const double pitch_deg = std::asin(std::max(-1.0, std::min(1.0, -z.z()))) * 180.0 / 3.14159265358979323846;
  const double yaw_deg = std::atan2(z.y(), z.x()) * 180.0 / 3.14159265358979323846;
  const Eigen::Quaterniond q(r);
  json j;
  j["format"] = "vantage depth frame";
  j["version"] = 1;
  j["image"] = image_file;
  j["cloud"] = cloud_file;
  j["width"] = frame.width;
  j["height"] = frame.height;
  j["fx"] = frame.fx_px;
  j["fy"] = frame.fy_px;
  j["cx"] = frame.cx_px;
  j["cy"] = frame.cy_px;
  j["depth_unit"] = "mm";
  j["depth_kind"] = "z-depth along the optical axis; 0 = no return";
  j["camera_frame"] = "optical: x right, y down, z forward; pixel (col, row) centre at (col+0.5, row+0.5)";
  j["world_frame"] = "local ENU metres, z up";
  j["max_range_m"] = frame.max_range_m;
  json pose;
  pose["position_m"] = {t(0, 3), t(1, 3), t(2, 3)};
  pose["yaw_deg"] = std::round(yaw_deg * 1e9) / 1e9;  // informative: 45, not 44.99999999999999
  pose["pitch_deg"] = std::round(pitch_deg * 1e9) / 1e9;
  json rows = json::array();
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) rows.push_back(t(a, b));
  pose["T_world_camera"] = rows;
  pose["quaternion_wxyz"] = {q.w(), q.x(), q.y(), q.z()};
  j["pose"] = pose;
  writeFileAtomic(path, j.dump(2) + "\n");
}

DepthFrame readDepthFrame(const std::string& json_path) {
  const std::string text = readFile(json_path);
  json root;
  try {
    root = json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(json_path + ": not valid JSON: " + e.what());
  }
  const JsonFields f(json_path, root);
  DepthFrame frame;
  const int width = f.positiveInt("width"), height = f.positiveInt("height");
  frame.fx_px = f.number("fx");
  frame.fy_px = f.number("fy");
  frame.cx_px = f.number("cx");
  frame.cy_px = f.number("cy");
  if (!(frame.fx_px > 0)) f.fail("fx", "must be > 0 (got " + num(frame.fx_px) + ")");
  if (!(frame.fy_px > 0)) f.fail("fy", "must be > 0 (got " + num(frame.fy_px) + ")");
  const std::string unit = f.text("depth_unit");
  if (unit != "mm") f.fail("depth_unit", "must be \"mm\" (got \"" + unit + "\")");
  frame.max_range_m = f.number("max_range_m");
  if (!(frame.max_range_m > 0)) f.fail("max_range_m", "must be > 0 (got " + num(frame.max_range_m) + ")");

  const std::vector<double> position = f.numbers("pose.position_m", 3);
  f.number("pose.yaw_deg");    // informative (real data may carry roll): checked, not used
  f.number("pose.pitch_deg");
  const std::vector<double> m = f.numbers("pose.T_world_camera", 16);
  const std::vector<double> qv = f.numbers("pose.quaternion_wxyz", 4);
  Eigen::Matrix4d t;
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) t(a, b) = m[static_cast<std::size_t>(4 * a + b)];
  const Eigen::Matrix3d r = t.topLeftCorner<3, 3>();
  const double rigid_error = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (rigid_error > 1e-5 || r.determinant() < 0 ||
      (t.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9)
    f.fail("pose.T_world_camera", "is not a rigid transform (rotation not orthonormal or last row not 0 0 0 1)");
  const Eigen::Vector3d p(position[0], position[1], position[2]);
  if ((p - t.topRightCorner<3, 1>()).cwiseAbs().maxCoeff() > 1e-6)
    f.fail("pose.position_m", "disagrees with the translation of pose.T_world_camera");
  Eigen::Quaterniond q(qv[0], qv[1], qv[2], qv[3]);
  if (!(q.norm() > 0.5)) f.fail("pose.quaternion_wxyz", "is not a unit quaternion");
  q.normalize();
  if (q.angularDistance(Eigen::Quaterniond(r)) > 1e-4)
    f.fail("pose.quaternion_wxyz", "disagrees with the rotation of pose.T_world_camera");
  frame.T_world_camera.matrix() = t;

  const std::string image = (std::filesystem::path(folderOf(json_path)) / f.text("image")).string();
  readDepthPng(image, frame);
  if (frame.width != width || frame.height != height)
    throw InputError(image + ": image is " + std::to_string(frame.width) + "x" + std::to_string(frame.height) +
                     " but " + json_path + " says width " + std::to_string(width) + ", height " +
                     std::to_string(height));
  return frame;
}

void writePointCloudPly(const std::string& path, const PointCloudFrame& cloud) {
  if (!cloud.origin_m.allFinite()) throw InputError(path + ": the cloud's origin is not finite");
  std::ostringstream header;
  header << "ply\nformat binary_little_endian 1.0\n"
         << "comment vantage point cloud: world frame, local ENU metres, z up\n"
         << "comment origin " << num(cloud.origin_m.x()) << " " << num(cloud.origin_m.y()) << " "
         << num(cloud.origin_m.z()) << "\n"
         << "comment max_range_m " << num(cloud.max_range_m) << "\n"
         << "element vertex " << cloud.points_m.size() << "\n"
         << "property float x\nproperty float y\nproperty float z\nend_header\n";
  std::string out = header.str();
  const std::size_t head = out.size();
  out.resize(head + 12 * cloud.points_m.size());
  for (std::size_t i = 0; i < cloud.points_m.size(); ++i)
    std::memcpy(out.data() + head + 12 * i, cloud.points_m[i].data(), 12);  // little-endian hosts
  writeFileAtomic(path, out);
}

PointCloudFrame readPointCloudPly(const std::string& path) {
  PlyPoints ply = readPlyPoints(path);
  PointCloudFrame cloud;
  cloud.points_m = std::move(ply.points);
  bool have_origin = false;
  for (const auto& c : ply.comments) {
    std::istringstream words(c);
    std::string key;
    words >> key;
    if (key == "origin") {
      std::string v[3];
      words >> v[0] >> v[1] >> v[2];
      for (int a = 0; a < 3; ++a) {
        char* stop = nullptr;
        cloud.origin_m[a] = std::strtod(v[a].c_str(), &stop);
        if (v[a].empty() || *stop != '\0' || !std::isfinite(cloud.origin_m[a]))
          throw InputError(path + ": header comment \"origin\" must hold three finite numbers x y z");
      }
      have_origin = true;
    } else if (key == "max_range_m") {
      double r = 0;
      if (words >> r && std::isfinite(r) && r > 0) cloud.max_range_m = r;
    }
  }
  if (!have_origin) throw InputError(path + ": header has no \"comment origin x y z\" line (the sensor origin)");
  return cloud;
}

FrameFiles frameFiles(const std::string& dir, const std::string& stem) {
  const std::filesystem::path d(dir);
  return {(d / (stem + "depth.png")).string(), (d / (stem + "depth.json")).string(),
          (d / (stem + "cloud.ply")).string()};
}

FrameFiles writeFrameFiles(const std::string& dir, const DepthFrame& frame, const std::string& stem) {
  makeDirectories(dir);
  const FrameFiles files = frameFiles(dir, stem);
  requireFiniteFrame(files.json, frame);  // before any file is written
  writeDepthPng(files.png, frame);
  writePointCloudPly(files.cloud, depthFrameToCloud(frame));
  writeDepthJson(files.json, frame, stem + "depth.png", stem + "cloud.ply");  // last: names the others
  return files;
}

}  // namespace vantage::io
