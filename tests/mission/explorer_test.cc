// End-to-end missions on an analytic scene (a box building), small settings so they run fast.
#include "mission/explorer.h"

#include <stdexcept>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/map_update.h"
#include "core/synthetic.h"
#include "geometry/clearance.h"

namespace vantage::mission {
namespace {

class SyntheticSensor : public SensorSource {
 public:
  SyntheticSensor(SyntheticScene scene, CameraOptions camera) : scene_(std::move(scene)), camera_(camera) {}
  bool frameAt(const Pose& pose, double, DepthFrame& out) override {
    out = renderDepthFrame(scene_, pose, camera_, camera_.render_image_size_px);
    ++frames;
    return true;
  }
  int frames = 0;

 private:
  SyntheticScene scene_;
  CameraOptions camera_;
};

// Distance from p to an axis-aligned box (0 inside).
double distanceToBox(const Box& b, const Eigen::Vector3d& p) {
  const Eigen::Vector3d d = (b.min_m - p).cwiseMax(p - b.max_m).cwiseMax(Eigen::Vector3d::Zero());
  return d.norm();
}

SyntheticScene building() {
  SyntheticScene s;
  s.solids.push_back(Box{Eigen::Vector3d(-5, -4, 0), Eigen::Vector3d(5, 4, 6)});
  return s;
}

Config smallConfig() {
  Config c;
  c.mission.box = Box{Eigen::Vector3d(-7, -6, 0), Eigen::Vector3d(7, 6, 8)};
  c.mission.start_m = Eigen::Vector3d(0, -11, 0);
  c.mission.max_views = 5;
  c.mission.time_limit_s = 2000;
  c.camera.render_image_size_px = 32;
  c.camera.frame_rate_hz = 1.0;
  // MODEL's 1 m/s: a frame every metre, and the time limits below are set for it.
  c.mission.useModelSpeeds();  // MODEL 6's clock: the time limits below are set for 1 m/s along the path
  c.candidates.count = 24;
  c.gain.rays_per_axis = 16;  // the default balance (per_decision) does not depend on the ray count
  return c;
}

// An L of two blocks, 24 m and 10 m long, 6 and 9 m high, the start south-west of it.
SyntheticScene lBlock() {
  SyntheticScene s;
  s.solids.push_back(Box{Eigen::Vector3d(-12, -4, 0), Eigen::Vector3d(12, 4, 6)});
  s.solids.push_back(Box{Eigen::Vector3d(6, 4, 0), Eigen::Vector3d(12, 14, 9)});
  return s;
}

Config lBlockConfig() {
  Config c = smallConfig();
  c.mission.box = Box{Eigen::Vector3d(-14, -6, 0), Eigen::Vector3d(14, 16, 11)};
  c.mission.start_m = Eigen::Vector3d(-10, -11, 0);
  return c;
}

TEST(Explorer, ShortMissionReducesUncertaintyAndStaysClear) {
  const Config c = smallConfig();
  SyntheticSensor sensor(building(), c.camera);
  Explorer explorer(c, sensor, {}, 2);
  const MissionResult r = explorer.run();
  // This small scene is explored in a few views: after that no candidate's gain pays its cost.
  ASSERT_GE(r.views.size(), 3u) << r.reason;
  EXPECT_TRUE(r.status == MissionStatus::ViewBudget || r.status == MissionStatus::NoCandidates)
      << statusName(r.status);
  EXPECT_TRUE(r.landed);
  for (std::size_t i = 1; i < r.views.size(); ++i) {
    // Explored voxels never decrease: a known voxel never becomes unknown again.
    EXPECT_GE(r.views[i].explored_voxels, r.views[i - 1].explored_voxels);
    // The global uncertainty may rise only when voxels believed free turn out occupied: each such
    // voxel goes from 0 to at most sigma_max^2, i.e. 1/N of the normalised measure. Bound the
    // rise by 2 % of the voxels.
    EXPECT_LE(r.views[i].global_uncertainty, r.views[i - 1].global_uncertainty + 0.02);
  }
  // An independent reference for what the map should hold: the surface points that the pixels
  // of the flown frames hit (rendered again here from the trajectory, ground excluded). The
  // building's faces lie on voxel boundaries, so a point belongs to the voxel on either side of
  // its face (the map discretises the end point, which float rounding puts on one side): the
  // map holds the point when one of the two voxels 1 mm before and after it along the ray is
  // occupied. With the surface rule (docs/model.md 19) the map holds 1225 of 1242 (98.6 %); the
  // rest are points on the building's edges, where both voxels beside the face are crossed by
  // rays that pass the edge.
  const VoxelGrid& map = explorer.map();
  std::vector<std::pair<std::int64_t, std::int64_t>> seen;  // the voxels before and after
  auto indexOf = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3i k = map.keyOf(p);
    return map.inside(k) ? map.index(k.x(), k.y(), k.z()) : std::int64_t{-1};
  };
  for (const auto& s : r.trajectory) {
    const DepthFrame f = renderDepthFrame(building(), s.pose, c.camera, c.camera.render_image_size_px);
    for (int row = 0; row < f.height; ++row)
      for (int col = 0; col < f.width; ++col) {
        const float z = f.depth_m[row * f.width + col];
        if (!(z > 0)) continue;
        const Eigen::Vector3d ray((col + 0.5 - f.cx_px) / f.fx_px, (row + 0.5 - f.cy_px) / f.fy_px, 1.0);
        const Eigen::Vector3d step = ray.normalized() * 1e-3;
        const Eigen::Vector3d before = f.T_world_camera * (ray * z - step), after = f.T_world_camera * (ray * z + step);
        if (after.z() < 0.25) continue;  // the ground
        const std::int64_t a = indexOf(before), b = indexOf(after);
        if (a >= 0 && b >= 0) seen.emplace_back(a, b);
      }
  }
  std::sort(seen.begin(), seen.end());
  seen.erase(std::unique(seen.begin(), seen.end()), seen.end());
  ASSERT_GT(seen.size(), 200u);
  std::size_t held = 0;
  for (const auto& [a, b] : seen)
    held += map.state(a) == VoxelState::Occupied || map.state(b) == VoxelState::Occupied ? 1 : 0;
  EXPECT_GE(static_cast<double>(held), 0.98 * static_cast<double>(seen.size())) << held << " of " << seen.size();
  const Box solid = building().solids[0];
  for (const auto& s : r.trajectory) {
    if (s.pose.position_m.z() < c.mission.min_altitude_m) continue;  // take-off and landing
    EXPECT_GE(distanceToBox(solid, s.pose.position_m), c.candidates.clearance_m - 1e-6);
  }
  // The plan starts with take-off and ends with landing at the start.
  ASSERT_GE(r.plan.waypoints.size(), 7u);
  EXPECT_EQ(r.plan.waypoints.front().kind, WaypointKind::Takeoff);
  EXPECT_EQ(r.plan.waypoints.back().kind, WaypointKind::Land);
  EXPECT_LT((r.plan.waypoints.back().position_m - c.mission.start_m).norm(), 1e-9);
}

// The default balance (gain.balance: per_decision) has no length or gain scale of its own: the
// same building 4 times larger, explored with every length of the configuration 4 times larger
// (voxels, range, hull, clearance, speed, frame spacing; sigma_max^2 16 times, so that every
// gain, a logarithm of a ratio of variances, is the same), flies the same views 4 times farther
// out. A factor of 2^2 scales every double exactly. The paper's form (gain_scale: w_d d against
// a fixed turn weight and gains in nats) chooses other views at the larger scale.
Config scaledConfig(Config c, double k) {
  c.mission.box.min_m *= k;
  c.mission.box.max_m *= k;
  c.mission.start_m *= k;
  c.mission.cruise_speed_mps *= k;
  c.mission.climb_speed_mps *= k;
  c.mission.descent_speed_mps *= k;
  c.mission.landing_tolerance_m *= k;
  c.mission.min_altitude_m *= k;
  c.mission.max_altitude_m *= k;
  c.map.voxel_size_m *= k;
  c.map.sigma_max_sq_m2 *= k * k;
  c.camera.max_range_m *= k;
  c.hull.offset_m *= k;
  c.hull.alpha_m *= k;
  c.hull.refine_tolerance_m *= k;
  c.candidates.clearance_m *= k;
  c.gain.frame_spacing_m *= k;
  c.gain.proximity_max_distance_m *= k;
  return c;
}
SyntheticScene scaledBuilding(double k) {
  SyntheticScene s = building();
  for (Box& b : s.solids) {
    b.min_m *= k;
    b.max_m *= k;
  }
  return s;
}
std::vector<Eigen::Vector3d> viewsOf(const Config& c, const SyntheticScene& scene) {
  SyntheticSensor sensor(scene, c.camera);
  Explorer e(c, sensor, {}, 2);
  std::vector<Eigen::Vector3d> views;
  for (const ViewRecord& v : e.run().views) views.push_back(v.pose.position_m);
  return views;
}

TEST(Explorer, TheDefaultBalanceChoosesTheSameViewsOnABuildingFourTimesLarger) {
  Config c = smallConfig();
  c.mission.max_views = 4;
  c.mission.stop_when_explored = false;
  const std::vector<Eigen::Vector3d> small = viewsOf(c, building());
  const std::vector<Eigen::Vector3d> large = viewsOf(scaledConfig(c, 4.0), scaledBuilding(4.0));
  ASSERT_EQ(small.size(), 4u);
  ASSERT_EQ(large.size(), small.size());
  for (std::size_t i = 0; i < small.size(); ++i)
    EXPECT_LT((large[i] - 4.0 * small[i]).norm(), 1e-6 * large[i].norm()) << "view " << i + 1;
  Config paper = c;
  paper.gain.balance = "gain_scale";
  const std::vector<Eigen::Vector3d> small_p = viewsOf(paper, building());
  const std::vector<Eigen::Vector3d> large_p = viewsOf(scaledConfig(paper, 4.0), scaledBuilding(4.0));
  bool differs = small_p.size() != large_p.size();
  for (std::size_t i = 0; i < small_p.size() && !differs; ++i)
    differs = (large_p[i] - 4.0 * small_p[i]).norm() > 1e-3 * large_p[i].norm();
  EXPECT_TRUE(differs);
}

TEST(Explorer, WithoutTheUtilityStopEveryViewIsFlown) {
  Config c = smallConfig();
  c.mission.max_views = 6;
  ASSERT_FALSE(c.mission.stop_on_nonpositive_utility);  // the default: Eq. (5), always argmax U
  c.mission.stop_when_explored = false;
  c.gain.balance = "gain_scale";       // the paper's form, U = s I - cost
  c.cost.distance_weight_per_m = 1e9;  // every candidate's utility is negative
  SyntheticSensor sensor(building(), c.camera);
  const MissionResult r = Explorer(c, sensor, {}, 2).run();
  EXPECT_EQ(r.status, MissionStatus::ViewBudget) << r.reason;
  EXPECT_EQ(r.views.size(), 6u);
  EXPECT_TRUE(r.landed);
}

// The explored stop (docs/model.md 20): once no candidate's gain per metre of path reaches
// gain.worth_fraction of a new-surface frame, the mission ends `explored`, flies home and lands,
// well before the view budget on this small building; the last decision, made again from where
// the vehicle was, says so; without the stop every view of the budget is flown.
TEST(Explorer, TheMissionEndsExploredWhenNoCandidateIsWorthFlyingTo) {
  Config c = smallConfig();
  c.mission.max_views = 30;
  SyntheticSensor sensor(building(), c.camera);
  Explorer e(c, sensor, {}, 2);
  const MissionResult r = e.run();
  EXPECT_EQ(r.status, MissionStatus::Explored) << r.reason;
  EXPECT_LT(r.views.size(), 30u);
  EXPECT_GE(r.views.size(), 2u);
  EXPECT_TRUE(r.landed);
  EXPECT_NE(r.reason.find("worth"), std::string::npos) << r.reason;
  Config all = c;
  all.mission.stop_when_explored = false;
  SyntheticSensor sensor_all(building(), all.camera);
  const MissionResult r_all = Explorer(all, sensor_all, {}, 2).run();
  EXPECT_EQ(r_all.status, MissionStatus::ViewBudget) << r_all.reason;
  EXPECT_EQ(r_all.views.size(), 30u);
}

TEST(Explorer, TheUtilityStopEndsWhenNoCandidatePaysItsCost) {
  Config c = smallConfig();
  c.mission.stop_on_nonpositive_utility = true;
  c.gain.balance = "gain_scale";       // the paper's form, U = s I - cost
  c.cost.distance_weight_per_m = 1e9;  // a metre costs more than any view can gain
  SyntheticSensor sensor(building(), c.camera);
  const MissionResult r = Explorer(c, sensor, {}, 2).run();
  EXPECT_EQ(r.status, MissionStatus::NoCandidates) << r.reason;
  EXPECT_TRUE(r.views.empty());
  EXPECT_TRUE(r.landed);  // it still flies home and lands
}

TEST(Explorer, SameSeedSameMission) {
  const Config c = smallConfig();
  SyntheticSensor s1(building(), c.camera), s2(building(), c.camera);
  // Neither the thread count nor the order in which threads take the candidates may matter.
  const MissionResult a = Explorer(c, s1, {}, 3).run();
  const MissionResult b = Explorer(c, s2, {}, 1).run();
  ASSERT_EQ(a.views.size(), b.views.size());
  for (std::size_t i = 0; i < a.views.size(); ++i) {
    EXPECT_EQ(a.views[i].pose.position_m, b.views[i].pose.position_m);
    EXPECT_EQ(a.views[i].global_uncertainty, b.views[i].global_uncertainty);
    EXPECT_EQ(a.views[i].utility, b.views[i].utility);
  }
}

// A map with no non-free voxel has nothing to wrap: no candidate, on one scoring thread or two,
// and the hull's error does not escape.
TEST(Explorer, AnAllFreeMapHasNoCandidatesOnAnyThreadCount) {
  const Config c = smallConfig();
  for (int threads : {1, 2}) {
    VoxelGrid map(c.mission.box, c.map);
    for (std::int64_t i = 0; i < map.size(); ++i) map.setLogOdds(i, static_cast<float>(std::log(c.map.clamp_min / (1.0 - c.map.clamp_min))));
    Explorer e(c, std::move(map), threads);
    VehicleState state;
    state.position_m = Eigen::Vector3d(0, -9, 4);
    const Decision d = e.decideNext(state);
    EXPECT_EQ(d.sampled, 0) << threads << " threads";
    EXPECT_TRUE(d.ranked.empty()) << threads << " threads";
  }
}

// A map that knows everything: the building's voxels occupied with a covariance of 1 mm^2 and
// a stored view, every other voxel free. No frame can improve on that (the CI fusion keeps the
// better input, decision 17), so no candidate is worth flying to: the decision, as `next` gives
// it, is `explored`, with the candidates still ranked.
TEST(Explorer, ADecisionOnAFullyKnownMapSaysExplored) {
  const Config c = smallConfig();
  VoxelGrid map(c.mission.box, c.map);
  const Box solid = building().solids[0];
  for (std::int64_t i = 0; i < map.size(); ++i) {
    const Eigen::Vector3d p = map.center(i);
    const bool inside = (p.array() > solid.min_m.array()).all() && (p.array() < solid.max_m.array()).all();
    map.setLogOdds(i, inside || map.isGround(i) ? logit(c.map.clamp_max) : logit(c.map.clamp_min));
    if (!inside && !map.isGround(i)) continue;
    const std::int32_t slot = map.ensureSlot(i);
    map.setCovariance(slot, 1e-6 * Eigen::Matrix3d::Identity());
    map.addView(slot, (p + Eigen::Vector3d(0, -8, 8)).cast<float>());
  }
  Explorer e(c, std::move(map), 2);
  VehicleState state;
  state.position_m = Eigen::Vector3d(0, -10.5, 6);
  const Decision d = e.decideNext(state);
  EXPECT_EQ(d.status, DecisionStatus::Explored) << d.message;
  EXPECT_STREQ(decisionStatusName(d.status), "explored");
  EXPECT_NE(d.message.find("worth"), std::string::npos) << d.message;
  EXPECT_FALSE(d.ranked.empty());
}

// gain.evaluation (docs/model.md 23). A state half seen: the building's front, from two views.
VoxelGrid halfSeenMap(const Config& c) {
  SyntheticSensor sensor(building(), c.camera);
  VoxelGrid map(c.mission.box, c.map);
  MapUpdater updater(c.map, c.camera);
  DepthFrame frame;
  for (const double x : {-4.0, 4.0}) {
    Pose p;
    p.position_m = Eigen::Vector3d(x, -11, 6);
    p.yaw_rad = yawTowardsAxis(p.position_m, Eigen::Vector2d::Zero());
    p.pitch_rad = degToRad(c.camera.mount_pitch_deg);
    sensor.frameAt(p, 0, frame);
    updater.integrate(map, frame);
  }
  return map;
}
Decision decisionWith(Config c, const std::string& evaluation, int recheck) {
  c.gain.evaluation = evaluation;
  c.gain.screen_recheck = recheck;
  Explorer e(c, halfSeenMap(c), 2);
  VehicleState state;
  state.position_m = Eigen::Vector3d(0, -10.5, 6);
  return e.decideNext(state);
}

// A screen that re-checks every candidate evaluates every gain exactly: the decision is the
// exhaustive one, candidate for candidate, to the last bit.
TEST(Explorer, AScreenThatRechecksEveryCandidateIsTheExhaustiveDecision) {
  const Config c = smallConfig();
  const Decision all = decisionWith(c, "exhaustive", 1);
  const Decision screened = decisionWith(c, "screened", 100000);
  ASSERT_EQ(all.status, DecisionStatus::Ok) << all.message;
  ASSERT_GT(all.ranked.size(), 10u);
  ASSERT_EQ(screened.ranked.size(), all.ranked.size());
  for (std::size_t i = 0; i < all.ranked.size(); ++i) {
    EXPECT_EQ(screened.ranked[i].pose.position_m, all.ranked[i].pose.position_m) << i;
    EXPECT_EQ(screened.ranked[i].gain, all.ranked[i].gain) << i;
    EXPECT_EQ(screened.ranked[i].utility, all.ranked[i].utility) << i;
    EXPECT_TRUE(screened.ranked[i].gain_exact);
  }
}

// The default balance (docs/model.md 20 and 31), from each candidate's own reported figures:
// U = I / I_max - d / d_max - turn_share theta / pi (d_max at least one frame spacing; no time
// terms this early). And a larger turn weight never chooses a sharper turn: with the same
// candidates and gains, the winners x1 (weight s1) and x2 (s2 > s1) satisfy
// A1 - s1 T1 >= A2 - s1 T2 and A2 - s2 T2 >= A1 - s2 T1, so (s2 - s1)(T1 - T2) >= 0.
TEST(Explorer, ThePerDecisionUtilityWeighsTheTurnByTurnShare) {
  double chosen_turn_rad[2] = {0, 0};
  const double shares[2] = {1.0, 3.0};
  bool any_turns_differ = false;
  for (int k = 0; k < 2; ++k) {
    Config c = smallConfig();
    c.gain.evaluation = "exhaustive";
    c.cost.turn_share = shares[k];
    Explorer e(c, halfSeenMap(c), 2);
    VehicleState state;
    state.position_m = Eigen::Vector3d(0, -10.5, 6);
    state.direction_of_motion = Eigen::Vector3d(1, 0, 0);  // flying east along the front
    const Decision d = e.decideNext(state);
    ASSERT_EQ(d.status, DecisionStatus::Ok) << d.message;
    ASSERT_GT(d.ranked.size(), 10u);
    EXPECT_FALSE(d.time_cost_active);
    double best_gain = 0, longest_m = c.gain.frame_spacing_m;
    for (const RankedCandidate& r : d.ranked) {
      best_gain = std::max(best_gain, r.gain);
      longest_m = std::max(longest_m, r.path_length_m);
      any_turns_differ |= std::abs(r.max_turn_rad - d.ranked[0].max_turn_rad) > 0.1;
    }
    ASSERT_GT(best_gain, 0.0);
    for (const RankedCandidate& r : d.ranked)
      EXPECT_NEAR(
          r.utility,
          r.gain / best_gain - r.path_length_m / longest_m - shares[k] * r.max_turn_rad / kPi,
          1e-12);
    chosen_turn_rad[k] = d.ranked[0].max_turn_rad;
  }
  EXPECT_TRUE(any_turns_differ);  // the turns matter in this decision
  EXPECT_LE(chosen_turn_rad[1], chosen_turn_rad[0]);
}

// The gain floor (docs/model.md 32): set just above the gain share of the candidate the utility
// alone would choose, the decision chooses the best utility among the candidates whose gain
// reaches the floor, recomputed here from the same candidates' gains and utilities (the floor
// changes neither), ranks it first, and flags and ranks last exactly those below it. The screened
// decision chooses the same. Fails when the floor is ignored: the choice would be the first.
TEST(Explorer, TheGainFloorChoosesTheBestUtilityAmongTheGainsAboveIt) {
  Config c = smallConfig();
  c.gain.evaluation = "exhaustive";
  VehicleState state;
  state.position_m = Eigen::Vector3d(0, -10.5, 6);
  state.direction_of_motion = Eigen::Vector3d(1, 0, 0);
  auto decide = [&](const Config& config) {
    Explorer e(config, halfSeenMap(config), 2);
    return e.decideNext(state);
  };
  const Decision free = decide(c);
  ASSERT_EQ(free.status, DecisionStatus::Ok) << free.message;
  ASSERT_GT(free.ranked.size(), 10u);
  double largest = 0;
  for (const RankedCandidate& r : free.ranked) largest = std::max(largest, r.gain);
  for (const RankedCandidate& r : free.ranked) EXPECT_FALSE(r.below_gain_floor);
  const double share = free.ranked[0].gain / largest;
  ASSERT_LT(share, 0.9) << "the utility's choice holds I_max here: nothing for a floor to change";
  c.gain.min_gain_share = share + 0.05;
  const RankedCandidate* expected = nullptr;
  for (const RankedCandidate& r : free.ranked)
    if (r.gain >= c.gain.min_gain_share * largest && (!expected || r.utility > expected->utility))
      expected = &r;
  ASSERT_NE(expected, nullptr);
  const Decision floored = decide(c);
  ASSERT_EQ(floored.status, DecisionStatus::Ok) << floored.message;
  ASSERT_EQ(floored.ranked.size(), free.ranked.size());
  EXPECT_EQ(floored.ranked[0].pose.position_m, expected->pose.position_m);
  EXPECT_NE(floored.ranked[0].pose.position_m, free.ranked[0].pose.position_m);
  EXPECT_EQ(floored.ranked[0].utility, expected->utility);
  bool below_seen = false;
  for (const RankedCandidate& r : floored.ranked) {
    EXPECT_EQ(r.below_gain_floor, r.gain < c.gain.min_gain_share * largest) << r.gain;
    if (below_seen) {
      EXPECT_TRUE(r.below_gain_floor) << "a candidate above the floor ranked after one below it";
    }
    below_seen = below_seen || r.below_gain_floor;
  }
  EXPECT_TRUE(below_seen);
  c.gain.evaluation = "screened";
  const Decision screened = decide(c);
  ASSERT_EQ(screened.status, DecisionStatus::Ok) << screened.message;
  EXPECT_EQ(screened.ranked[0].pose.position_m, expected->pose.position_m);
}

// With the default screen, the re-checked candidates (the 12 best screened utilities and the 3
// largest screened gains: 12 to 15 of them) carry their exact gain, the same as the exhaustive
// decision's for the same candidate, and come first; the others carry the screen's estimate.
TEST(Explorer, TheScreenedDecisionChoosesAmongExactGains) {
  Config c = smallConfig();
  c.gain.screen_imax_search = false;  // the fixed re-checks alone (the search: the test below)
  const Decision all = decisionWith(c, "exhaustive", 1);
  const Decision screened = decisionWith(c, "screened", c.gain.screen_recheck);
  ASSERT_EQ(screened.status, DecisionStatus::Ok) << screened.message;
  ASSERT_EQ(screened.ranked.size(), all.ranked.size());
  ASSERT_GT(all.ranked.size(), 15u);  // so that some are screened only
  std::size_t exact = 0;
  while (exact < screened.ranked.size() && screened.ranked[exact].gain_exact) ++exact;
  EXPECT_GE(exact, 12u);
  EXPECT_LE(exact, 15u);
  for (std::size_t i = exact; i < screened.ranked.size(); ++i) EXPECT_FALSE(screened.ranked[i].gain_exact) << i;
  for (std::size_t i = 0; i < exact; ++i) {
    const auto same = std::find_if(all.ranked.begin(), all.ranked.end(), [&](const RankedCandidate& r) {
      return r.pose.position_m == screened.ranked[i].pose.position_m;
    });
    ASSERT_NE(same, all.ranked.end());
    EXPECT_EQ(screened.ranked[i].gain, same->gain) << i;
  }
  // On this state the screen picks the exhaustive choice.
  EXPECT_EQ(screened.ranked[0].pose.position_m, all.ranked[0].pose.position_m);
}

// With the search for I_max (the default) the exact candidates are the fixed re-checks and
// more, each with its exhaustive gain, and the largest of them is the exhaustive I_max.
TEST(Explorer, TheSearchForImaxAddsExactGainsUpToTheLargest) {
  Config c = smallConfig();
  const Decision all = decisionWith(c, "exhaustive", 1);
  c.gain.screen_imax_search = false;
  const Decision fixed = decisionWith(c, "screened", c.gain.screen_recheck);
  c.gain.screen_imax_search = true;
  const Decision searched = decisionWith(c, "screened", c.gain.screen_recheck);
  ASSERT_EQ(searched.status, DecisionStatus::Ok) << searched.message;
  auto exactOf = [](const Decision& d) {
    std::vector<RankedCandidate> out;
    for (const auto& r : d.ranked)
      if (r.gain_exact) out.push_back(r);
    return out;
  };
  const auto e_fixed = exactOf(fixed), e_searched = exactOf(searched);
  EXPECT_GE(e_searched.size(), e_fixed.size());
  for (const auto& f : e_fixed)
    EXPECT_TRUE(std::any_of(e_searched.begin(), e_searched.end(), [&](const RankedCandidate& r) {
      return r.pose.position_m == f.pose.position_m;
    }));
  double imax_all = 0, imax_searched = 0;
  for (const auto& r : all.ranked) imax_all = std::max(imax_all, r.gain);
  for (const auto& r : e_searched) {
    imax_searched = std::max(imax_searched, r.gain);
    const auto same = std::find_if(
        all.ranked.begin(), all.ranked.end(),
        [&](const RankedCandidate& a) { return a.pose.position_m == r.pose.position_m; });
    ASSERT_NE(same, all.ranked.end());
    EXPECT_EQ(r.gain, same->gain);
  }
  EXPECT_EQ(imax_searched, imax_all);
  EXPECT_EQ(searched.ranked[0].pose.position_m, all.ranked[0].pose.position_m);
  // A margin of 100 (the screen trusted to a factor of 101) sends more candidates to the exact
  // evaluation; with the paper's balance (U = s I - cost) no utility depends on I_max, and the
  // search is not made.
  c.gain.screen_imax_margin = 100;
  EXPECT_GT(exactOf(decisionWith(c, "screened", c.gain.screen_recheck)).size(), e_fixed.size());
  c.gain.balance = "gain_scale";
  c.gain.screen_imax_search = false;
  const std::size_t fixed_scale =
      exactOf(decisionWith(c, "screened", c.gain.screen_recheck)).size();
  c.gain.screen_imax_search = true;
  EXPECT_EQ(exactOf(decisionWith(c, "screened", c.gain.screen_recheck)).size(), fixed_scale);
}

// gain.evaluation checked flies the screened mission (the exhaustive shadow changes nothing) and
// records for each decision whether the exhaustive evaluation chose the same candidate.
TEST(Explorer, ACheckedMissionFliesTheScreenedViewsAndComparesEachDecision) {
  Config c = smallConfig();
  c.mission.max_views = 3;
  c.gain.evaluation = "screened";
  const std::vector<Eigen::Vector3d> screened = viewsOf(c, building());
  c.gain.evaluation = "checked";
  SyntheticSensor sensor(building(), c.camera);
  Explorer e(c, sensor, {}, 2);
  const MissionResult r = e.run();
  ASSERT_EQ(r.views.size(), screened.size());
  for (std::size_t i = 0; i < screened.size(); ++i) {
    EXPECT_EQ(r.views[i].pose.position_m, screened[i]) << i;
    EXPECT_TRUE(r.views[i].timing.exhaustive_compared) << i;
    EXPECT_GT(r.views[i].timing.exhaustive_score_s, 0.0) << i;
    EXPECT_GE(r.views[i].timing.exhaustive_utility_gap, 0.0) << i;
    EXPECT_EQ(r.views[i].timing.exhaustive_same_choice, r.views[i].timing.exhaustive_utility_gap == 0.0) << i;
  }
}

TEST(Explorer, AScoringThreadsExceptionReachesTheCaller) {
  // Before: an exception in a scoring thread called std::terminate. Each thread count, each
  // candidate: the exception comes out of decideNext, and the explorer decides again after.
  const Config c = smallConfig();
  for (int threads : {1, 2, 4}) {
    Explorer e(c, VoxelGrid(c.mission.box, c.map), threads);
    VehicleState state;
    state.position_m = Eigen::Vector3d(0, -10.5, 6);
    testing::setScoreHook([](int candidate) {
      if (candidate == 3) throw std::runtime_error("scoring failed at candidate 3");
    });
    try {
      e.decideNext(state);
      ADD_FAILURE() << "expected the worker's exception";
    } catch (const std::runtime_error& err) {
      EXPECT_STREQ(err.what(), "scoring failed at candidate 3");
    }
    testing::setScoreHook(nullptr);
    EXPECT_EQ(e.decideNext(state).status, DecisionStatus::Ok) << threads << " threads";
  }
}

// The small scene with a view budget that never binds: time ends the mission.
Config timeLimited(double limit_s) {
  Config c = smallConfig();
  c.mission.max_views = 50;
  c.mission.time_limit_s = limit_s;
  c.mission.reserve_s = 5;
  return c;
}

TEST(Explorer, ShortTimeLimitReturnsHomeBeforeTheLimit) {
  const Config c = timeLimited(80);
  SyntheticSensor sensor(building(), c.camera);
  const MissionResult r = Explorer(c, sensor, {}, 2).run();
  EXPECT_EQ(r.status, MissionStatus::ReturnedHome) << r.reason;
  EXPECT_NE(r.return_trigger, ReturnTrigger::None);
  EXPECT_TRUE(r.landed);
  // The flown trajectory and the waypoints' geometry, not the planner's own figures: the
  // trajectory ends on the ground at the start before the limit, at the landing's ETA; each
  // waypoint's distance is the length of the polyline from the start through the waypoints
  // before it, and its ETA that distance at cruise speed (no hover here).
  ASSERT_GE(r.trajectory.size(), 2u);
  EXPECT_LT((r.trajectory.back().pose.position_m - c.mission.start_m).norm(), 1e-9);
  EXPECT_LE(r.trajectory.back().t_s, c.mission.time_limit_s);
  EXPECT_NEAR(r.landing_time_s, r.trajectory.back().t_s, 1e-6);
  EXPECT_NEAR(r.plan.waypoints.back().eta_s, r.trajectory.back().t_s, 1e-6);
  Eigen::Vector3d at = c.mission.start_m;
  double flown_m = 0;
  for (const auto& w : r.plan.waypoints) {
    flown_m += (w.position_m - at).norm();
    at = w.position_m;
    EXPECT_NEAR(w.distance_m, flown_m, 1e-6);
    EXPECT_NEAR(w.eta_s, flown_m / c.mission.cruise_speed_mps, 1e-6);
  }
  // Every waypoint's margin is what is left after its ETA and its time home, and none is negative.
  for (const auto& w : r.plan.waypoints) {
    EXPECT_NEAR(w.margin_s, c.mission.time_limit_s - (w.eta_s + w.time_home_s), 1e-9);
    EXPECT_GE(w.margin_s, -1e-6);
  }
}

// With slow climbs and descents (docs/model.md 26) the same promise holds: each waypoint's ETA is
// the sum of its legs' times, the longer of the horizontal run at cruise speed and the climb or
// descent at its rate, computed here from the waypoints alone; the slow final descent is in every
// waypoint's time home, so the vehicle still lands before the limit. The descent from the view
// above the start takes its height / 0.25 m/s.
TEST(Explorer, SlowClimbsAndDescentsAreTimedAndTheLandingStillBeatsTheLimit) {
  Config c = timeLimited(120);
  c.mission.climb_speed_mps = 0.5;
  c.mission.descent_speed_mps = 0.25;
  SyntheticSensor sensor(building(), c.camera);
  const MissionResult r = Explorer(c, sensor, {}, 2).run();
  EXPECT_EQ(r.status, MissionStatus::ReturnedHome) << r.reason;
  ASSERT_TRUE(r.landed) << r.reason;
  EXPECT_LE(r.landing_time_s, c.mission.time_limit_s);
  Eigen::Vector3d at = c.mission.start_m;
  double eta_s = 0, climbed_m = 0;
  for (const auto& w : r.plan.waypoints) {
    const Eigen::Vector3d d = w.position_m - at;
    const double rate = d.z() >= 0 ? 0.5 : 0.25;
    eta_s += std::max(d.head<2>().norm() / c.mission.cruise_speed_mps, std::abs(d.z()) / rate);
    climbed_m += std::max(0.0, d.z());
    at = w.position_m;
    EXPECT_NEAR(w.eta_s, eta_s, 1e-6);
    EXPECT_GE(w.margin_s, -1e-6) << "kind " << static_cast<int>(w.kind) << " at " << w.position_m.transpose()
                                 << " eta " << w.eta_s << " home " << w.time_home_s;
  }
  EXPECT_GT(climbed_m, 2.0);  // the test is not vacuous: there were climbs to time
  const auto& wps = r.plan.waypoints;
  ASSERT_GE(wps.size(), 2u);
  const double drop_m = wps[wps.size() - 2].position_m.z() - wps.back().position_m.z();
  EXPECT_GT(drop_m, 1.0);
  EXPECT_NEAR(wps.back().eta_s - wps[wps.size() - 2].eta_s, drop_m / 0.25, 1e-6);
  // The same mission at MODEL's clock lands earlier: the rates cost time.
  Config model = timeLimited(120);
  SyntheticSensor sensor2(building(), model.camera);
  const MissionResult m = Explorer(model, sensor2, {}, 2).run();
  EXPECT_TRUE(m.landed);
  EXPECT_EQ(r.views.front().pose.position_m, m.views.front().pose.position_m);  // the same first choice
  EXPECT_GT(r.views.front().mission_time_s, m.views.front().mission_time_s);
}

// T(t) latches at t_critical = t_max - t_return - t_reserve - t_lead (MODEL 6): the views after
// it are scored with the time cost, and the mission ends by choosing the start or by the
// guarantee, on the ground before the limit. Without the time cost the same run never latches
// and flies other views after t_critical.
TEST(Explorer, TheTimeCostLatchesWithTheLeadAndTheStartEndsTheMission) {
  Config c = lBlockConfig();
  c.mission.max_views = 50;
  c.mission.time_limit_s = 250;
  c.mission.reserve_s = 5;
  SyntheticSensor sensor(lBlock(), c.camera);
  const MissionResult r = Explorer(c, sensor, {}, 2).run();
  ASSERT_EQ(r.status, MissionStatus::ReturnedHome) << r.reason;
  EXPECT_LT(r.t_critical_s, c.mission.time_limit_s - c.mission.reserve_s - c.mission.leadS() + 1e-9);
  EXPECT_TRUE(r.landed);
  EXPECT_LE(r.landing_time_s, c.mission.time_limit_s);
  for (const auto& v : r.views) EXPECT_EQ(v.time_cost_active, v.mission_time_s > r.t_critical_s) << v.view;
  EXPECT_EQ(r.return_trigger, ReturnTrigger::HomeCandidate) << r.reason;

  Config off = c;
  off.mission.time_cost = false;
  SyntheticSensor s2(lBlock(), c.camera);
  const MissionResult q = Explorer(off, s2, {}, 2).run();
  EXPECT_DOUBLE_EQ(q.t_critical_s, c.mission.time_limit_s);
  for (const auto& v : q.views) EXPECT_FALSE(v.time_cost_active);
  EXPECT_EQ(q.return_trigger, ReturnTrigger::Guarantee) << q.reason;
  // The same views up to t_critical, others after it.
  bool differ = q.views.size() != r.views.size();
  for (std::size_t i = 0; i < std::min(q.views.size(), r.views.size()); ++i) {
    const bool same = (q.views[i].pose.position_m - r.views[i].pose.position_m).norm() < 1e-9;
    if (r.views[i].mission_time_s <= r.t_critical_s) {
      EXPECT_TRUE(same) << "view " << i + 1;
    }
    differ = differ || !same;
  }
  EXPECT_TRUE(differ);
}

// A map built by hand: free everywhere, walls of occupied voxels around the start up to the
// flight ceiling (a courtyard). Closed, no clear return exists and the decision says so; with one
// wall removed the return leaves through the gap, every segment clear.
TEST(Explorer, AWalledInStartHasNoReturnAndTheDecisionSaysSo) {
  Config c = smallConfig();
  c.mission.box = Box{Eigen::Vector3d(-7, -16, 0), Eigen::Vector3d(7, 6, 8)};
  c.mission.start_m = Eigen::Vector3d(0, -11, 0);
  c.mission.max_altitude_m = 7;  // the walls reach above the ceiling
  auto courtyard = [&](bool closed) {
    VoxelGrid map(c.mission.box, c.map);
    for (std::int64_t i = 0; i < map.size(); ++i) map.setLogOdds(i, logit(c.map.clamp_min));
    for (int z = 0; z < map.nz(); ++z)
      for (int y = 0; y < map.ny(); ++y)
        for (int x = 0; x < map.nx(); ++x) {
          const Eigen::Vector3d p = map.center(map.index(x, y, z));
          const bool ring = std::max(std::abs(p.x()), std::abs(p.y() + 11)) > 3.0 &&
                            std::max(std::abs(p.x()), std::abs(p.y() + 11)) < 3.6;
          const bool gap = !closed && p.y() < -11 - 3.0;  // the south wall left out
          if (ring && !gap) map.setLogOdds(map.index(x, y, z), logit(c.map.clamp_max));
        }
    return map;
  };
  VehicleState state;
  state.position_m = Eigen::Vector3d(0, 0, 5);  // north of the courtyard, in the open
  state.elapsed_s = 10;
  {
    Explorer e(c, courtyard(true), 2);
    const Decision d = e.decideNext(state);
    EXPECT_EQ(d.status, DecisionStatus::NoReturn);
    EXPECT_NE(d.message.find("no return home can be planned"), std::string::npos) << d.message;
    EXPECT_TRUE(d.ranked.empty());
    EXPECT_TRUE(d.return_path_m.empty());
  }
  {
    const VoxelGrid map = courtyard(false);
    const geometry::ClearanceField field(map);
    Explorer e(c, map, 2);
    const Decision d = e.decideNext(state);
    ASSERT_EQ(d.status, DecisionStatus::Ok) << d.message;
    ASSERT_GE(d.return_path_m.size(), 3u);
    EXPECT_LT((d.return_path_m.back() - c.mission.start_m).norm(), 1e-9);
    for (std::size_t i = 1; i < d.return_path_m.size(); ++i)
      EXPECT_TRUE(field.segmentClear(d.return_path_m[i - 1], d.return_path_m[i], c.candidates.clearance_m, 0.05))
          << i;
    // The way out is the gap: some point of the return lies south of the courtyard's middle.
    bool through_gap = false;
    for (const auto& p : d.return_path_m) through_gap = through_gap || p.y() < -13.5;
    EXPECT_TRUE(through_gap);
    // A state inside a wall is refused as such.
    VehicleState inside = state;
    inside.position_m = Eigen::Vector3d(3.3, -11, 4);
    EXPECT_EQ(e.decideNext(inside).status, DecisionStatus::InsideStructure);
  }
}

// A sensor that looks where the vehicle flies (yaw along the motion, level) and shows a wall
// only once `wall_on` is set: an obstacle the map could not know when the return was planned.
class ForwardSensor : public SensorSource {
 public:
  ForwardSensor(SyntheticScene scene, Box wall, CameraOptions camera)
      : scene_(std::move(scene)), wall_(wall), camera_(camera) {}
  bool frameAt(const Pose& pose, double, DepthFrame& out) override {
    Pose look = pose;
    const Eigen::Vector3d d = pose.position_m - last_;
    if (wall_on && d.head<2>().norm() > 1e-6) {
      look.yaw_rad = std::atan2(d.y(), d.x());
      look.pitch_rad = 0.0;
    }
    last_ = pose.position_m;
    SyntheticScene s = scene_;
    if (wall_on) s.solids.push_back(wall_);
    out = renderDepthFrame(s, look, camera_, camera_.render_image_size_px);
    return true;
  }
  bool wall_on = false;

