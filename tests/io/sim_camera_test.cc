#include "io/sim_camera.h"

#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.h"
#include "io/sim_sensor.h"

namespace vantage::io {
namespace {

// Axis-aligned box as 12 triangles; `outward` picks the winding (both must render the same).
TriangleMesh boxMesh(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, bool outward = true) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices_m.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    if (outward) {
      m.triangles.emplace_back(q[0], q[1], q[2]);
      m.triangles.emplace_back(q[0], q[2], q[3]);
    } else {
      m.triangles.emplace_back(q[0], q[2], q[1]);
      m.triangles.emplace_back(q[0], q[3], q[2]);
    }
  }
  return m;
}

Pose pose(double x, double y, double z, double yaw_deg, double pitch_deg) {
  Pose p;
  p.position_m = Eigen::Vector3d(x, y, z);
  p.yaw_rad = degToRad(yaw_deg);
  p.pitch_rad = degToRad(pitch_deg);
  return p;
}

float at(const DepthFrame& f, int col, int row) { return f.depth_m[static_cast<std::size_t>(row) * f.width + col]; }

TEST(DepthRenderer, GroundPlaneDepthMatchesTheAnalyticPlane) {
  const DepthRenderer renderer(TriangleMesh{}, true);
  const CameraOptions camera;
  const Pose p = pose(0.3, -0.7, 3.0, 30.0, 45.0);
  const int n = 32;
  const DepthFrame f = renderer.render(p, camera, n, 0);
  ASSERT_EQ(f.width, n);
  ASSERT_EQ(f.height, n);
  EXPECT_DOUBLE_EQ(f.fx_px, 16.0 / std::tan(degToRad(43.0)));
  EXPECT_DOUBLE_EQ(f.cx_px, 16.0);
  // Independent: intersect each pixel ray with z = 0 in double precision.
  const Eigen::Matrix3d r = rotationWorldCamera(p.yaw_rad, p.pitch_rad);
  int returns = 0, checked = 0;
  for (int row = 0; row < n; ++row) {
    for (int col = 0; col < n; ++col) {
      const Eigen::Vector3d dc((col + 0.5 - 16.0) / f.fx_px, (row + 0.5 - 16.0) / f.fx_px, 1.0);
      const Eigen::Vector3d dw = r * dc;
      double expected = 0;
      if (dw.z() < 0) {
        const double t = 3.0 / -dw.z();
        const double range = t * dc.norm();
        if (std::abs(range - 20.0) < 1e-3) continue;  // at the range limit either answer is right
        if (range < 20.0) expected = t;
      }
      ++checked;
      returns += expected > 0;
      EXPECT_NEAR(at(f, col, row), expected, 1e-4) << col << "," << row;
    }
  }
  EXPECT_GT(returns, n * n / 2);   // most of the image sees the ground...
  EXPECT_LT(returns, checked);     // ...and the top rows see beyond 20 m
}

TEST(DepthRenderer, BoxFaceDepthIsExactAndOnlyInsideTheFace) {
  // Camera at the origin looking east at the face x = 5 of the box [5,7] x [-1,1] x [-1,1].
  // 64 px: f = 32 / tan(43 deg) = 34.3158 px; a pixel sees the face when
  // |col + 0.5 - 32| < 0.2 f = 6.863, i.e. cols (and rows) 25..38: 14 x 14 pixels at depth 5.
  const DepthRenderer renderer(boxMesh({5, -1, -1}, {7, 1, 1}), false);
  const DepthFrame f = renderer.render(pose(0, 0, 0, 0, 0), CameraOptions{}, 64, 0);
  int hits = 0;
  for (int row = 0; row < 64; ++row) {
    for (int col = 0; col < 64; ++col) {
      const bool inside = col >= 25 && col <= 38 && row >= 25 && row <= 38;
      EXPECT_NEAR(at(f, col, row), inside ? 5.0 : 0.0, 1e-4) << col << "," << row;
      hits += at(f, col, row) > 0;
    }
  }
  EXPECT_EQ(hits, 196);
}

