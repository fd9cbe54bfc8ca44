#pragma once
// An axis-aligned box in the world frame (ENU, metres).

#include <string>

#include <Eigen/Core>

#include "core/check.h"

namespace vantage {

struct Box {
  Eigen::Vector3d min_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_m = Eigen::Vector3d::Zero();

  Eigen::Vector3d size() const { return max_m - min_m; }
  Eigen::Vector3d center() const { return 0.5 * (min_m + max_m); }
  bool contains(const Eigen::Vector3d& p) const {
    return (p.array() >= min_m.array()).all() && (p.array() <= max_m.array()).all();
  }
  // ConfigError naming `field`_min_m / `field`_max_m when not finite or not strictly ordered.
  void validate(const std::string& field) const {
    requireFinite(field + "_min_m", min_m);
    requireFinite(field + "_max_m", max_m);
    for (int a = 0; a < 3; ++a) {
      if (!(max_m[a] > min_m[a])) {
        const std::string axis = a == 0 ? "x" : a == 1 ? "y" : "z";
        failOption(field + "_max_m", max_m,
                   axis + " must be > " + field + "_min_m " + axis + " (" + formatValue(min_m[a]) +
                       "): the box is inverted or empty");
      }
    }
  }
};

}  // namespace vantage
