#include "io/export_photogrammetry.h"

#include <cmath>
#include <sstream>

#include <gtest/gtest.h>
#include <GeographicLib/LocalCartesian.hpp>

#include "core/camera.h"
#include "core/error.h"
#include "export_test_plan.h"
#include "input_error_test.h"
#include "io/export_all.h"
#include "mission/timeline.h"

namespace vantage::io {
namespace {

const double kSqrt3 = std::sqrt(3.0);

// The angle from b to a, wrapped to (-pi, pi].
double angleDiff(double a, double b) { return std::remainder(a - b, 2.0 * kPi); }

std::vector<std::string> words(const std::string& line, char sep = ' ') {
  std::vector<std::string> out;
  if (sep == ' ') {
    std::istringstream in(line);
    std::string w;
    while (in >> w) out.push_back(w);
    return out;
  }
  return test::split(line, sep);
}

// Home near Bonn, start (0, -23, 0); take-off at 20 m, two views (one looking north 30 deg down,
// one looking south-west 45 deg down), land. ETAs at 2 m/s, no hover.
mission::MissionPlan twoViewPlan() {
  mission::MissionPlan plan = test::squarePlan();
  plan.waypoints.clear();
  auto add = [&](mission::WaypointKind kind, Eigen::Vector3d p, double yaw, double pitch) {
    test::addWaypoint(plan, kind, p, yaw, pitch);
  };
  add(mission::WaypointKind::Takeoff, {0, -23, 20}, 0.0, 0.0);
  add(mission::WaypointKind::View, {5, -10, 20}, kPi / 2, degToRad(30));          // north, 30 down
  add(mission::WaypointKind::View, {-40, 60, 35}, degToRad(-135), degToRad(45));  // south-west
  add(mission::WaypointKind::Land, {0, -23, 0}, 0.0, 0.0);
  return plan;
}

// The plan's shots in the local ENU frame at home, as the test expects them: views only.
struct Expected {
  Eigen::Vector3d enu_m;
  double yaw_rad, pitch_rad;
};
const Expected kViews[2] = {{{5, 13, 20}, kPi / 2, degToRad(30)},
                            {{-40, 83, 35}, degToRad(-135), degToRad(45)}};

TEST(PhotogrammetryAngles, ALookNorth30DegDownByHand) {
  // ODM / Metashape: heading 0 (north), pitch 90 - 30 = 60 (0 = nadir), roll 0.
  const Eigen::Vector3d ypr = droneYawPitchRollDeg(kPi / 2, degToRad(30));
  EXPECT_NEAR(ypr.x(), 0.0, 1e-12);
  EXPECT_NEAR(ypr.y(), 60.0, 1e-12);
  EXPECT_EQ(ypr.z(), 0.0);
  // East, horizontal: heading 90, pitch 90. South-west 45 down: heading 225, pitch 45.
  EXPECT_NEAR(droneYawPitchRollDeg(0.0, 0.0).x(), 90.0, 1e-12);
  EXPECT_NEAR(droneYawPitchRollDeg(0.0, 0.0).y(), 90.0, 1e-12);
  EXPECT_NEAR(droneYawPitchRollDeg(degToRad(-135), degToRad(45)).x(), 225.0, 1e-12);
  EXPECT_NEAR(droneYawPitchRollDeg(degToRad(-135), degToRad(45)).y(), 45.0, 1e-12);
  // Nadir: pitch 0.
  EXPECT_NEAR(droneYawPitchRollDeg(1.0, kPi / 2).y(), 0.0, 1e-12);
}

TEST(PhotogrammetryAngles, ColmapQuaternionByHand) {
  // North, 30 deg down: camera x = east, y = (0, -1/2, -sqrt3/2), z = (0, sqrt3/2, -1/2) in ENU,
  // so world-from-camera is a rotation of -120 deg about east and cam_from_world of +120 deg:
  // q = (cos 60, sin 60, 0, 0).
  const Eigen::Quaterniond q = colmapRotation(kPi / 2, degToRad(30));
  EXPECT_NEAR(q.w(), 0.5, 1e-12);
  EXPECT_NEAR(q.x(), kSqrt3 / 2, 1e-12);
  EXPECT_NEAR(q.y(), 0.0, 1e-12);
  EXPECT_NEAR(q.z(), 0.0, 1e-12);
  // t = -R C for C = (2, 3, 4): R C = (2, -3/2 - 2 sqrt3, 3 sqrt3 / 2 - 2).
  const Eigen::Vector3d t = colmapTranslation({2, 3, 4}, kPi / 2, degToRad(30));
  EXPECT_NEAR(t.x(), -2.0, 1e-12);
  EXPECT_NEAR(t.y(), 1.5 + 2 * kSqrt3, 1e-12);
  EXPECT_NEAR(t.z(), 2.0 - 1.5 * kSqrt3, 1e-12);
  // East, horizontal: camera x = south, y = down, z = east, so cam_from_world has the rows
  // (0,-1,0), (0,0,-1), (1,0,0): trace 0, q = (1/2, 1/2, -1/2, 1/2).
  const Eigen::Quaterniond e = colmapRotation(0.0, 0.0);
  EXPECT_NEAR(e.w(), 0.5, 1e-12);
  EXPECT_NEAR(e.x(), 0.5, 1e-12);
  EXPECT_NEAR(e.y(), -0.5, 1e-12);
  EXPECT_NEAR(e.z(), 0.5, 1e-12);
  // The optical axis (camera z) maps to world east: R^T (0, 0, 1).
  EXPECT_NEAR(
      (e.toRotationMatrix().transpose() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitX())
          .norm(),
      0.0, 1e-12);
}

// Independent check of the drone convention: Agisoft's answer on the Metashape forum (topic
// 12200) prints Metashape.Utils.ypr2mat((30, 91, 0)), world-from-camera with camera axes x right,
// y up, z backward. Heading 30 is ENU yaw 60 deg; pitch 91 is 1 deg above the horizon.
TEST(PhotogrammetryAngles, MetashapeYpr2matOfTheForumExample) {
  const double yaw = degToRad(60), pitch = degToRad(-1);
  const Eigen::Vector3d ypr = droneYawPitchRollDeg(yaw, pitch);
  EXPECT_NEAR(ypr.x(), 30.0, 1e-12);
  EXPECT_NEAR(ypr.y(), 91.0, 1e-12);
  Eigen::Matrix3d forum;
  forum << 0.8660254037844387, -0.008726203218641737, -0.4999238475781956,  //
      -0.49999999999999994, -0.01511422733185856, -0.8658935039207541,      //
      0.0, 0.9998476951563913, -0.017452406437283477;
  const Eigen::Matrix3d ours =
      rotationWorldCamera(yaw, pitch) * Eigen::Vector3d(1, -1, -1).asDiagonal();
  EXPECT_LT((ours - forum).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Photogrammetry, OdmGeoTxtRoundTrip) {
  const mission::MissionPlan plan = twoViewPlan();
  const std::vector<std::string> lines = test::splitLines(odmGeoText(plan));
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "EPSG:4326");
  EXPECT_EQ(lines[1][0], '#');
  const GeographicLib::LocalCartesian lc(plan.home.latitude_deg, plan.home.longitude_deg,
                                         plan.home.altitude_amsl_m);
  for (int k = 0; k < 2; ++k) {
    const std::vector<std::string> w = words(lines[2 + k]);
    ASSERT_EQ(w.size(), 7u) << lines[2 + k];
    EXPECT_EQ(w[0], k == 0 ? "IMG_0001.JPG" : "IMG_0002.JPG");
    double lat = 0, lon = 0, alt = 0;
    lc.Reverse(kViews[k].enu_m.x(), kViews[k].enu_m.y(), kViews[k].enu_m.z(), lat, lon, alt);
    EXPECT_NEAR(std::stod(w[1]), lon, 1e-9);  // geo_x = longitude for EPSG:4326
    EXPECT_NEAR(std::stod(w[2]), lat, 1e-9);
    EXPECT_NEAR(std::stod(w[3]), alt, 1e-4);
    // AMSL = home AMSL + height, less the earth's curvature (0.7 mm at 92 m).
    EXPECT_NEAR(std::stod(w[3]), plan.home.altitude_amsl_m + kViews[k].enu_m.z(), 2e-3);
    const double yaw = degToRad(90.0 - std::stod(w[4]));
    const double pitch = degToRad(90.0 - std::stod(w[5]));
    EXPECT_LT(std::abs(angleDiff(yaw, kViews[k].yaw_rad)), 1e-9);
    EXPECT_LT(std::abs(pitch - kViews[k].pitch_rad), 1e-9);
    EXPECT_EQ(w[6], "0.000000000");
  }
  EXPECT_EQ(words(lines[2])[4], "0.000000000");
  EXPECT_EQ(words(lines[2])[5], "60.000000000");
}

TEST(Photogrammetry, ReferenceCsvRoundTrip) {
  const mission::MissionPlan plan = twoViewPlan();
  const std::vector<std::string> lines = test::splitLines(photoReferenceCsv(plan));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "label,latitude,longitude,altitude,yaw,pitch,roll");
  const GeographicLib::LocalCartesian lc(plan.home.latitude_deg, plan.home.longitude_deg,
                                         plan.home.altitude_amsl_m);
  for (int k = 0; k < 2; ++k) {
    const std::vector<std::string> c = words(lines[1 + k], ',');
    ASSERT_EQ(c.size(), 7u);
    double lat = 0, lon = 0, alt = 0;
    lc.Reverse(kViews[k].enu_m.x(), kViews[k].enu_m.y(), kViews[k].enu_m.z(), lat, lon, alt);
    EXPECT_NEAR(std::stod(c[1]), lat, 1e-9);
    EXPECT_NEAR(std::stod(c[2]), lon, 1e-9);
    EXPECT_NEAR(std::stod(c[3]), alt, 1e-4);
    EXPECT_LT(std::abs(angleDiff(degToRad(90.0 - std::stod(c[4])), kViews[k].yaw_rad)), 1e-9);
    EXPECT_LT(std::abs(degToRad(90.0 - std::stod(c[5])) - kViews[k].pitch_rad), 1e-9);
  }
  EXPECT_EQ(words(lines[1], ',')[0], "IMG_0001.JPG");
  EXPECT_EQ(words(lines[1], ',')[4], "0.000000000");
  EXPECT_EQ(words(lines[1], ',')[5], "60.000000000");
  EXPECT_EQ(words(lines[1], ',')[6], "0.000000000");
  EXPECT_EQ(words(lines[2], ',')[4], "225.000000000");
  EXPECT_EQ(words(lines[2], ',')[5], "45.000000000");
}

TEST(Photogrammetry, ColmapImagesRoundTrip) {
  const mission::MissionPlan plan = twoViewPlan();
  std::vector<std::string> data;
  std::vector<std::string> lines = test::splitLines(colmapImagesText(plan));
  // COLMAP's reader: '#' lines are comments; each image line is followed by its 2D points line.
  std::size_t i = 0;
  while (i < lines.size() && !lines[i].empty() && lines[i][0] == '#') ++i;
  for (; i < lines.size(); i += 2) {
    data.push_back(lines[i]);
    ASSERT_LT(i + 1, lines.size());
    EXPECT_EQ(lines[i + 1], "");
  }
  ASSERT_EQ(data.size(), 2u);
  for (int k = 0; k < 2; ++k) {
    const std::vector<std::string> w = words(data[k]);
    ASSERT_EQ(w.size(), 10u);
    EXPECT_EQ(w[0], std::to_string(k + 1));
    EXPECT_EQ(w[8], "1");
    EXPECT_EQ(w[9], k == 0 ? "IMG_0001.JPG" : "IMG_0002.JPG");
    const Eigen::Quaterniond q(std::stod(w[1]), std::stod(w[2]), std::stod(w[3]), std::stod(w[4]));
    const Eigen::Vector3d t(std::stod(w[5]), std::stod(w[6]), std::stod(w[7]));
    EXPECT_NEAR(q.norm(), 1.0, 1e-11);
    const Eigen::Matrix3d r_world_cam = q.normalized().toRotationMatrix().transpose();
    const Eigen::Vector3d centre = -(r_world_cam * t);
    EXPECT_LT((centre - kViews[k].enu_m).norm(), 1e-5);
    const Eigen::Vector3d forward = r_world_cam.col(2), down = r_world_cam.col(1);
    EXPECT_LT(std::abs(angleDiff(std::atan2(forward.y(), forward.x()), kViews[k].yaw_rad)), 1e-9);
    EXPECT_LT(std::abs(std::asin(-forward.z()) - kViews[k].pitch_rad), 1e-9);
    EXPECT_LT(down.z(), 0.0);  // image rows run downwards: roll 0, not upside down
    EXPECT_NEAR(r_world_cam.col(0).z(), 0.0, 1e-11);  // camera x horizontal
  }
  EXPECT_EQ(words(data[0])[1], "0.500000000000");
  // model_aligner reference: "name x y z" lines only (COLMAP reads every non-empty line).
  const std::vector<std::string> pos = test::splitLines(colmapPositionsText(plan));
  ASSERT_EQ(pos.size(), 2u);
  EXPECT_EQ(pos[0], "IMG_0001.JPG 5.000000 13.000000 20.000000");
  EXPECT_EQ(pos[1], "IMG_0002.JPG -40.000000 83.000000 35.000000");
}

TEST(Photogrammetry, OnlyTriggeredViewsArePhotographed) {
  mission::MissionPlan plan = twoViewPlan();
  plan.waypoints[2].trigger_camera = false;
  EXPECT_EQ(cameraShots(plan).size(), 1u);
  plan.waypoints[0].trigger_camera = true;  // a take-off waypoint takes no photo
  ASSERT_EQ(cameraShots(plan).size(), 1u);
  EXPECT_EQ(cameraShots(plan)[0].waypoint, 1u);
}

TEST(Photogrammetry, NamesFollowTheOptions) {
  const mission::MissionPlan plan = twoViewPlan();
  PhotoOptions o;
  o.image_prefix = "DJI_";
  o.image_suffix = ".jpg";
  o.first_number = 9999;
  const std::vector<CameraShot> shots = cameraShots(plan, o);
  ASSERT_EQ(shots.size(), 2u);
  EXPECT_EQ(shots[0].image_name, "DJI_09999.jpg");  // widened so that names sort in order
  EXPECT_EQ(shots[1].image_name, "DJI_10000.jpg");
  o.first_number = 0;
  o.min_digits = 2;
  EXPECT_EQ(cameraShots(plan, o)[1].image_name, "DJI_01.jpg");
  o.image_prefix = "my photo ";
  try {
    cameraShots(plan, o);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(
        e.what(),
        "photo.image_prefix = \"my photo \": must not contain whitespace, commas, quotes or "
        "control characters");
  }
  o.image_prefix = "IMG_";
  o.min_digits = 0;
  try {
    cameraShots(plan, o);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "photo.min_digits = 0: must be in [1, 9]");
  }
}

