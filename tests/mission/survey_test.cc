// The pre-flight survey and next's remaining mission run on the mission timeline: their waypoint
// timing is recomputed here from the geometry of the plan alone.
#include "mission/survey.h"

#include <gtest/gtest.h>

#include "core/cost.h"
#include "mission/routing.h"

namespace vantage::mission {
namespace {

Config surveyConfig() {
  Config c;
  c.mission.box = Box{Eigen::Vector3d(-6, -5, 0), Eigen::Vector3d(6, 5, 7)};
  c.mission.start_m = Eigen::Vector3d(0, -11, 0);
  c.mission.max_views = 12;
  c.mission.time_limit_s = 400;
  c.mission.hover_per_view_s = 2.0;
  c.mission.useModelSpeeds();  // the limits below are set for 1 m/s along the path (MODEL 6)
  c.candidates.count = 12;
  return c;
}

// ETA = the polyline's length from the start at cruise speed + 2 s at each view up to and
// including this one; margin = t_max - (ETA + time home); t_critical = the first ETA at which
// ETA >= t_max - time home - t_reserve - t_lead.
void expectTimeline(const MissionPlan& plan, const Config& c) {
  const MissionOptions& mo = c.mission;
  Eigen::Vector3d at = mo.start_m;
  double d_m = 0;
  int views = 0;
  double t_critical = mo.time_limit_s;
  for (const Waypoint& w : plan.waypoints) {
    d_m += (w.position_m - at).norm();
    at = w.position_m;
    views += w.kind == WaypointKind::View ? 1 : 0;
    EXPECT_NEAR(w.distance_m, d_m, 1e-9);
    EXPECT_NEAR(w.eta_s, d_m / mo.cruise_speed_mps + views * mo.hover_per_view_s, 1e-9);
    EXPECT_NEAR(w.margin_s, mo.time_limit_s - (w.eta_s + w.time_home_s), 1e-9);
    if (t_critical == mo.time_limit_s &&
        w.eta_s >= mo.time_limit_s - w.time_home_s - mo.reserve_s - mo.leadS())
      t_critical = std::min(w.eta_s, mo.time_limit_s);
  }
  EXPECT_DOUBLE_EQ(plan.t_critical_s, t_critical);
  for (const Waypoint& w : plan.waypoints) EXPECT_EQ(w.after_critical, w.eta_s >= t_critical);
}

TEST(Survey, RunsOnTheMissionTimeline) {
  const Config c = surveyConfig();
  const MissionPlan plan = initialSurvey(c, {});
  ASSERT_GE(plan.waypoints.size(), 4u);
  EXPECT_EQ(plan.waypoints.front().kind, WaypointKind::Takeoff);
  EXPECT_EQ(plan.waypoints.back().kind, WaypointKind::Land);
  EXPECT_LT((plan.waypoints.back().position_m - c.mission.start_m).norm(), 1e-9);
  expectTimeline(plan, c);
  // A view's time home is the planned return from it on the map of the survey (all unknown).
  const MapRouter router(c, {}, VoxelGrid(c.mission.box, c.map));
  for (const Waypoint& w : plan.waypoints) {
    if (w.kind == WaypointKind::View) {
      EXPECT_NEAR(w.time_home_s, router.returnFrom(w.position_m).time_s, 1e-9);
    }
  }
}

TEST(Survey, AShortLimitCutsTheSurveyForTheReturn) {
  Config c = surveyConfig();
  c.mission.time_limit_s = 120;
  const MissionPlan plan = initialSurvey(c, {});
  expectTimeline(plan, c);
  EXPECT_LE(plan.waypoints.back().eta_s, c.mission.time_limit_s - c.mission.reserve_s + 1e-9);
  EXPECT_LT(plan.t_critical_s, c.mission.time_limit_s);
}

TEST(RemainingPlan, EveryLegIsPlannedFromTheViewBefore) {
  Config c = surveyConfig();
  VoxelGrid map(c.mission.box, c.map);  // all unknown: every leg must go round the box
  VehicleState state;
  state.position_m = Eigen::Vector3d(0, -11, 5);
  state.elapsed_s = 40;
  // Two views on opposite sides of the box: the second leg cannot reuse the first one's start.
  RankedCandidate a, b;
  a.pose.position_m = Eigen::Vector3d(-10, 0, 5);
  b.pose.position_m = Eigen::Vector3d(10, 0, 5);
  const MapRouter router(c, {}, map);
  a.path_m = router.pathTo(state.position_m, a.pose.position_m).path.points_m;
  b.path_m = router.pathTo(state.position_m, b.pose.position_m).path.points_m;
  ASSERT_FALSE(a.path_m.empty());
  const MissionPlan plan = remainingPlan(c, {}, map, state, {a, b});
  ASSERT_GE(plan.waypoints.size(), 4u);
  EXPECT_NEAR(plan.waypoints.front().eta_s, 40.0, 1e-9);
  // Every segment of the plan keeps the clearance on the map (the box is unknown: an obstacle).
  const geometry::ClearanceField& field = router.field();
  for (std::size_t i = 1; i + 1 < plan.waypoints.size(); ++i)
    EXPECT_TRUE(field.segmentClear(plan.waypoints[i - 1].position_m, plan.waypoints[i].position_m,
                                   c.candidates.clearance_m, 0.05))
        << i << ": " << plan.waypoints[i - 1].position_m.transpose() << " -> "
        << plan.waypoints[i].position_m.transpose();
  int views = 0;
  for (const auto& w : plan.waypoints) views += w.kind == WaypointKind::View ? 1 : 0;
  EXPECT_EQ(views, 2);
}

}  // namespace
}  // namespace vantage::mission
