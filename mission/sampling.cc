#include "mission/sampling.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"

namespace vantage::mission {

std::vector<TimedPose> samplePath(const geometry::Path& path, double speed_mps, double rate_hz, double t0_s,
                                  const Eigen::Vector2d& axis_xy, double pitch_rad) {
  requirePositive("samplePath speed_mps", speed_mps);
  requirePositive("samplePath rate_hz", rate_hz);
  requireFinite("samplePath t0_s", t0_s);
  requireFinite("samplePath pitch_rad", pitch_rad);
  std::vector<TimedPose> out;
  const auto& pts = path.points_m;
  if (pts.empty()) return out;
  auto emit = [&](double t_s, const Eigen::Vector3d& p) {
    TimedPose tp;
    tp.t_s = t_s;
    tp.pose.position_m = p;
    tp.pose.yaw_rad = yawTowardsAxis(p, axis_xy);
    tp.pose.pitch_rad = pitch_rad;
    out.push_back(tp);
  };
  const double total_m = path.lengthM();
  const double step_m = speed_mps / rate_hz;
  const long long regular = static_cast<long long>(std::floor(total_m / step_m * (1.0 + 1e-12)));
  out.reserve(static_cast<std::size_t>(regular) + 2);
  std::size_t leg = 0;
  double leg_start_m = 0.0;  // arc length at pts[leg]
  for (long long k = 0; k <= regular; ++k) {
    const double s = std::min(total_m, static_cast<double>(k) * step_m);
    // Advance to the leg containing arc length s.
    while (leg + 1 < pts.size() && leg_start_m + (pts[leg + 1] - pts[leg]).norm() < s) {
      leg_start_m += (pts[leg + 1] - pts[leg]).norm();
      ++leg;
    }
    Eigen::Vector3d p = pts[leg];
    if (leg + 1 < pts.size()) {
      const double len = (pts[leg + 1] - pts[leg]).norm();
      if (len > 0) p = pts[leg] + (pts[leg + 1] - pts[leg]) * std::min(1.0, (s - leg_start_m) / len);
    }
    emit(t0_s + static_cast<double>(k) / rate_hz, p);
  }
  const double t_end = t0_s + total_m / speed_mps;
  if (t_end - out.back().t_s > 1e-9) emit(t_end, pts.back());
  return out;
}

}  // namespace vantage::mission