// A plan recording at 2 Hz: take-off (10 s), a 10 m leg to a view with a 3 s hover, a 10 m leg,
// a 20 m descent; 2 m/s.
mission::MissionPlan legPlan() {
  mission::MissionPlan plan = test::squarePlan();
  plan.waypoints.clear();
  plan.leg_frame_rate_hz = 2.0;
  plan.camera_axis_xy_m = Eigen::Vector2d(0.0, -23.0);  // above home
  auto add = [&](mission::WaypointKind kind, Eigen::Vector3d p, double pitch, double eta) {
    mission::Waypoint w;
    w.kind = kind;
    w.position_m = p;
    w.yaw_rad = yawTowardsAxis(p, plan.camera_axis_xy_m);
    w.gimbal_pitch_rad = pitch;
    w.trigger_camera = kind == mission::WaypointKind::View;
    w.eta_s = eta;
    plan.waypoints.push_back(w);
  };
  const double p30 = degToRad(30);
  add(mission::WaypointKind::Takeoff, {0, -23, 20}, p30, 10.0);
  add(mission::WaypointKind::View, {10, -23, 20}, p30, 18.0);  // arrives at 15, hovers 3 s
  add(mission::WaypointKind::Transit, {10, -13, 20}, p30, 23.0);
  add(mission::WaypointKind::Land, {10, -13, 0}, 0.0, 33.0);
  return plan;
}

