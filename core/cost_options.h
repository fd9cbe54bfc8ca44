#pragma once
// Weights of the cost function (Eq. 16-18, Table 1).

#include <string>

#include "core/check.h"

namespace vantage {

struct CostOptions {
  double distance_weight_per_m = 1000;        // w_d (Table 1)
  double turn_weight_per_rad = 30000;         // w_theta (Table 1)
  double obstacle_below_weight_min = 5000;    // f(t) (Table 1)
  double obstacle_below_weight_max = 6000;
  double start_distance_weight_min_per_m = 5000;  // d_start(t) (Table 1)
  double start_distance_weight_max_per_m = 12000;
  double altitude_weight_min_per_m = 300;     // z(t) (Table 1)
  double altitude_weight_max_per_m = 4000;
  double ramp_start_fraction = 0.8;           // Eq. (18): w = w_min at this share of t_max
  // Where the dynamic weights ramp: "remaining_time" (w_min at the latched t_critical, w_max at
  // t_max - t_reserve; docs/model.md) or "time_limit" (Eq. 18 as printed).
  std::string weight_ramp = "remaining_time";
  // theta also counts the angle between the straight line from the previous view to the vehicle
  // and the straight line on to the candidate, the turn Fig. 8's direction changes measure
  // (docs/model.md 20); false: only the turns along the path (MODEL 6).
  bool turn_includes_view_legs = true;
  // How the time terms of Eq. (17) enter gain.balance per_decision (docs/model.md 24): "shares"
  // (each its share of the largest among the decision's candidates, times w(t) / w_max and the
  // ramp's progress, 0 at t_critical, 1 at the latest landing) or "distance_units" (in units of
  // w_d times the longest path, Table 1's ratio to w_d).
  std::string time_terms = "shares";
  // With gain.balance per_decision, the weight of theta / pi against the path's d / d_max (both
  // shares of this decision's range; docs/model.md 31). 1: a half turn costs the longest path.
  double turn_share = 1.0;

  void validate() const {
    requireWeight("cost.distance_weight_per_m", distance_weight_per_m);
    requireWeight("cost.turn_weight_per_rad", turn_weight_per_rad);
    checkPair("cost.obstacle_below_weight", obstacle_below_weight_min, obstacle_below_weight_max, "");
    checkPair("cost.start_distance_weight", start_distance_weight_min_per_m,
              start_distance_weight_max_per_m, "_per_m");
    checkPair("cost.altitude_weight", altitude_weight_min_per_m, altitude_weight_max_per_m, "_per_m");
    requireOpenRange("cost.ramp_start_fraction", ramp_start_fraction, 0.0, 1.0);
    if (weight_ramp != "remaining_time" && weight_ramp != "time_limit")
      failOption("cost.weight_ramp", weight_ramp, "must be one of remaining_time, time_limit");
    if (time_terms != "shares" && time_terms != "distance_units")
      failOption("cost.time_terms", time_terms, "must be one of shares, distance_units");
    requireRange("cost.turn_share", turn_share, 0.0, 100.0);
  }

  template <class V>
  void fields(V& v) {
    v("distance_weight_per_m", distance_weight_per_m, "w_d, cost per metre of path (Table 1)");
    v("turn_weight_per_rad", turn_weight_per_rad,
      "w_theta, cost per radian of the largest change of direction (Table 1)");
    v("obstacle_below_weight_min", obstacle_below_weight_min,
      "f(t): cost when occupied non-ground voxels lie below the candidate, w_min (Table 1)");
    v("obstacle_below_weight_max", obstacle_below_weight_max, "f(t), w_max");
    v("start_distance_weight_min_per_m", start_distance_weight_min_per_m,
      "d_start(t): cost per metre from the start, w_min (Table 1)");
    v("start_distance_weight_max_per_m", start_distance_weight_max_per_m, "d_start(t), w_max");
    v("altitude_weight_min_per_m", altitude_weight_min_per_m,
      "z(t): cost per metre of altitude, w_min (Table 1)");
    v("altitude_weight_max_per_m", altitude_weight_max_per_m, "z(t), w_max");
    v("ramp_start_fraction", ramp_start_fraction,
      "Eq. (18): dynamic weights go from w_min at this share of t_max to w_max at t_max "
      "(with weight_ramp: time_limit)");
    v("turn_includes_view_legs", turn_includes_view_legs,
      "theta also counts the turn between the straight lines previous view -> vehicle -> candidate "
      "(the direction-change metric); false: turns along the path only (MODEL 6)");
    v("weight_ramp", weight_ramp,
      "remaining_time: dynamic weights ramp from w_min at t_critical to w_max at t_max - reserve_s; "
      "time_limit: Eq. (18) as printed");
    v("time_terms", time_terms,
      "with gain.balance per_decision: shares (each time term its share of the largest among the "
      "candidates, times w(t) / w_max and the ramp's progress from t_critical) or distance_units "
      "(in units of w_d times the longest path)");
    v("turn_share", turn_share,
      "with gain.balance per_decision: the weight of theta / pi in U = I / I_max - d / d_max - "
      "turn_share theta / pi - time terms (1: a half turn costs as much as the longest path)");
  }

  // The largest weight validate() takes (Table 1's largest is 3e4): far beyond it, a wrong unit.
  static constexpr double kMaxWeight = 1e12;

 private:
  static void requireWeight(const std::string& name, double w) {
    requireNonNegative(name, w);
    requireAtMost(name, w, kMaxWeight, "(Table 1's largest weight is 30000)");
  }
  static void checkPair(const std::string& name, double lo, double hi, const std::string& unit) {
    requireWeight(name + "_min" + unit, lo);
    requireWeight(name + "_max" + unit, hi);
    if (!(lo <= hi))
      failOption(name + "_min" + unit, lo, "must be <= " + name + "_max" + unit + " (" + formatValue(hi) + ")");
  }
};

}  // namespace vantage
