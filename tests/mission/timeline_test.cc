#include "mission/timeline.h"

#include <gtest/gtest.h>

namespace vantage::mission {
namespace {

// A leg from high above to a low view near home, 5 m/s across and 1 m/s down: the transit's own
// return (level to above home, then down) takes 20 m / 5 + 20 m / 1 = 24 s; flying on to the view
// (max(20 / 5, 18 / 1) = 18 s) and home from there (2 s) takes 20 s, within the view's guarantee.
TEST(Timeline, ALegsPointsReturnByTheViewWhenThatIsShorter) {
  MissionOptions o;
  o.start_m = Eigen::Vector3d::Zero();
  o.cruise_speed_mps = 5.0;
  o.climb_speed_mps = 2.0;
  o.descent_speed_mps = 1.0;
  geometry::Path leg;
  leg.points_m = {{20, 0, 20}, {0, 0, 2}};
  int own_calls = 0;
  const Timeline::TimeHome own = [&](const Eigen::Vector3d& p) {
    ++own_calls;
    return p.head<2>().norm() / o.cruise_speed_mps + p.z() / o.descent_speed_mps;  // level, then down
  };
  const Timeline::LegTimeHome home = Timeline::viaTheView(leg, 2.0, o, own);
  EXPECT_DOUBLE_EQ(home(0, {20, 0, 20}), 20.0);  // 18 s on to the view + its 2 s, not 24 s
  EXPECT_DOUBLE_EQ(home(1, {0, 0, 2}), 2.0);     // the view: its own return, not asked again
  EXPECT_EQ(own_calls, 1);
  EXPECT_DOUBLE_EQ(home(2, {5, 5, 5}), own({5, 5, 5}));  // beyond the leg
  // Where its own return is the shorter, it is kept: a view far from home.
  const Timeline::LegTimeHome far = Timeline::viaTheView(leg, 100.0, o, own);
  EXPECT_DOUBLE_EQ(far(0, {20, 0, 20}), 24.0);
}

// A leg that passes a point twice (out to a corner and back through it, then on to the view):
// each pass gets the time from where it is on the leg, not the later pass's (which is nearer the
// view). 10 m legs at 5 m/s: 2 s each; the view's return 1 s; own returns never shorter.
TEST(Timeline, ALegThroughOnePointTwiceTimesEachPass) {
  MissionOptions o;
  o.start_m = Eigen::Vector3d::Zero();
  o.cruise_speed_mps = 5.0;
  geometry::Path leg;
  leg.points_m = {{0, 0, 10}, {10, 0, 10}, {10, 10, 10}, {10, 0, 10}, {20, 0, 10}};
  const Timeline::TimeHome own = [](const Eigen::Vector3d&) { return 1e9; };
  const Timeline::LegTimeHome home = Timeline::viaTheView(leg, 1.0, o, own);
  EXPECT_DOUBLE_EQ(home(1, leg.points_m[1]), 7.0);  // 3 legs on, then home
  EXPECT_DOUBLE_EQ(home(3, leg.points_m[3]), 3.0);  // the same point, 1 leg on
  EXPECT_DOUBLE_EQ(home(4, leg.points_m[4]), 1.0);
  // And the timeline writes them so.
  Config config;
  config.mission = o;
  Timeline timeline(config, {});
  timeline.fly(leg, home, true);
  const auto& w = timeline.waypoints();
  ASSERT_GE(w.size(), 4u);
  EXPECT_DOUBLE_EQ(w[w.size() - 4].time_home_s, 7.0);
  EXPECT_DOUBLE_EQ(w[w.size() - 2].time_home_s, 3.0);
}

}  // namespace
}  // namespace vantage::mission
