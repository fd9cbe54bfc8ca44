#include "io/recorded_sensor.h"

#include <algorithm>
#include <filesystem>
#include <system_error>

#include "core/error.h"
#include "io/frame_io.h"

namespace vantage::io {

RecordedSensor::RecordedSensor(std::vector<std::string> json_paths) : paths_(std::move(json_paths)) {}

RecordedSensor RecordedSensor::fromDirectory(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir + ": not a folder of frame files");
  std::vector<std::string> paths;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().extension() == ".json") paths.push_back(it->path().string());
  if (ec) throw InputError(dir + ": cannot list the folder: " + ec.message());
  std::sort(paths.begin(), paths.end());
  return RecordedSensor(std::move(paths));
}

bool RecordedSensor::frameAt(const Pose& /*pose*/, double /*t_s*/, DepthFrame& out) {
  if (next_ >= paths_.size()) return false;
  out = readDepthFrame(paths_[next_]);
  ++next_;
  return true;
}

}  // namespace vantage::io