TEST(DepthRenderer, BackFacesAreHit) {
  // From the centre of a cube of half-size 2, every ray of an 86 deg view (tan 43 deg < 1) hits
  // the inside of the face x = 2 at z-depth 2, whichever way the triangles are wound.
  for (bool outward : {true, false}) {
    const DepthRenderer renderer(boxMesh({-2, -2, -2}, {2, 2, 2}, outward), false);
    const DepthFrame f = renderer.render(pose(0, 0, 0, 0, 0), CameraOptions{}, 16, 0);
    for (float d : f.depth_m) ASSERT_NEAR(d, 2.0, 1e-4) << (outward ? "outward" : "inward");
  }
  // One triangle seen from both of its sides.
  TriangleMesh tri;
  tri.vertices_m = {{3, -5, -5}, {3, 5, -5}, {3, 0, 5}};
  tri.triangles = {{0, 1, 2}};
  const DepthRenderer renderer(tri, false);
  EXPECT_NEAR(at(renderer.render(pose(0, 0, 0, 0, 0), CameraOptions{}, 8, 0), 4, 4), 3.0, 1e-4);
  EXPECT_NEAR(at(renderer.render(pose(6, 0, 0, 180, 0), CameraOptions{}, 8, 0), 4, 4), 3.0, 1e-4);
}

TEST(DepthRenderer, KnownPoseSeesKnownPointAtKnownPixel) {
  // Pose (0, 0, 5), yaw 90 deg (north), pitch 0: camera x = east, y = down, z = north.
  // World point (2, 10, 4) is at camera (2, 1, 10). At 256 px, f = 128 / tan(43 deg) =
  // 137.2632 px: u = 128 + 0.2 f = 155.45 (pixel 155), v = 128 + 0.1 f = 141.73 (pixel 141).
  // A 4 cm square around the point covers that pixel's centre and no other.
  TriangleMesh square;
  square.vertices_m = {{1.98f, 10, 3.98f}, {2.02f, 10, 3.98f}, {2.02f, 10, 4.02f}, {1.98f, 10, 4.02f}};
  square.triangles = {{0, 1, 2}, {0, 2, 3}};
  const DepthRenderer renderer(square, false);
  const Pose p = pose(0, 0, 5, 90, 0);
  const DepthFrame f = renderer.render(p, CameraOptions{}, 256, 0);
  int hits = 0;
  for (float d : f.depth_m) hits += d > 0;
  EXPECT_EQ(hits, 1);
  EXPECT_NEAR(at(f, 155, 141), 10.0, 1e-4);
  // The same pixel from camera.h's transform.
  const Eigen::Vector3d pc = worldFromCamera(p).inverse() * Eigen::Vector3d(2, 10, 4);
  EXPECT_NEAR(pc.x(), 2.0, 1e-12);
  EXPECT_NEAR(pc.y(), 1.0, 1e-12);
  EXPECT_NEAR(pc.z(), 10.0, 1e-12);
  EXPECT_EQ(static_cast<int>(std::floor(f.cx_px + f.fx_px * pc.x() / pc.z())), 155);
  EXPECT_EQ(static_cast<int>(std::floor(f.cy_px + f.fy_px * pc.y() / pc.z())), 141);
}

TEST(DepthRenderer, NothingBeyondMaxRange) {
  const DepthRenderer renderer(TriangleMesh{}, true);
  const DepthFrame high = renderer.render(pose(0, 0, 25, 0, 90), CameraOptions{}, 16, 0);
  for (float d : high.depth_m) EXPECT_EQ(d, 0.0f);
  const DepthFrame low = renderer.render(pose(0, 0, 10, 0, 90), CameraOptions{}, 16, 0);
  for (float d : low.depth_m) EXPECT_NEAR(d, 10.0, 1e-4);  // straight down: z-depth = height
}

