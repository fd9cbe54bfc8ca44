#pragma once
// Mission settings: the box, the start, time, the flight area and the run's seed.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "core/box.h"
#include "core/check.h"

namespace vantage::mission {

// Seconds to fly the straight leg a -> b (docs/model.md 26): the longer of the horizontal run at
// `cruise` and the climb at `climb` or the descent at `descent` (m/s); with that rate 0, the
// leg's 3-D length at `cruise` (MODEL 6).
inline double legTimeS(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double cruise, double climb,
                       double descent) {
  const Eigen::Vector3d d = b - a;
  const double rate = d.z() >= 0 ? climb : descent;
  if (!(rate > 0)) return d.norm() / cruise;
  return std::max(d.head<2>().norm() / cruise, std::abs(d.z()) / rate);
}

struct MissionOptions {
  Box box{Eigen::Vector3d(-14.5, -16.0, 0.0), Eigen::Vector3d(14.5, 16.0, 25.0)};  // paper 4.1 size
  Eigen::Vector3d start_m{0.0, -23.0, 0.0};  // ground point outside the box
  double time_limit_s = 1200.0;
  int max_views = 40;                     // viewpoint budget (paper 4.1)
  // v: 5 m/s, QGroundControl's default flight speed of a multirotor (`hoverSpeed` 5 in the plans
  // it writes, tests/data/formats/qgc); MODEL 1's 1 m/s (the paper gives none) is
  // kModelCruiseSpeedMps, which compare and bench use (docs/model.md 25).
  double cruise_speed_mps = 5.0;
  // Climb and descent limits (docs/model.md 26): a leg takes the longer of its horizontal run at
  // cruise speed and its climb or descent at these; 2.5 and 1.5 m/s are ArduCopter's defaults
  // (WPNAV_SPEED_UP, WPNAV_SPEED_DN). 0: MODEL's clock, the leg's 3-D length at cruise speed.
  double climb_speed_mps = 2.5;
  double descent_speed_mps = 1.5;
  double hover_per_view_s = 0.0;          // added to the mission clock at each viewpoint
  double takeoff_altitude_m = 0.0;        // 0: climb to the first candidate's height
  bool return_guarantee = true;           // MODEL 6 Decision: drop candidates that break t_max
  bool time_cost = true;                  // the time-dependent cost T(t)[...] of Eq. (17)
  bool stop_on_nonpositive_utility = false;  // true: end when no candidate's gain pays its cost
  // End `explored` (and go home) when no candidate is worth flying to (GainOptions::worth_fraction;
  // docs/model.md 20); false: fly every view (the paper).
  bool stop_when_explored = true;
  double reserve_s = 30.0;                // t_reserve in t_critical = t_max - t_return - t_reserve - t_lead
  double lead_fraction = 0.2;             // t_lead = lead_fraction * t_max (MODEL 6: Eq. 18's ramp share)
  double landing_tolerance_m = 1.0;       // land when this close to the start
  double min_altitude_m = 2.0;            // flight floor (take-off and landing excepted)
  double max_altitude_m = 120.0;          // flight ceiling
  std::uint64_t seed = 1;                 // makes every run repeatable

  // Upper bounds of validate(): far beyond any real mission, they catch a wrong unit or a typo.
  static constexpr double kModelCruiseSpeedMps = 1.0;  // MODEL 1's v (a Decision: the paper gives none)
  static constexpr double kMaxTimeS = 86400.0;     // a day: time_limit_s, reserve_s
  static constexpr double kMaxHeightM = 10000.0;   // above home: altitudes, take-off, area heights
  static constexpr double kMaxStartM = 100000.0;   // |start_m| per axis: a local frame, not UTM

  double leadS() const { return lead_fraction * time_limit_s; }

  // Seconds to fly the straight leg a -> b (docs/model.md 26): the longer of the horizontal run at
  // cruise speed and the climb or descent at its rate; with that rate 0, the 3-D length at cruise
  // speed (MODEL 6).
  double legTimeS(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
    return mission::legTimeS(a, b, cruise_speed_mps, climb_speed_mps, descent_speed_mps);
  }
  // MODEL's clock, for compare and bench: everything at kModelCruiseSpeedMps along the 3-D path.
  void useModelSpeeds() {
    cruise_speed_mps = kModelCruiseSpeedMps;
    climb_speed_mps = descent_speed_mps = 0.0;
  }