TEST(Photogrammetry, LegFramesAtTheFrameRate) {
  const mission::MissionPlan plan = legPlan();
  const std::vector<CameraShot> shots = cameraShots(plan);
  // Frames at 10, 10.5, ..., 32.5 (46; none at the landing, 33 s) and the view's photo.
  ASSERT_EQ(shots.size(), 47u);
  EXPECT_EQ(shots.front().time_s, 10.0);
  EXPECT_EQ(shots.back().time_s, 32.5);
  EXPECT_EQ(shots.back().image_name, "IMG_0047.JPG");
  // The photo at the arrival (15 s = ETA 18 - hover 3), before the frame of the same instant.
  EXPECT_EQ(shots[10].kind, ShotKind::View);
  EXPECT_EQ(shots[10].time_s, 15.0);
  EXPECT_EQ(shots[10].image_name, "IMG_0011.JPG");
  EXPECT_EQ(shots[11].kind, ShotKind::Leg);
  EXPECT_EQ(shots[11].time_s, 15.0);
  auto at = [&](double t) {
    for (const CameraShot& s : shots)
      if (s.kind == ShotKind::Leg && s.time_s == t) return s;
    ADD_FAILURE() << "no frame at " << t;
    return CameraShot{};
  };
  // 12.5 s: half way along the first leg, (5, -23, 20), looking west at the axis above home.
  EXPECT_LT((at(12.5).enu_m - Eigen::Vector3d(5, 0, 20)).norm(), 1e-12);
  EXPECT_NEAR(std::abs(angleDiff(at(12.5).yaw_rad, kPi)), 0.0, 1e-12);
  EXPECT_NEAR(at(12.5).pitch_rad, degToRad(30), 1e-12);
  // 17.5 s: hovering at the view.
  EXPECT_LT((at(17.5).enu_m - Eigen::Vector3d(10, 0, 20)).norm(), 1e-12);
  EXPECT_EQ(at(17.5).waypoint, 1u);
  // 20.5 s: half way to the transit, (10, -18, 20); yaw atan2(-23 + 18, 0 - 10).
  EXPECT_LT((at(20.5).enu_m - Eigen::Vector3d(10, 5, 20)).norm(), 1e-12);
  EXPECT_NEAR(angleDiff(at(20.5).yaw_rad, std::atan2(-5.0, -10.0)), 0.0, 1e-12);
  // 28 s: half way down, pitch half way from 30 deg to 0.
  EXPECT_LT((at(28.0).enu_m - Eigen::Vector3d(10, 10, 10)).norm(), 1e-12);
  EXPECT_NEAR(at(28.0).pitch_rad, degToRad(15), 1e-12);
  // Every format lists every shot.
  EXPECT_EQ(test::splitLines(odmGeoText(plan)).size(), 2u + 47u);
  EXPECT_EQ(test::splitLines(colmapPositionsText(plan)).size(), 47u);
}

