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
  const Timeline::TimeHome home = Timeline::viaTheView(leg, 2.0, o, own);
  EXPECT_DOUBLE_EQ(home({20, 0, 20}), 20.0);  // 18 s on to the view + its 2 s, not 24 s
  EXPECT_DOUBLE_EQ(home({0, 0, 2}), 2.0);     // the view: its own return, not asked again
  EXPECT_EQ(own_calls, 1);
  EXPECT_DOUBLE_EQ(home({5, 5, 5}), own({5, 5, 5}));  // not on the leg
  // Where its own return is the shorter, it is kept: a view far from home.
  const Timeline::TimeHome far = Timeline::viaTheView(leg, 100.0, o, own);
  EXPECT_DOUBLE_EQ(far({20, 0, 20}), 24.0);
}

}  // namespace
}  // namespace vantage::mission
