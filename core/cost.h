#pragma once
// Cost of reaching a candidate (Eq. 16-18, Table 1; MODEL.md section 6).

#include <Eigen/Core>

#include "core/cost_options.h"
#include "core/voxel_grid.h"

namespace vantage {

// A weight going linearly from w_min at from_s to w_max at to_s, clamped to [w_min, w_max]
// outside; when to_s <= from_s it steps from w_min to w_max at to_s.
double rampWeight(double w_min, double w_max, double t_s, double from_s, double to_s);
// Eq. (18) as printed: w_min at ramp_start_fraction * t_max, w_max at t_max, linear between,
// clamped to [w_min, w_max] outside. t_max_s <= 0 gives w_min.
double dynamicWeight(double w_min, double w_max, double t_s, double t_max_s,
                     double ramp_start_fraction = 0.8);
// MODEL 6: t_critical = t_max - t_return - t_reserve - t_lead (s); T(t) = 1 once t >= t_critical
// (latched by the caller).
double criticalTime(double t_max_s, double t_return_s, double t_reserve_s, double t_lead_s = 0.0);

// The interval over which the dynamic weights ramp (CostOptions::weight_ramp): "remaining_time"
// from the latched t_critical to t_max - t_reserve, "time_limit" Eq. (18)'s
// [ramp_start_fraction t_max, t_max].
struct WeightRamp {
  double from_s = 0, to_s = 0;
};
WeightRamp weightRamp(const CostOptions& options, double t_critical_s, double t_max_s,
                      double t_reserve_s);
// Any occupied voxel that is not ground in the column of B below p (p's own voxel included).
// false when p is outside the box horizontally.
bool occupiedBelow(const VoxelGrid& grid, const Eigen::Vector3d& p);

struct CostInputs {
  double path_length_m = 0;
  double max_turn_rad = 0;       // largest change of flight direction, incl. the turn into the path
  bool obstacle_below = false;   // occupiedBelow(candidate)
  double distance_to_start_m = 0;
  double altitude_m = 0;         // of the candidate
  double t_s = 0;                // elapsed mission time
  WeightRamp ramp;               // where the dynamic weights go from w_min to w_max (weightRamp)
  bool time_cost_active = false; // T(t)
};

struct CostBreakdown {
  double distance = 0, turn = 0, obstacle_below = 0, start_distance = 0, altitude = 0, total = 0;
  // How far the dynamic weights are along their ramp: 0 at its start, 1 at its end (0 while
  // T(t) = 0); the time terms of cost.time_terms "shares" enter in this proportion.
  double ramp_progress = 0;
};

// Eq. (17): w_d d + w_theta theta + T(t) [f(t) + d_start(t) + z(t)].
CostBreakdown computeCost(const CostOptions& options, const CostInputs& in);

// Eq. (4): U = gain_scale * I - cost.
inline double utility(double gain_nats, double gain_scale, double cost) { return gain_scale * gain_nats - cost; }

}  // namespace vantage