TEST(Photogrammetry, TimelinePlansCarryTheAxisAndTheHover) {
  mission::Config config;
  config.mission.cruise_speed_mps = 2.0;
  config.mission.climb_speed_mps = 2.0;
  config.mission.descent_speed_mps = 1.0;  // slower down than up (docs/model.md 26)
  config.mission.hover_per_view_s = 3.0;
  config.camera.record_legs = true;
  config.camera.frame_rate_hz = 2.0;
  const std::vector<Eigen::Vector2d> fence = {{-50, -50}, {50, -50}, {50, 50}, {-50, 50}};
  mission::Timeline timeline(config, fence);
  timeline.takeoffTo({0, -23, 10});  // 10 m up at 2 m/s: 5 s
  geometry::Path leg;
  leg.points_m = {{0, -23, 10}, {10, -23, 10}};  // arrive at 10 s, hover until 13 s
  timeline.fly(leg, mission::Timeline::eachOwn([](const Eigen::Vector3d&) { return 0.0; }), true);
  geometry::Path back;
  back.points_m = {{10, -23, 10}, {10, -23, 0}};  // 10 m down at 1 m/s: land at 23 s
  timeline.land(back);
  const mission::MissionPlan plan = timeline.finish(timeline.criticalTimeFromWaypoints());
  EXPECT_EQ(plan.camera_axis_xy_m, config.mission.box.center().head<2>());
  EXPECT_EQ(plan.leg_frame_rate_hz, 2.0);
  EXPECT_EQ(plan.descent_speed_mps, 1.0);
  EXPECT_EQ(plan.waypoints[1].eta_s, 13.0);
  EXPECT_EQ(plan.waypoints.back().eta_s, 23.0);
  const std::vector<CameraShot> shots = cameraShots(plan);
  ASSERT_EQ(shots.size(), 36u + 1u);  // frames 5, 5.5, ..., 22.5 and the photo
  EXPECT_EQ(shots[10].kind, ShotKind::View);
  EXPECT_EQ(shots[10].time_s, 10.0);
  // 7.5 s: (5, -23, 10) facing the box centre (0, 0).
  EXPECT_LT((shots[5].enu_m - Eigen::Vector3d(5, 0, 10)).norm(), 1e-12);
  EXPECT_NEAR(angleDiff(shots[5].yaw_rad, std::atan2(23.0, -5.0)), 0.0, 1e-12);
  EXPECT_NEAR(shots[5].pitch_rad, degToRad(45), 1e-12);
  // 18 s: half way down (the descent's 10 s, not 10 m at the cruise speed's 5 s).
  EXPECT_EQ(shots.back().time_s, 22.5);
  EXPECT_EQ(shots[27].time_s, 18.0);
  EXPECT_LT((shots[27].enu_m - Eigen::Vector3d(10, 0, 5)).norm(), 1e-12);
  config.camera.record_legs = false;
  EXPECT_EQ(mission::Timeline(config, fence).finish(0).leg_frame_rate_hz, 0.0);
}

