// Simulated depth camera: milliseconds per frame on each bundled scene at 256 and 1020 px.
// The camera stands 6 m south of the building's bounding box at 8 m, looking north with the
// 45 deg mount pitch (building and ground in view), like an exploration viewpoint.
// BM_FlightLeg: a leg of the simulated flight, 40 frames 5 cm apart (1 m/s at 20 Hz) from the
// same place eastwards, each rendered and integrated into a fresh map, with the frames rendered
// ahead on a second thread (SimulatedSensor::setRenderAhead) or not.

#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/map_update.h"
#include "core/voxel_grid.h"
#include "io/scene.h"
#include "io/sim_camera.h"
#include "io/sim_sensor.h"

namespace {

using namespace vantage;

struct Loaded {
  io::Scene scene;
  std::unique_ptr<io::DepthRenderer> renderer;
};

const Loaded& loaded(const std::string& name) {
  static std::vector<std::unique_ptr<Loaded>> cache;
  for (const auto& l : cache)
    if (l->scene.name == name) return *l;
  auto l = std::make_unique<Loaded>();
  l->scene = io::loadScene(name);
  l->renderer = std::make_unique<io::DepthRenderer>(l->scene.mesh, true);
  cache.push_back(std::move(l));
  return *cache.back();
}

void BM_Render(benchmark::State& state, const std::string& name) {
  const Loaded& l = loaded(name);
  const int size = static_cast<int>(state.range(0));
  CameraOptions camera;
  Pose pose;
  pose.position_m = Eigen::Vector3d(0.0, l.scene.mesh_bounds.min_m.y() - 6.0, 8.0);
  pose.yaw_rad = degToRad(90.0);
  pose.pitch_rad = degToRad(camera.mount_pitch_deg);
  std::size_t returns = 0;
  for (auto _ : state) {
    const DepthFrame f = l.renderer->render(pose, camera, size, 1);
    benchmark::DoNotOptimize(f.depth_m.data());
    returns = 0;
    for (float d : f.depth_m) returns += d > 0;
  }
  state.counters["returns"] = static_cast<double>(returns);
  state.counters["triangles"] = l.renderer->numTriangles();
  state.counters["Mrays_per_s"] =
      benchmark::Counter(static_cast<double>(size) * size * state.iterations() / 1e6, benchmark::Counter::kIsRate);
}

void BM_FlightLeg(benchmark::State& state) {
  const Loaded& l = loaded("gz_house_1");
  CameraOptions camera;
  camera.render_image_size_px = 256;
  const MapOptions map;
  const Box& b = l.scene.mesh_bounds;
  const Box box{b.min_m - Eigen::Vector3d(10, 10, 0), b.max_m + Eigen::Vector3d(10, 10, 6)};
  std::vector<Pose> leg;
  for (int k = 0; k < 40; ++k) {
    Pose p;
    p.position_m = Eigen::Vector3d(-1.0 + 0.05 * k, b.min_m.y() - 6.0, 8.0);
    p.yaw_rad = degToRad(90.0);
    p.pitch_rad = degToRad(camera.mount_pitch_deg);
    leg.push_back(p);
  }
  io::SimulatedSensor sensor(l.scene.mesh, camera, 1);
  sensor.setRenderAhead(state.range(0) != 0);
  MapUpdater updater(map, camera);
  DepthFrame frame;
  for (auto _ : state) {
    state.PauseTiming();
    VoxelGrid grid(box, map);
    state.ResumeTiming();
    sensor.expect(leg);
    for (const Pose& p : leg) {
      sensor.frameAt(p, 0.0, frame);
      updater.integrate(grid, frame);
    }
    benchmark::DoNotOptimize(grid.stateArray().data());
  }
  state.counters["frames_per_s"] = benchmark::Counter(
      static_cast<double>(leg.size()) * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["taken_ahead"] =
      static_cast<double>(sensor.framesTakenAhead()) / state.iterations();
}

int registerAll() {
  benchmark::RegisterBenchmark("BM_FlightLeg", BM_FlightLeg)
      ->ArgName("ahead")
      ->Arg(0)
      ->Arg(1)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  for (const auto& s : io::bundledScenes())
    benchmark::RegisterBenchmark(("render/" + s.name).c_str(), BM_Render, s.name)
        ->Arg(256)
        ->Arg(1020)
        ->Unit(benchmark::kMillisecond);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  registerAll();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
