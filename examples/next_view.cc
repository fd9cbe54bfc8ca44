// Example: integrate one depth frame of a synthetic box building into a new map and ask the
// planner for the next viewpoint. Uses only public headers of the Vantage libraries.
//
//   build/bin/example_next_view

#include <cstdio>

#include "core/map_update.h"
#include "core/synthetic.h"
#include "mission/config.h"
#include "mission/explorer.h"

int main() {
  using namespace vantage;
  mission::Config config;  // the model's defaults
  config.mission.box = Box{Eigen::Vector3d(-8, -8, 0), Eigen::Vector3d(8, 8, 10)};
  config.mission.start_m = Eigen::Vector3d(0, -14, 0);
  config.candidates.count = 30;

  SyntheticScene scene;
  scene.solids.push_back(Box{Eigen::Vector3d(-4, -3, 0), Eigen::Vector3d(4, 3, 6)});

  VoxelGrid map(config.mission.box, config.map);
  MapUpdater updater(config.map, config.camera);
  Pose camera_pose;
  camera_pose.position_m = Eigen::Vector3d(0, -13, 6);
  camera_pose.yaw_rad = yawTowardsAxis(camera_pose.position_m, config.mission.box.center().head<2>());
  camera_pose.pitch_rad = degToRad(config.camera.mount_pitch_deg);
  updater.integrate(map, renderDepthFrame(scene, camera_pose, config.camera, 128));

  mission::Explorer planner(config, std::move(map));
  mission::VehicleState state;
  state.position_m = camera_pose.position_m;
  const mission::Decision d = planner.decideNext(state);
  if (d.ranked.empty()) {
    std::printf("no reachable candidate among %d sampled\n", d.sampled);
    return 1;
  }
  const auto& best = d.ranked.front();
  std::printf("next view: (%.2f, %.2f, %.2f) m, yaw %.1f deg; gain %.0f, cost %.0f, utility %.0f "
              "(%zu of %d candidates valid, decided in %.3f s)\n",
              best.pose.position_m.x(), best.pose.position_m.y(), best.pose.position_m.z(),
              radToDeg(best.pose.yaw_rad), best.gain, best.cost.total, best.utility, d.ranked.size(),
              d.sampled, d.wall_s);
  return 0;
}