 private:
  SyntheticScene scene_;
  Box wall_;
  CameraOptions camera_;
  Eigen::Vector3d last_ = Eigen::Vector3d::Zero();
};

TEST(Explorer, AWallRevealedOnTheWayHomeIsFlownAround) {
  Config c = smallConfig();
  c.mission.box = Box{Eigen::Vector3d(-9, -10, 0), Eigen::Vector3d(9, 9, 10)};
  c.mission.start_m = Eigen::Vector3d(0, -15, 0);
  c.mission.max_views = 2;
  c.mission.max_altitude_m = 9.0;  // below the wall's top: the return cannot pass over it
  c.camera.render_image_size_px = 48;
  c.camera.frame_rate_hz = 2.0;
  // First the same mission without the wall (the views do not depend on it: it appears after
  // the last view), to find where its return runs; the first seed whose return runs inside the
  // box (the map only holds what is inside it) is used.
  const Box nowhere{Eigen::Vector3d(100, 100, 0), Eigen::Vector3d(101, 101, 1)};
  const Box& b = c.mission.box;
  std::optional<Eigen::Vector3d> cross, along;
  double t_view = 0;
  Eigen::Vector3d view = Eigen::Vector3d::Zero();
  for (std::uint64_t seed = 1; seed <= 10 && !cross; ++seed) {
    c.mission.seed = seed;
    ForwardSensor free_sensor(building(), nowhere, c.camera);
    Explorer free_run(c, free_sensor, {}, 2);
    const MissionResult r0 = free_run.run();
    ASSERT_EQ(r0.views.size(), 2u) << r0.reason;
    // Where the return is inside the box and at least 3 m from the last view.
    t_view = r0.views.back().mission_time_s;
    view = r0.views.back().pose.position_m;
    for (std::size_t k = 1; k < r0.trajectory.size() && !cross; ++k) {
      const Eigen::Vector3d p = r0.trajectory[k].pose.position_m, q = r0.trajectory[k - 1].pose.position_m;
      const bool inside = (p.head<2>().array() > b.min_m.head<2>().array() + 1).all() &&
                          (p.head<2>().array() < b.max_m.head<2>().array() - 1).all();
      if (r0.trajectory[k].t_s <= t_view || !inside || (p - view).norm() < 3 || (p - q).head<2>().norm() < 1e-6)
        continue;
      cross = p;
      along = (p - q).normalized();
    }
  }
  ASSERT_TRUE(cross) << "no return of seeds 1 to 10 runs inside the box";
  // A wall 0.5 m thick and 12 m wide across it, up to the box's top (above the ceiling).
  const Eigen::Vector3d side(-along->y(), along->x(), 0);
  Box wall;
  wall.min_m = wall.max_m = *cross;
  for (double u : {-6.0, 6.0})
    for (double w : {-0.25, 0.25}) {
      const Eigen::Vector3d corner = *cross + u * side.normalized() + w * Eigen::Vector3d(along->x(), along->y(), 0).normalized();
      wall.min_m = wall.min_m.cwiseMin(corner);
      wall.max_m = wall.max_m.cwiseMax(corner);
    }
  // Its ends stay 2 m inside the box: the map (and so the planner) knows only what is inside it.
  wall.min_m = wall.min_m.cwiseMax(b.min_m + Eigen::Vector3d(2, 2, 0));
  wall.max_m = wall.max_m.cwiseMin(b.max_m - Eigen::Vector3d(2, 2, 0));
  wall.min_m.z() = 0;
  wall.max_m.z() = b.max_m.z();
  ForwardSensor sensor(building(), wall, c.camera);
  Explorer e(c, sensor, {}, 2);
  const MissionResult r = e.run([&](const Progress& p) { sensor.wall_on = p.view == c.mission.max_views; });
  ASSERT_EQ(r.views.size(), 2u) << r.reason;
  EXPECT_LT((r.views.back().pose.position_m - view).norm(), 1e-9);  // the same views
  EXPECT_GE(r.return_replans, 1) << r.reason;
  EXPECT_TRUE(r.landed) << statusName(r.status) << ": " << r.reason;
  // From the moment the wall is there, the flight keeps the clearance from it.
  for (const auto& s : r.trajectory) {
    if (s.t_s <= t_view || s.pose.position_m.z() < c.mission.min_altitude_m) continue;
    EXPECT_GE(distanceToBox(wall, s.pose.position_m), c.candidates.clearance_m - 1e-6)
        << s.pose.position_m.transpose() << " at " << s.t_s << " s";
  }
}


// MODEL 6 and docs/model.md 24: from t_critical the time terms grow with the elapsed time. On one
// map and one vehicle position, decided again and again later in the remaining time (a fresh
// planner each time: the same candidates; the guarantee off so that no candidate drops out), the
// chosen view comes nearer the start and lower, step by step; without the time cost the choice
// does not depend on the time at all.
TEST(Explorer, AsTheTimeRunsOutTheChosenViewIsNearerTheStartAndLower) {
  for (int seed = 1; seed <= 3; ++seed) {
    Config c = lBlockConfig();
    c.mission.max_views = 3 + seed;
    c.mission.seed = static_cast<std::uint64_t>(seed);
    SyntheticSensor sensor(lBlock(), c.camera);
    Explorer flown(c, sensor, {}, 2);
    const MissionResult m = flown.run();
    ASSERT_FALSE(m.views.empty()) << m.reason;
    Config q = c;
    q.mission.time_limit_s = 300;
    q.mission.return_guarantee = false;
    VehicleState state;
    state.position_m = m.views.back().pose.position_m;
    const double t_critical = Explorer(q, flown.map(), 2).decideNext(state).t_critical_s;
    const double landing = q.mission.time_limit_s - q.mission.reserve_s;
    ASSERT_LT(t_critical, landing);
    for (const bool time_cost : {true, false}) {
      q.mission.time_cost = time_cost;
      std::vector<Eigen::Vector3d> chosen;
      for (int k = 0; k <= 5; ++k) {
        state.elapsed_s = t_critical + k / 5.0 * (landing - t_critical);
        state.time_cost_latched = time_cost;
        const Decision d = Explorer(q, flown.map(), 2).decideNext(state);
        ASSERT_EQ(d.status, DecisionStatus::Ok) << d.message;
        chosen.push_back(d.ranked.front().is_home ? c.mission.start_m : d.ranked.front().pose.position_m);
      }
      auto from_start = [&](const Eigen::Vector3d& p) { return (p - c.mission.start_m).norm(); };
      for (std::size_t k = 1; k < chosen.size(); ++k) {
        if (time_cost) {
          EXPECT_LE(from_start(chosen[k]), from_start(chosen[k - 1]) + 1e-9) << "seed " << seed << " step " << k;
          EXPECT_LE(chosen[k].z(), chosen[k - 1].z() + 1e-9) << "seed " << seed << " step " << k;
        } else {
          EXPECT_LT((chosen[k] - chosen[0]).norm(), 1e-9) << "seed " << seed << " step " << k;
        }
      }
      if (time_cost) {  // and the end is not the beginning: at least 5 m nearer and 2 m lower
        EXPECT_LT(from_start(chosen.back()), from_start(chosen.front()) - 5.0) << "seed " << seed;
        EXPECT_LT(chosen.back().z(), chosen.front().z() - 2.0) << "seed " << seed;
      }
    }
  }
}

}  // namespace
}  // namespace vantage::mission