TEST(Photogrammetry, BadPlansAreErrors) {
  mission::MissionPlan plan = legPlan();
  plan.camera_axis_xy_m = Eigen::Vector2d::Constant(std::nan(""));
  EXPECT_EQ(test_support::inputErrorOf([&] { cameraShots(plan); }),
            "mission plan: camera_axis_xy_m is unknown (a plan.json written before 2026-12-17): "
            "the frames along the legs (leg_frame_rate_hz = 2) need the axis the camera faces");
  plan.leg_frame_rate_hz = 0;  // photos only: no axis needed, ETAs need not be in order
  plan.waypoints[2].eta_s = 17.0;
  EXPECT_EQ(cameraShots(plan).size(), 1u);
  plan.leg_frame_rate_hz = 2;
  plan.camera_axis_xy_m = Eigen::Vector2d(0, 0);
  EXPECT_EQ(test_support::inputErrorOf([&] { cameraShots(plan); }),
            "mission plan: waypoint 2 has eta_s = 17, before waypoint 1's 18: ETAs must not decrease");
  plan = legPlan();
  plan.leg_frame_rate_hz = 1000;
  plan.waypoints.back().eta_s = 2000;
  EXPECT_THROW(cameraShots(plan), InputError);  // 2 million frames
}

TEST(Photogrammetry, ExportFormatsByName) {
  EXPECT_EQ(parseExportFormat("odm"), ExportFormat::Odm);
  EXPECT_EQ(parseExportFormat("colmap"), ExportFormat::Colmap);
  EXPECT_EQ(parseExportFormat("colmap-positions"), ExportFormat::ColmapPositions);
  EXPECT_EQ(parseExportFormat("metashape"), ExportFormat::Metashape);
  const std::string dir = test::tempDir("photo_formats");
  const mission::MissionPlan plan = twoViewPlan();
  PhotoOptions o;
  o.image_prefix = "P";
  EXPECT_EQ(exportFormat(plan, ExportFormat::Odm, dir + "/geo.txt", Firmware::Px4, o),
            std::vector<std::string>{dir + "/geo.txt"});
  EXPECT_EQ(test::readText(dir + "/geo.txt"), odmGeoText(plan, o));
  exportFormat(plan, ExportFormat::Metashape, dir + "/ref.csv", Firmware::Px4, o);
  EXPECT_NE(test::readText(dir + "/ref.csv").find("\nP0001.JPG,"), std::string::npos);
}

}  // namespace
}  // namespace vantage::io
