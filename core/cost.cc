#include "core/cost.h"

#include <algorithm>

namespace vantage {

double rampWeight(double w_min, double w_max, double t_s, double from_s, double to_s) {
  if (!(to_s > from_s)) return t_s >= to_s ? w_max : w_min;
  const double w = (t_s - from_s) / (to_s - from_s) * (w_max - w_min) + w_min;
  const double lo = std::min(w_min, w_max), hi = std::max(w_min, w_max);
  return std::min(hi, std::max(lo, w));
}

double dynamicWeight(double w_min, double w_max, double t_s, double t_max_s, double ramp_start_fraction) {
  if (!(t_max_s > 0)) return w_min;
  // Eq. (18): (t / t_max - 0.8) (w_max - w_min) / 0.2 + w_min.
  return rampWeight(w_min, w_max, t_s, ramp_start_fraction * t_max_s, t_max_s);
}

double criticalTime(double t_max_s, double t_return_s, double t_reserve_s, double t_lead_s) {
  return t_max_s - t_return_s - t_reserve_s - t_lead_s;
}

WeightRamp weightRamp(const CostOptions& o, double t_critical_s, double t_max_s, double t_reserve_s) {
  if (o.weight_ramp == "time_limit") return {o.ramp_start_fraction * t_max_s, t_max_s};
  return {t_critical_s, t_max_s - t_reserve_s};
}

bool occupiedBelow(const VoxelGrid& grid, const Eigen::Vector3d& p) {
  const Eigen::Vector3i k = grid.keyOf(p);
  if (k.x() < 0 || k.y() < 0 || k.x() >= grid.nx() || k.y() >= grid.ny()) return false;
  const int top = std::min(k.z(), grid.nz() - 1);
  for (int z = 0; z <= top; ++z) {
    if (z == grid.groundLayer()) continue;
    if (grid.state(grid.index(k.x(), k.y(), z)) == VoxelState::Occupied) return true;
  }
  return false;
}

CostBreakdown computeCost(const CostOptions& o, const CostInputs& in) {
  CostBreakdown c;
  c.distance = o.distance_weight_per_m * in.path_length_m;
  c.turn = o.turn_weight_per_rad * in.max_turn_rad;
  if (in.time_cost_active) {
    auto w = [&](double w_min, double w_max) {
      return rampWeight(w_min, w_max, in.t_s, in.ramp.from_s, in.ramp.to_s);
    };
    if (in.obstacle_below) c.obstacle_below = w(o.obstacle_below_weight_min, o.obstacle_below_weight_max);
    c.start_distance =
        w(o.start_distance_weight_min_per_m, o.start_distance_weight_max_per_m) * in.distance_to_start_m;
    c.altitude = w(o.altitude_weight_min_per_m, o.altitude_weight_max_per_m) * in.altitude_m;
    c.ramp_progress = w(0.0, 1.0);
  }
  c.total = c.distance + c.turn + c.obstacle_below + c.start_distance + c.altitude;
  return c;
}

}  // namespace vantage