TEST(DepthRenderer, NoiseIsSeededAndHasTheModelledSpread) {
  const DepthRenderer renderer(TriangleMesh{}, true);
  CameraOptions camera;
  camera.depth_noise = true;  // std = 0.001 * 10^2 = 0.1 m looking straight down from 10 m
  const Pose p = pose(0, 0, 10, 0, 90);
  const DepthFrame a = renderer.render(p, camera, 64, 42);
  const DepthFrame b = renderer.render(p, camera, 64, 42);
  const DepthFrame c = renderer.render(p, camera, 64, 43);
  EXPECT_EQ(a.depth_m, b.depth_m);
  EXPECT_NE(a.depth_m, c.depth_m);
  double sum = 0, sum_sq = 0;
  for (float d : a.depth_m) {
    sum += d - 10.0;
    sum_sq += (d - 10.0) * (d - 10.0);
  }
  const double n = static_cast<double>(a.depth_m.size());
  EXPECT_NEAR(sum / n, 0.0, 0.01);                 // 4096 samples: mean error ~ 0.0016
  EXPECT_NEAR(std::sqrt(sum_sq / n), 0.1, 0.008);  // std error of the std ~ 0.0011
  camera.depth_noise = false;
  for (float d : renderer.render(p, camera, 64, 42).depth_m) EXPECT_NEAR(d, 10.0, 1e-4);
}

TEST(DepthRenderer, DistanceToMeshIsExactAndIgnoresTheGround) {
  const DepthRenderer renderer(boxMesh({0, 0, 1}, {1, 1, 2}), true);
  EXPECT_NEAR(renderer.distanceToMesh({3, 0.5, 1.5}), 2.0, 1e-6);            // to a face
  EXPECT_NEAR(renderer.distanceToMesh({2, 2, 1.5}), std::sqrt(2.0), 1e-6);   // to an edge
  EXPECT_NEAR(renderer.distanceToMesh({2, 3, 4}), 3.0, 1e-6);                // to a corner (1,2,2)
  EXPECT_NEAR(renderer.distanceToMesh({0.5, 0.5, 1.6}), 0.4, 1e-6);          // inside: to the top
  EXPECT_NEAR(renderer.distanceToMesh({0.5, 0.5, 0.2}), 0.8, 1e-6);          // ground (0.2) not counted
  // Against brute force over the 8 corners' bounding box points far away.
  EXPECT_NEAR(renderer.distanceToMesh({100, 0.5, 1.5}), 99.0, 1e-5);
  EXPECT_TRUE(std::isinf(DepthRenderer(TriangleMesh{}, true).distanceToMesh({0, 0, 0})));
}

TEST(DepthRenderer, BadInputIsRejected) {
  TriangleMesh m = boxMesh({0, 0, 0}, {1, 1, 1});
  m.triangles[3] = Eigen::Vector3i(0, 1, 8);
  try {
    DepthRenderer r(m, true);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "simulated camera: mesh triangle 3 uses vertex index 8, but the mesh has 8 vertices");
  }
  const DepthRenderer r(TriangleMesh{}, true);
  try {
    r.render(pose(0, 0, 1, 0, 0), CameraOptions{}, 0, 0);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "render size_px = 0: must be in [1, 8192]");
  }
}

TEST(SimulatedSensor, FramesAreRepeatableWithTheSeed) {
  CameraOptions camera;
  camera.render_image_size_px = 16;
  camera.depth_noise = true;
  SimulatedSensor a(TriangleMesh{}, camera, 7), b(TriangleMesh{}, camera, 7);
  DepthFrame fa, fb, fa2;
  const Pose p = pose(0, 0, 5, 0, 90);
  ASSERT_TRUE(a.frameAt(p, 0.0, fa));
  ASSERT_TRUE(b.frameAt(p, 0.0, fb));
  ASSERT_TRUE(a.frameAt(p, 0.05, fa2));
  EXPECT_EQ(fa.width, 16);
  EXPECT_EQ(fa.depth_m, fb.depth_m);   // same seed, same frame index
  EXPECT_NE(fa.depth_m, fa2.depth_m);  // the next frame gets fresh noise
  EXPECT_EQ(a.framesRendered(), 2u);
}

