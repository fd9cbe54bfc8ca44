#include "core/cost.h"

#include <algorithm>

namespace vantage {

double dynamicWeight(double w_min, double w_max, double t_s, double t_max_s, double ramp_start_fraction) {
  if (!(t_max_s > 0)) return w_min;
  const double span = 1.0 - ramp_start_fraction;
  if (!(span > 0)) return t_s >= t_max_s ? w_max : w_min;
  const double w = (t_s / t_max_s - ramp_start_fraction) * (w_max - w_min) / span + w_min;  // Eq. (18)
  const double lo = std::min(w_min, w_max), hi = std::max(w_min, w_max);
  return std::min(hi, std::max(lo, w));
}

double criticalTime(double t_max_s, double t_return_s, double t_reserve_s) {
  return t_max_s - t_return_s - t_reserve_s;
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
    const double r = o.ramp_start_fraction;
    if (in.obstacle_below)
      c.obstacle_below = dynamicWeight(o.obstacle_below_weight_min, o.obstacle_below_weight_max, in.t_s,
                                       in.t_max_s, r);
    c.start_distance = dynamicWeight(o.start_distance_weight_min_per_m, o.start_distance_weight_max_per_m,
                                     in.t_s, in.t_max_s, r) * in.distance_to_start_m;
    c.altitude = dynamicWeight(o.altitude_weight_min_per_m, o.altitude_weight_max_per_m, in.t_s,
                               in.t_max_s, r) * in.altitude_m;
  }
  c.total = c.distance + c.turn + c.obstacle_below + c.start_distance + c.altitude;
  return c;
}

}  // namespace vantage
