#include "cli/simulation_run.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <ostream>
#include <thread>

#include "io/atomic_file.h"
#include "io/config_io.h"
#include "io/export_all.h"
#include "io/map_io.h"
#include "io/output_folder.h"
#include "io/plan_io.h"
#include "io/report.h"
#include "io/sim_sensor.h"
#include "io/visible_surface.h"

namespace vantage::cli {

namespace {

// Smallest distance from the flown path to the scene mesh (not the map), checked at every
// frame and between frames every 0.1 m.
double minClearanceToMesh(const io::DepthRenderer& renderer, const mission::MissionResult& r,
                          double ignore_below_m) {
  double best = std::numeric_limits<double>::infinity();
  const auto& tr = r.trajectory;
  for (std::size_t i = 0; i < tr.size(); ++i) {
    const Eigen::Vector3d a = tr[i].pose.position_m;
    const Eigen::Vector3d b = i + 1 < tr.size() ? tr[i + 1].pose.position_m : a;
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.1)));
    for (int k = 0; k < steps; ++k) {
      const Eigen::Vector3d p = a + (b - a) * (static_cast<double>(k) / steps);
      if (p.z() < ignore_below_m) continue;  // take-off and landing at the start
      best = std::min(best, renderer.distanceToMesh(p));
    }
  }
  return best;
}

}  // namespace

void printProgress(const mission::Progress& p, const std::string& label, bool tty) {
  std::fprintf(stderr, "%s%sview %3d/%d  uncertainty %.4f  decision %6.3f s  mission %7.1f s  left %7.1f s%s",
               tty ? "\r" : "", label.c_str(), p.view, p.max_views, p.global_uncertainty, p.decision_wall_s,
               p.mission_time_s, p.time_limit_s - p.mission_time_s, tty ? "   " : "\n");
  std::fflush(stderr);
}

SimulationOutcome runSimulation(const mission::Config& config, const io::Scene& scene,
                                const std::string& out_dir, int threads, bool progress,
                                const std::string& label,
                                const std::function<void(const mission::Progress&)>& on_view,
                                bool report) {
  io::SimulatedSensor sensor(scene.mesh, config.camera, config.mission.seed);
  // The flight's frames rendered while the one before is integrated, with a second core (threads
  // 0: all cores).
  sensor.setRenderAhead(threads > 1 || (threads <= 0 && std::thread::hardware_concurrency() > 1));
  io::checkStartOutsideScene(sensor.renderer(), config.mission.start_m);
  io::OutputFolder folder(out_dir);  // the whole set at the end, or the previous one
  const std::string& dir = folder.path();
  io::writeConfig(config, dir + "/run.yaml");
  writeSceneJson(scene, dir + "/scene.json");
  const VoxelGrid truth_grid(config.mission.box, config.map);
  if (progress) std::fprintf(stderr, "%sground truth: the surface a camera of the flight envelope can see ...\n", label.c_str());
  io::VisibleSurfaceOptions visible;
  visible.threads = threads;
  io::VisibleSurface seen = io::visibleSurfaceVoxels(scene.mesh, truth_grid, config, visible);
  mission::SurfaceTruth truth;
  truth.all = std::move(seen.truth);
  truth.visible = std::move(seen.voxels);
  mission::Explorer explorer(config, sensor, std::move(truth), threads);

  const bool tty = ::isatty(STDERR_FILENO);
  auto show = [&](const mission::Progress& p) {
    if (on_view) on_view(p);
    if (progress) printProgress(p, label, tty);
  };
  SimulationOutcome out;
  out.config = config;
  out.out_dir = out_dir;
  out.result = explorer.run(show);
  if (progress && tty) std::fprintf(stderr, "\n");
  out.min_clearance_to_mesh_m =
      minClearanceToMesh(sensor.renderer(), out.result, config.mission.min_altitude_m);

  io::writeMissionReport(out.result, mission::statusName(out.result.status), explorer.map(),
                         out.min_clearance_to_mesh_m, dir);
  if (const std::string warning = io::saveMap(explorer.map(), dir + "/map"); !warning.empty())
    throw InputError(warning);  // the output set must be whole
  io::writeOctreeBinary(explorer.map(), dir + "/map.bt");
  io::exportAll(out.result.plan, dir + "/mission", io::Firmware::Px4);
  io::savePlan(out.result.plan, dir + "/mission");  // for export --plan and the report
  io::writeFileAtomic(dir + "/candidates.csv",
                      io::candidatesCsv(io::missionCandidates(out.result)));
  if (report) {
    io::ReportOptions page;
    page.map = &explorer.map();
    page.map_name = "map.vmap";
    page.shown_dir = out_dir;
    out.report = io::writeReport(dir, page);
    out.report.html_path = out_dir + "/report.html";
  }
  folder.commit();
  return out;
}

SimulationOutcome runSimulation(const SimArgs& args, bool progress) {
  const io::Scene scene = io::loadScene(args.scene, meshPlacement(args.mesh));
  const std::string note = placementNote(scene);
  if (progress && !note.empty()) std::fprintf(stderr, "%s\n", note.c_str());
  const mission::Config config = effectiveConfig(args, scene);
  warnAboutTheBox(scene, config);
  return runSimulation(config, scene, args.out, args.threads, progress);
}

void printSummary(const SimulationOutcome& o, std::ostream& out) {
  const auto& r = o.result;
  char line[512];
  std::snprintf(line, sizeof line,
                "status: %s (%s)\nviews: %zu   mission time: %.1f s of %.0f s   path: %.1f m   landed: %s"
                "   return: %s   t_critical: %.1f s\n",
                mission::statusName(r.status), r.reason.c_str(), r.views.size(), r.mission_time_s,
                o.config.mission.time_limit_s, r.path_length_m, r.landed ? "yes" : "no",
                mission::returnTriggerName(r.return_trigger), r.t_critical_s);
  out << line;
  if (!r.views.empty()) {
    const auto& v = r.views.back();
    std::vector<double> d;
    for (const auto& x : r.views) d.push_back(x.decision_wall_s);
    std::snprintf(line, sizeof line,
                  "global uncertainty: %.4f (outside the building: %.4f)   explored voxels: %lld\n"
                  "visible surface observed: %.1f %%  "
                  "(sigma <= 0.1 m: %.1f %%)   all surface observed: %.1f %%\ndecision time: median %.3f s   "
                  "min clearance to the mesh: %.2f m\n",
                  v.global_uncertainty, v.global_uncertainty_outside,
                  static_cast<long long>(v.explored_voxels),
                  100.0 * v.surface_observed_frac, 100.0 * v.surface_good_frac,
                  100.0 * v.surface_observed_all_frac, io::percentile(d, 50.0),
                  o.min_clearance_to_mesh_m);
    out << line;
  }
  out << "outputs: " << o.out_dir << "/ (summary.json, metrics.csv, plots *.svg, mission/)\n";
  if (!o.report.kind.empty())
    out << "report: " << o.report.html_path << " (open it in a browser)\n";
}

}  // namespace vantage::cli