// SimulatedSensor::setRenderAhead: the frames taken are those of a sensor without it, call for
// call, whether the flight keeps to its expectation, leaves it (a replan) or starts a new one;
// with depth noise on, so that each frame's index matters as much as its pose.
TEST(SimulatedSensor, FramesRenderedAheadAreTheFramesRenderedWhenTaken) {
  CameraOptions camera;
  camera.render_image_size_px = 24;
  camera.depth_noise = true;
  const TriangleMesh mesh = boxMesh({-2, -2, 0}, {2, 2, 3});
  SimulatedSensor plain(mesh, camera, 11), ahead(mesh, camera, 11);
  ahead.setRenderAhead(true);
  std::vector<Pose> leg, other;
  for (int k = 0; k < 10; ++k) leg.push_back(pose(-8.0 + 0.5 * k, -6, 4, 30.0 + 3 * k, 45));
  for (int k = 0; k < 6; ++k) other.push_back(pose(6, -6.0 + k, 5, 120.0 + 5 * k, 40));
  DepthFrame a, b;
  int calls = 0, equal = 0;
  auto take = [&](const Pose& p) {
    ASSERT_TRUE(plain.frameAt(p, 0.0, a));
    ASSERT_TRUE(ahead.frameAt(p, 0.0, b));
    EXPECT_EQ(a.depth_m, b.depth_m) << "call " << calls;
    ++calls;
    equal += a.depth_m == b.depth_m;
  };
  ahead.expect(leg);
  for (int k = 0; k < 10; ++k) take(leg[k]);  // the whole leg
  ahead.expect(leg);
  for (int k = 0; k < 4; ++k) take(leg[k]);    // a replan after four frames ...
  for (int k = 0; k < 2; ++k) take(other[k]);  // ... elsewhere, not announced
  ahead.expect(std::vector<Pose>(other.begin() + 2, other.end()));
  for (int k = 2; k < 6; ++k) take(other[k]);
  EXPECT_EQ(equal, 20);
  EXPECT_EQ(plain.framesRendered(), 20u);
  EXPECT_EQ(ahead.framesRendered(), 20u);
  // Taken ahead: the whole first leg, four of the second, the four of the last expectation.
  EXPECT_EQ(ahead.framesTakenAhead(), 18u);
  EXPECT_EQ(plain.framesTakenAhead(), 0u);
  // The frames waiting are bounded in memory too.
  EXPECT_EQ(ahead.framesAhead(), 4u);
  for (const auto& [px, frames] : {std::pair{256, 4u}, std::pair{2040, 2u}, std::pair{4096, 1u}}) {
    CameraOptions large = camera;
    large.render_image_size_px = px;
    EXPECT_EQ(SimulatedSensor(TriangleMesh{}, large, 1).framesAhead(), frames) << px;
  }
  // An expectation never taken, then the sensor destroyed: the thread stops (no hang).
  SimulatedSensor left(mesh, camera, 11);
  left.setRenderAhead(true);
  left.expect(leg);
}

// A pose the renderer refuses fails the same way with or without the frames rendered ahead.
TEST(SimulatedSensor, AFrameRefusedAheadIsRefusedWhenTaken) {
  CameraOptions camera;
  camera.render_image_size_px = 8;
  SimulatedSensor ahead(TriangleMesh{}, camera, 3);
  ahead.setRenderAhead(true);
  const Pose good = pose(0, 0, 5, 0, 90);
  Pose bad = good;
  bad.yaw_rad = std::numeric_limits<double>::infinity();
  ahead.expect({good, bad, good});
  DepthFrame f;
  ASSERT_TRUE(ahead.frameAt(good, 0.0, f));
  try {
    ahead.frameAt(bad, 0.0, f);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "render pose.yaw_rad = inf: must be a finite number");
  }
  EXPECT_EQ(ahead.framesRendered(), 1u);
  ASSERT_TRUE(ahead.frameAt(good, 0.0, f));  // and it goes on
  EXPECT_EQ(ahead.framesRendered(), 2u);
}

}  // namespace
}  // namespace vantage::io
