#include "core/cost.h"

#include <gtest/gtest.h>

namespace vantage {
namespace {

TEST(DynamicWeight, PinsPaperEndPointsAndClamps) {
  const double t_max = 600.0;
  EXPECT_DOUBLE_EQ(dynamicWeight(300, 4000, 0.8 * t_max, t_max), 300);   // Eq. (18): w_min at 80 %
  EXPECT_DOUBLE_EQ(dynamicWeight(300, 4000, t_max, t_max), 4000);        // w_max at 100 %
  EXPECT_DOUBLE_EQ(dynamicWeight(300, 4000, 0.9 * t_max, t_max), 2150);  // linear in between
  EXPECT_DOUBLE_EQ(dynamicWeight(300, 4000, 0.0, t_max), 300);           // clamped below
  EXPECT_DOUBLE_EQ(dynamicWeight(300, 4000, 0.5 * t_max, t_max), 300);
  EXPECT_DOUBLE_EQ(dynamicWeight(300, 4000, 1.5 * t_max, t_max), 4000);  // clamped above
}

TEST(CriticalTime, SubtractsReturnReserveAndLead) {
  EXPECT_DOUBLE_EQ(criticalTime(600, 120, 30), 450);
  EXPECT_DOUBLE_EQ(criticalTime(600, 120, 30, 0.2 * 600), 330);  // MODEL 6: the lead
}

TEST(RampWeight, RemainingTimeRampsFromTheCriticalTimeToTheLatestLanding) {
  CostOptions o;
  ASSERT_EQ(o.weight_ramp, "remaining_time");
  // T(t) latched at 330 s, t_max 600 s, reserve 30 s: w_min at 330 s, w_max at 570 s.
  const WeightRamp r = weightRamp(o, 330.0, 600.0, 30.0);
  EXPECT_DOUBLE_EQ(r.from_s, 330.0);
  EXPECT_DOUBLE_EQ(r.to_s, 570.0);
  EXPECT_DOUBLE_EQ(rampWeight(5000, 12000, 330.0, r.from_s, r.to_s), 5000);
  EXPECT_DOUBLE_EQ(rampWeight(5000, 12000, 450.0, r.from_s, r.to_s), 8500);  // halfway
  EXPECT_DOUBLE_EQ(rampWeight(5000, 12000, 570.0, r.from_s, r.to_s), 12000);
  EXPECT_DOUBLE_EQ(rampWeight(5000, 12000, 600.0, r.from_s, r.to_s), 12000);  // clamped
  // Eq. (18) as printed, for the paper's comparison: w_min at 0.8 t_max = 480 s.
  o.weight_ramp = "time_limit";
  const WeightRamp p = weightRamp(o, 330.0, 600.0, 30.0);
  EXPECT_DOUBLE_EQ(p.from_s, 480.0);
  EXPECT_DOUBLE_EQ(p.to_s, 600.0);
  EXPECT_DOUBLE_EQ(rampWeight(5000, 12000, 450.0, p.from_s, p.to_s), 5000);
  // A ramp of no length steps at its end.
  EXPECT_DOUBLE_EQ(rampWeight(1, 2, 9.9, 10.0, 10.0), 1);
  EXPECT_DOUBLE_EQ(rampWeight(1, 2, 10.0, 10.0, 10.0), 2);
}

TEST(ComputeCost, Eq17ByHand) {
  CostOptions o;
  CostInputs in;
  in.path_length_m = 2.0;
  in.max_turn_rad = 0.5;
  in.obstacle_below = true;
  in.distance_to_start_m = 3.0;
  in.altitude_m = 4.0;
  in.t_s = 540;
  o.weight_ramp = "time_limit";              // Eq. (18) as printed, on t_max = 600 s
  in.ramp = weightRamp(o, 0.0, 600.0, 30.0);  // 0.9 t_max: every dynamic weight halfway
  in.time_cost_active = false;
  CostBreakdown c = computeCost(o, in);
  EXPECT_DOUBLE_EQ(c.distance, 2000);
  EXPECT_DOUBLE_EQ(c.turn, 15000);
  EXPECT_DOUBLE_EQ(c.obstacle_below + c.start_distance + c.altitude, 0);
  EXPECT_DOUBLE_EQ(c.total, 17000);
  in.time_cost_active = true;
  c = computeCost(o, in);
  EXPECT_DOUBLE_EQ(c.obstacle_below, 5500);
  EXPECT_DOUBLE_EQ(c.start_distance, 8500 * 3.0);
  EXPECT_DOUBLE_EQ(c.altitude, 2150 * 4.0);
  EXPECT_DOUBLE_EQ(c.total, 2000 + 15000 + 5500 + 25500 + 8600);
  in.obstacle_below = false;
  EXPECT_DOUBLE_EQ(computeCost(o, in).obstacle_below, 0);
  EXPECT_DOUBLE_EQ(utility(100, 2.0, 50), 150);
}

TEST(OccupiedBelow, IgnoresGroundAndOtherColumns) {
  Box b;
  b.min_m = Eigen::Vector3d(0, 0, -0.5);
  b.max_m = Eigen::Vector3d(2, 2, 3);
  VoxelGrid g(b, MapOptions{});
  ASSERT_EQ(g.groundLayer(), 1);  // the layer holding z = 0 is [0, 0.5)
  const float occ = logit(0.9);
  g.setLogOdds(g.index(0, 0, g.groundLayer()), occ);  // ground only
  EXPECT_FALSE(occupiedBelow(g, {0.25, 0.25, 2.0}));
  g.setLogOdds(g.index(1, 0, 3), occ);  // a roof voxel at z in [1, 1.5)
  EXPECT_TRUE(occupiedBelow(g, {0.75, 0.25, 2.0}));
  EXPECT_FALSE(occupiedBelow(g, {0.25, 0.25, 2.0}));
  EXPECT_FALSE(occupiedBelow(g, {0.75, 0.25, 0.8}));  // the roof is above
  EXPECT_FALSE(occupiedBelow(g, {5.0, 0.25, 2.0}));   // outside the box
}

}  // namespace
}  // namespace vantage
