#include "mission/sampling.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"

namespace vantage::mission {

std::vector<TimedPose> samplePath(const geometry::Path& path, const MissionOptions& speeds, double rate_hz,
                                  double t0_s, const Eigen::Vector2d& axis_xy, double pitch_rad) {
  requirePositive("samplePath cruise_speed_mps", speeds.cruise_speed_mps);
  requirePositive("samplePath rate_hz", rate_hz);
  requireFinite("samplePath t0_s", t0_s);
  requireFinite("samplePath pitch_rad", pitch_rad);
  std::vector<TimedPose> out;
  const auto& pts = path.points_m;
  if (pts.empty()) return out;
  auto emit = [&](double t_s, double arc_m, const Eigen::Vector3d& p) {
    TimedPose tp;
    tp.t_s = t_s;
    tp.arc_m = arc_m;
    tp.pose.position_m = p;
    tp.pose.yaw_rad = yawTowardsAxis(p, axis_xy);
    tp.pose.pitch_rad = pitch_rad;
    out.push_back(tp);
  };
  std::vector<double> leg_s(pts.size(), 0.0);  // leg_s[i]: the time of the leg pts[i-1] -> pts[i]
  double total_s = 0.0;
  for (std::size_t i = 1; i < pts.size(); ++i) total_s += leg_s[i] = speeds.legTimeS(pts[i - 1], pts[i]);
  const long long regular = static_cast<long long>(std::floor(total_s * rate_hz * (1.0 + 1e-12)));
  out.reserve(static_cast<std::size_t>(regular) + 2);
  std::size_t leg = 1;                         // the leg pts[leg-1] -> pts[leg] holding time t
  double leg_start_s = 0.0, leg_start_m = 0.0;  // time and arc length at pts[leg - 1]
  for (long long k = 0; k <= regular; ++k) {
    const double t = std::min(total_s, static_cast<double>(k) / rate_hz);
    while (leg + 1 < pts.size() && leg_start_s + leg_s[leg] < t) {
      leg_start_s += leg_s[leg];
      leg_start_m += (pts[leg] - pts[leg - 1]).norm();
      ++leg;
    }
    Eigen::Vector3d p = pts[0];
    double arc = 0.0;
    if (leg < pts.size()) {
      const double u = leg_s[leg] > 0 ? std::min(1.0, (t - leg_start_s) / leg_s[leg]) : 1.0;
      p = pts[leg - 1] + (pts[leg] - pts[leg - 1]) * u;
      arc = leg_start_m + u * (pts[leg] - pts[leg - 1]).norm();
    }
    emit(t0_s + static_cast<double>(k) / rate_hz, arc, p);
  }
  const double t_end = t0_s + total_s;
  if (t_end - out.back().t_s > 1e-9) emit(t_end, path.lengthM(), pts.back());
  return out;
}

}  // namespace vantage::mission
