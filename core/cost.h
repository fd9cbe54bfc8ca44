#pragma once
// Cost of reaching a candidate (Eq. 16-18, Table 1; MODEL.md section 6).

#include <Eigen/Core>

#include "core/cost_options.h"
#include "core/voxel_grid.h"

namespace vantage {

// Eq. (18): w_min at ramp_start_fraction * t_max, w_max at t_max, linear between, clamped to
// [w_min, w_max] outside. t_max_s <= 0 gives w_min.
double dynamicWeight(double w_min, double w_max, double t_s, double t_max_s,
                     double ramp_start_fraction = 0.8);
// t_critical = t_max - t_return - t_reserve (s); T(t) = 1 once t >= t_critical.
double criticalTime(double t_max_s, double t_return_s, double t_reserve_s);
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
  double t_max_s = 0;            // time limit
  bool time_cost_active = false; // T(t)
};

struct CostBreakdown {
  double distance = 0, turn = 0, obstacle_below = 0, start_distance = 0, altitude = 0, total = 0;
};

// Eq. (17): w_d d + w_theta theta + T(t) [f(t) + d_start(t) + z(t)].
CostBreakdown computeCost(const CostOptions& options, const CostInputs& in);

// Eq. (4): U = gain_scale * I - cost.
inline double utility(double gain_nats, double gain_scale, double cost) { return gain_scale * gain_nats - cost; }

}  // namespace vantage
