#include "geometry/candidates.h"

#include <cmath>

#include <gtest/gtest.h>

#include "test_maps.h"

namespace vantage::geometry {
namespace {

using testing::BruteDistance;
using testing::nearestPointM;

struct Fixture {
  VoxelGrid grid = testing::boxBuildingMap(true);
  Hull hull = buildHull(grid, HullOptions{});
  ClearanceField clearance{grid};
  FlightArea area;
  Fixture() {
    // A geofence that cuts off the west side (x < -9) of the envelope.
    area.polygon_m = {{-9, -30}, {30, -30}, {30, 30}, {-9, 30}};
    area.min_altitude_m = 2.0;
    area.max_altitude_m = 120.0;
  }
};

TEST(Candidates, EveryCandidateObeysTheRules) {
  Fixture f;
  const BruteDistance brute(f.grid);
  CandidateOptions options;
  CameraOptions camera;
  std::mt19937_64 rng(42);
  const std::vector<Candidate> candidates =
      sampleCandidates(f.hull, f.clearance, f.area, f.grid.box(), options, camera, rng);
  ASSERT_EQ(candidates.size(), 100u);
  const Eigen::Vector2d axis = f.grid.box().center().head<2>();
  for (const Candidate& c : candidates) {
    const Eigen::Vector3d& p = c.pose.position_m;
    EXPECT_GE(p.z(), 2.0);
    EXPECT_GE(p.x(), -9.0);
    EXPECT_TRUE(f.area.contains(p));
    // On the hull, hence near the offset from the wrapped points.
    const double d = nearestPointM(f.hull.input_points, p);
    EXPECT_GT(d, 4.5);
    EXPECT_LT(d, 5.5);
    // Clearance to the voxel cubes, checked by brute force; the reported value is a lower bound.
    const double exact = brute(p);
    EXPECT_GE(exact, options.clearance_m);
    EXPECT_LE(c.clearance_m, exact + 1e-6);
    EXPECT_GE(c.clearance_m, options.clearance_m);
    // Looks at the vertical axis through the box centroid, mount pitch, no roll.
    const Eigen::Vector2d to_axis = (axis - p.head<2>()).normalized();
    EXPECT_NEAR(std::cos(c.pose.yaw_rad), to_axis.x(), 1e-9);
    EXPECT_NEAR(std::sin(c.pose.yaw_rad), to_axis.y(), 1e-9);
    EXPECT_NEAR(c.pose.pitch_rad, degToRad(45.0), 1e-12);
  }
}

TEST(Candidates, DeterministicWithTheSeed) {
  Fixture f;
  auto run = [&](std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    return sampleCandidates(f.hull, f.clearance, f.area, f.grid.box(), CandidateOptions{},
                            CameraOptions{}, rng);
  };
  const auto a = run(7), b = run(7), c = run(8);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].pose.position_m, b[i].pose.position_m);
  EXPECT_NE(a[0].pose.position_m, c[0].pose.position_m);
}

TEST(Candidates, UniformByArea) {
  // Two flat triangles at 10 m, areas 1 and 3 m^2, no obstacles: 3/4 of the samples on the big one.
  Hull hull;
  hull.vertices = {{0, 0, 10}, {1, 0, 10}, {0, 2, 10}, {10, 0, 10}, {13, 0, 10}, {10, 2, 10}};
  hull.triangles = {{0, 1, 2}, {3, 4, 5}};
  const VoxelGrid free_map = testing::makeMap(testing::makeBox(0, 0, 0, 2, 2, 2),
                                              [](const Eigen::Vector3d&) { return 1; });
  const ClearanceField clearance(free_map);
  CandidateOptions options;
  options.count = 8000;
  std::mt19937_64 rng(1);
  const auto candidates = sampleCandidates(hull, clearance, FlightArea{}, free_map.box(), options,
                                           CameraOptions{}, rng);
  ASSERT_EQ(candidates.size(), 8000u);
  int big = 0;
  double mean_x_small = 0.0;
  int small = 0;
  for (const Candidate& c : candidates) {
    if (c.pose.position_m.x() >= 10) {
      ++big;
    } else {
      ++small;
      mean_x_small += c.pose.position_m.x();
    }
  }
  // Binomial(8000, 0.75): std 39 samples; 4 std below 0.0195.
  EXPECT_NEAR(big / 8000.0, 0.75, 0.02);
  // Inside a triangle the mean is the centroid: x = 1/3 (std of the mean about 0.005).
  EXPECT_NEAR(mean_x_small / small, 1.0 / 3.0, 0.02);
}

TEST(Candidates, ResamplingIsBounded) {
  // A flight band entirely below the hull: nothing qualifies, and sampling still ends.
  Fixture f;
  f.area.min_altitude_m = 2.0;
  f.area.max_altitude_m = 2.1;
  CandidateOptions options;
  options.max_resample_rounds = 3;
  std::mt19937_64 rng(5);
  const auto few = sampleCandidates(f.hull, f.clearance, f.area, f.grid.box(), options,
                                    CameraOptions{}, rng);
  EXPECT_LT(few.size(), 10u);
  for (const Candidate& c : few) EXPECT_TRUE(f.area.contains(c.pose.position_m));
  // Without resampling about a third of the draws fall below the band floor and are lost.
  FlightArea open;
  options.max_resample_rounds = 0;
  std::mt19937_64 rng2(5);
  const auto once = sampleCandidates(f.hull, f.clearance, open, f.grid.box(), options,
                                     CameraOptions{}, rng2);
  EXPECT_LT(once.size(), 95u);
  EXPECT_GT(once.size(), 40u);
}

}  // namespace
}  // namespace vantage::geometry
