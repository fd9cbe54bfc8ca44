#pragma once
// A SensorSource replaying frame files (io/frame_io.h) in order, ignoring the requested pose.

#include <cstddef>
#include <string>
#include <vector>

#include "mission/sensor_source.h"

namespace vantage::io {

class RecordedSensor : public mission::SensorSource {
 public:
  // `json_paths`: depth-frame JSON files, replayed in the given order.
  explicit RecordedSensor(std::vector<std::string> json_paths);
  // Every *.json file of `dir`, in name order. InputError when `dir` is not a readable folder.
  static RecordedSensor fromDirectory(const std::string& dir);

  // The next file's frame (its own pose), or false when all have been returned.
  bool frameAt(const Pose& pose, double t_s, DepthFrame& out) override;

  std::size_t size() const { return paths_.size(); }
  std::size_t remaining() const { return paths_.size() - next_; }

 private:
  std::vector<std::string> paths_;
  std::size_t next_ = 0;
};

}  // namespace vantage::io
