// Waypoint export costs: the geodetic round trip and each exporter on a 250-waypoint plan.

#include <cmath>

#include <benchmark/benchmark.h>

#include "io/export_kml.h"
#include "io/export_litchi.h"
#include "io/export_qgc.h"
#include "io/export_wpl.h"
#include "io/export_wpml.h"
#include "io/geodetic.h"

namespace {

using namespace vantage;

mission::MissionPlan plan250() {
  mission::MissionPlan plan;
  plan.start_m = Eigen::Vector3d(0, -23, 0);
  for (const Eigen::Vector2d& c : {Eigen::Vector2d(-40, -60), Eigen::Vector2d(40, -60),
                                   Eigen::Vector2d(40, 20), Eigen::Vector2d(-40, 20)})
    plan.geofence_m.push_back(c);
  for (int k = 0; k < 250; ++k) {
    mission::Waypoint w;
    w.kind = k == 0 ? mission::WaypointKind::Takeoff
                    : k == 249 ? mission::WaypointKind::Land : mission::WaypointKind::View;
    const double a = 0.1 * k;
    w.position_m = Eigen::Vector3d(15 * std::cos(a), 15 * std::sin(a), k == 249 ? 0.0 : 10 + 0.05 * k);
    w.yaw_rad = a + M_PI;
    w.gimbal_pitch_rad = 0.3;
    w.eta_s = 4.0 * k;
    w.trigger_camera = w.kind == mission::WaypointKind::View;
    plan.waypoints.push_back(w);
  }
  return plan;
}

void BM_GeodeticRoundTrip(benchmark::State& state) {
  const io::GeodeticFrame frame(50.7260, 7.0863, 60.0);
  Eigen::Vector3d p(123.4, -56.7, 20.0);
  for (auto _ : state) {
    const io::GeodeticPoint g = frame.toGeodetic(p);
    p = frame.toLocal(g.latitude_deg, g.longitude_deg, g.altitude_amsl_m);
    benchmark::DoNotOptimize(p);
  }
}
BENCHMARK(BM_GeodeticRoundTrip);

template <class F>
void exporter(benchmark::State& state, F f) {
  const mission::MissionPlan plan = plan250();
  std::size_t bytes = 0;
  for (auto _ : state) {
    bytes = f(plan);
    benchmark::ClobberMemory();
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}

void BM_QgcPlan250(benchmark::State& s) {
  exporter(s, [](const auto& p) { return io::qgcPlanText(p, io::Firmware::ArduPilot).size(); });
}
void BM_Wpl250(benchmark::State& s) {
  exporter(s, [](const auto& p) { return io::wplText(p, io::Firmware::ArduPilot).size(); });
}
void BM_Litchi250(benchmark::State& s) {
  exporter(s, [](const auto& p) { return io::litchiCsvParts(p).size(); });
}
void BM_Kml250(benchmark::State& s) {
  exporter(s, [](const auto& p) { return io::kmlText(p).size(); });
}
void BM_GeoJson250(benchmark::State& s) {
  exporter(s, [](const auto& p) { return io::geoJsonText(p).size(); });
}
void BM_WpmlKmz250(benchmark::State& s) {
  exporter(s, [](const auto& p) { return io::wpmlKmz(p).size(); });
}
BENCHMARK(BM_QgcPlan250)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Wpl250)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Litchi250)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Kml250)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GeoJson250)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WpmlKmz250)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