  void validate() const {
    box.validate("mission.box");
    requireFinite("mission.start_m", start_m);
    if (!(start_m.cwiseAbs().maxCoeff() <= kMaxStartM))
      failOption("mission.start_m", start_m,
                 "must lie within " + formatValue(kMaxStartM) +
                     " m (100 km) of the origin on every axis (local ENU metres, not UTM or "
                     "lat/lon)");
    requirePositive("mission.time_limit_s", time_limit_s);
    requireAtMost("mission.time_limit_s", time_limit_s, kMaxTimeS, "s (24 h)");
    requireRange("mission.max_views", max_views, 1, 100000);
    requirePositive("mission.cruise_speed_mps", cruise_speed_mps);
    requireAtMost("mission.cruise_speed_mps", cruise_speed_mps, 100.0, "m/s (360 km/h)");
    requireNonNegative("mission.climb_speed_mps", climb_speed_mps);
    requireAtMost("mission.climb_speed_mps", climb_speed_mps, 100.0, "m/s (360 km/h)");
    requireNonNegative("mission.descent_speed_mps", descent_speed_mps);
    requireAtMost("mission.descent_speed_mps", descent_speed_mps, 100.0, "m/s (360 km/h)");
    requireNonNegative("mission.hover_per_view_s", hover_per_view_s);
    requireAtMost("mission.hover_per_view_s", hover_per_view_s, 3600.0, "s (1 h)");
    requireNonNegative("mission.takeoff_altitude_m", takeoff_altitude_m);
    requireAtMost("mission.takeoff_altitude_m", takeoff_altitude_m, kMaxHeightM,
                  "m (10 km above home)");
    requireNonNegative("mission.reserve_s", reserve_s);
    requireAtMost("mission.reserve_s", reserve_s, kMaxTimeS, "s (24 h)");
    if (!(lead_fraction >= 0.0 && lead_fraction < 1.0))
      failOption("mission.lead_fraction", lead_fraction, "must be in [0, 1)");
    requirePositive("mission.landing_tolerance_m", landing_tolerance_m);
    requireAtMost("mission.landing_tolerance_m", landing_tolerance_m, 100.0, "m");
    requireNonNegative("mission.min_altitude_m", min_altitude_m);
    requireAtMost("mission.min_altitude_m", min_altitude_m, kMaxHeightM, "m (10 km above home)");
    requirePositive("mission.max_altitude_m", max_altitude_m);
    requireAtMost("mission.max_altitude_m", max_altitude_m, kMaxHeightM, "m (10 km above home)");
    if (!(max_altitude_m > min_altitude_m))
      failOption("mission.max_altitude_m", max_altitude_m,
                 "must be > mission.min_altitude_m (" + formatValue(min_altitude_m) + ")");
  }
  template <class V>
  void fields(V& v) {
    v("box_min_m", box.min_m,
      "the structure's box, minimum corner [x, y, z] (local ENU); unset: from plan --prior, else "
      "from area (README), else this default");
    v("box_max_m", box.max_m, "exploration box, maximum corner [x, y, z]");
    v("start_m", start_m,
      "start and landing point [x, y, z] on the ground, the home point; unset: south of a prior's "
      "box, else this default");
    v("time_limit_s", time_limit_s, "t_max: the vehicle must be home by then");
    v("max_views", max_views, "viewpoint budget");
    v("cruise_speed_mps", cruise_speed_mps,
      "v, horizontal cruise speed (5: QGroundControl's multirotor default; MODEL's is 1)");
    v("climb_speed_mps", climb_speed_mps,
      "largest climb rate (2.5: ArduCopter's WPNAV_SPEED_UP); 0: legs take their 3-D length at cruise speed (MODEL)");
    v("descent_speed_mps", descent_speed_mps,
      "largest descent rate (1.5: ArduCopter's WPNAV_SPEED_DN); 0: legs take their 3-D length at cruise speed (MODEL)");
    v("hover_per_view_s", hover_per_view_s, "hover time added at each viewpoint");
    v("takeoff_altitude_m", takeoff_altitude_m, "vertical take-off height; 0 = first view's height");
    v("return_guarantee", return_guarantee, "drop candidates from which home is out of time");
    v("time_cost", time_cost, "time-dependent cost of Eq. (17) after t_critical");
    v("stop_on_nonpositive_utility", stop_on_nonpositive_utility,
      "true: end the mission when no candidate has U > 0; false: fly to argmax U (paper Eq. 5)");
    v("stop_when_explored", stop_when_explored,
      "end 'explored' and fly home when no candidate's gain per metre reaches gain.worth_fraction of a "
      "new-surface frame (false: fly every view, the paper)");
    v("reserve_s", reserve_s, "t_reserve kept on top of the return time");
    v("lead_fraction", lead_fraction,
      "t_lead = lead_fraction * time_limit_s: T(t) engages at t_max - t_return - t_reserve - t_lead");
    v("landing_tolerance_m", landing_tolerance_m, "land when this close to the start");
    v("min_altitude_m", min_altitude_m, "minimum flight altitude (take-off and landing excepted)");
    v("max_altitude_m", max_altitude_m, "maximum flight altitude");
    v("seed", seed, "random seed: the same seed repeats the same run");
  }
};

// The home point, WGS84: the take-off and landing point mission.start_m. The world frame is ENU
// at home (GeographicLib's LocalCartesian), shifted so that home is at start_m's x and y.
struct HomeOptions {
  double latitude_deg = 50.7260;    // example: a field near Bonn
  double longitude_deg = 7.0863;
  double altitude_amsl_m = 60.0;

  void validate() const {
    requireRange("home.latitude_deg", latitude_deg, -90.0, 90.0);
    requireRange("home.longitude_deg", longitude_deg, -180.0, 180.0);
    requireRange("home.altitude_amsl_m", altitude_amsl_m, -500.0, 9000.0);
  }
  template <class V>
  void fields(V& v) {
    v("latitude_deg", latitude_deg, "home latitude, WGS84");
    v("longitude_deg", longitude_deg, "home longitude, WGS84");
    v("altitude_amsl_m", altitude_amsl_m, "home altitude above mean sea level");
  }
};

}  // namespace vantage::mission
