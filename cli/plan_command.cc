// `vantage plan`: the pre-flight mission. Without a prior, an initial survey on the first hull
// over the (all-unknown) box; with a prior (a mesh, an OctoMap .bt/.ot or a saved Vantage map), a
// simulated exploration on it. Writes every waypoint format, plan.json and run.yaml.

#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include <octomap/OcTree.h>

#include "cli/commands.h"
#include "cli/sim_setup.h"
#include "cli/replan_support.h"
#include "cli/simulation_run.h"
#include "core/error.h"
#include "core/flight_area.h"
#include "io/atomic_file.h"
#include "io/geodetic.h"
#include "io/map_io.h"
#include "io/scene.h"
#include "io/sim_sensor.h"
#include "mission/explorer.h"
#include "mission/survey.h"

namespace vantage::cli {

namespace {


bool exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

// Appends an axis-aligned cube (12 triangles).
void addCube(TriangleMesh& mesh, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const int base = static_cast<int>(mesh.vertices_m.size());
  for (int k = 0; k < 8; ++k)
    mesh.vertices_m.emplace_back(static_cast<float>((k & 1) ? hi.x() : lo.x()),
                                 static_cast<float>((k & 2) ? hi.y() : lo.y()),
                                 static_cast<float>((k & 4) ? hi.z() : lo.z()));
  static const int faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6},
                                   {0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7},
                                   {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& f : faces) mesh.triangles.emplace_back(base + f[0], base + f[1], base + f[2]);
}

io::Scene sceneFromMesh(TriangleMesh mesh, const std::string& name) {
  if (mesh.triangles.empty())
    throw InputError(name + ": the prior has no occupied voxel to simulate on");
  io::Scene s;
  s.name = name;
  s.mesh = std::move(mesh);
  s.mesh_bounds.min_m = s.mesh.boundsMin().cast<double>();
  s.mesh_bounds.max_m = s.mesh.boundsMax().cast<double>();
  s.default_box.min_m = s.mesh_bounds.min_m - Eigen::Vector3d(2.0, 2.0, 0.0);
  s.default_box.max_m = s.mesh_bounds.max_m + Eigen::Vector3d(2.0, 2.0, 2.0);
  s.default_box.min_m.z() = std::min(0.0, s.mesh_bounds.min_m.z());
  return s;
}

// The occupied voxels of a saved Vantage map as cubes (the ground layer left out: the simulated
// sensor has its own ground plane).
io::Scene sceneFromMap(const std::string& path) {
  const VoxelGrid grid = io::loadMap(path);
  TriangleMesh mesh;
  const double h = 0.5 * grid.voxelSize();
  for (std::int64_t i = 0; i < grid.size(); ++i) {
    if (grid.state(i) != VoxelState::Occupied || grid.isGround(i)) continue;
    const Eigen::Vector3d c = grid.center(i);
    addCube(mesh, c.array() - h, c.array() + h);
  }
  return sceneFromMesh(std::move(mesh), path);
}

// The occupied leaves of an OctoMap file as cubes (leaves below one voxel above z = 0 left out).
io::Scene sceneFromOctoMap(const std::string& path) {
  std::unique_ptr<octomap::OcTree> tree;
  if (io::hasSuffix(path, ".bt")) {
    tree = std::make_unique<octomap::OcTree>(0.1);
    if (!tree->readBinary(path))
      throw InputError(path + ": not a readable OctoMap binary (.bt) file");
  } else {
    std::unique_ptr<octomap::AbstractOcTree> t(octomap::AbstractOcTree::read(path));
    auto* oc = dynamic_cast<octomap::OcTree*>(t.get());
    if (!oc) throw InputError(path + ": not a readable OctoMap OcTree (.ot) file");
    t.release();
    tree.reset(oc);
  }
  TriangleMesh mesh;
  const double res = tree->getResolution();
  for (auto it = tree->begin_leafs(); it != tree->end_leafs(); ++it) {
    if (!tree->isNodeOccupied(*it)) continue;
    const double half = 0.5 * it.getSize();
    const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
    if (c.z() + half <= res + 1e-9) continue;  // the ground layer
    addCube(mesh, c.array() - half, c.array() + half);
  }
  return sceneFromMesh(std::move(mesh), path);
}

bool isVantageMap(const std::string& path) {
  return io::hasSuffix(path, ".vmap") || (io::hasSuffix(path, ".ot") && exists(io::mapStem(path) + ".vmap")) ||
         (!exists(path) && exists(path + ".vmap"));
}
bool isOctoMapFile(const std::string& path) { return io::hasSuffix(path, ".bt") || io::hasSuffix(path, ".ot"); }
bool isMapPrior(const std::string& path) { return isVantageMap(path) || isOctoMapFile(path); }

io::Scene loadPrior(const std::string& path, const io::MeshPlacement& mesh) {
  if (isVantageMap(path)) return sceneFromMap(path);
  if (isOctoMapFile(path)) return sceneFromOctoMap(path);
  return io::loadScene(path, mesh);  // a mesh file or a bundled scene name
}

// InputError unless the georeferenced prior lies within the mission's reach of home (half the
// distance flown in the time limit): a wrong zone, offset or home puts it kilometres away.
void checkPriorReach(const io::Scene& prior, const mission::Config& c, const std::string& path) {
  const Eigen::Vector2d home = c.mission.start_m.head<2>();
  const Eigen::Vector2d nearest =
      home.cwiseMax(prior.mesh_bounds.min_m.head<2>()).cwiseMin(prior.mesh_bounds.max_m.head<2>());
  const double distance_m = (nearest - home).norm();
  const double reach_m = 0.5 * c.mission.cruise_speed_mps * c.mission.time_limit_s;
  if (distance_m > reach_m)
    throw InputError(path + ": the georeferenced prior lies " + formatValue(std::round(distance_m)) +
                     " m from home, beyond the mission's reach (mission.cruise_speed_mps * "
                     "mission.time_limit_s / 2 = " + formatValue(std::round(reach_m)) +
                     " m): check --prior-utm, --prior-offset and the home point");
}

void printPlanSummary(const mission::MissionPlan& plan, const std::string& dir,
                      const std::string& what) {
  int views = 0;
  double min_margin = plan.time_limit_s;
  for (const auto& w : plan.waypoints) {
    views += w.kind == mission::WaypointKind::View ? 1 : 0;
    min_margin = std::min(min_margin, w.margin_s);
  }
  const double duration = plan.waypoints.empty() ? 0.0 : plan.waypoints.back().eta_s;
  const double distance = plan.waypoints.empty() ? 0.0 : plan.waypoints.back().distance_m;
  char line[512];
  std::snprintf(
      line, sizeof line,
      "%s\nwaypoints: %zu (%d views)   predicted duration: %.1f s of %.0f s   distance: %.1f m\n"
      "margin: %.1f s at landing, %.1f s at least   t_critical: %.1f s\n",
      what.c_str(), plan.waypoints.size(), views, duration, plan.time_limit_s, distance,
      plan.time_limit_s - duration, min_margin, plan.t_critical_s);
  std::cout
      << line << "outputs: " << dir
      << "/ (mission.plan, mission.waypoints, mission_litchi*.csv, mission.kml, mission.geojson, "
         "mission.kmz, timeline.csv, plan.json, run.yaml, report.html; camera poses for "
         "photogrammetry: geo.txt, colmap_images.txt, colmap_positions.txt, camera_poses.csv)\n";
}

}  // namespace

Command addPlanCommand(CLI::App& app) {
  struct Flags {
    std::string mission_file, prior, prior_utm, prior_offset, out, firmware = "px4";
    std::optional<int> views;
    int threads = 0;
    bool quiet = false;
    MeshFlags mesh;
  };
  auto flags = std::make_shared<Flags>();
  CLI::App* sub = app.add_subcommand(
      "plan",
      "Pre-flight planning. Without --prior: an initial survey, candidate views on the first hull\n"
      "around the (still unknown) box, flown in altitude bands by azimuth around the box centre\n"
      "from take-off, cut so that the vehicle is home within the time limit (mission.time_limit_s\n"
      "minus mission.reserve_s). With --prior: the whole exploration simulated on the prior.\n"
      "Writes every waypoint format (see 'vantage export'), plan.json, run.yaml and report.html\n"
      "(the page with the 3-D view, docs/report.md) into --out.");
  sub->add_option(
      "--mission", flags->mission_file,
      "mission file (YAML, see 'vantage config --print-defaults'); required: it must give home: "
      "(latitude_deg, longitude_deg, altitude_amsl_m), the start point's WGS84 position");
  sub->add_option(
      "--prior", flags->prior,
      "what is known of the structure: a mesh (PLY/OBJ/STL/glTF/COLLADA/FBX/3DS or a bundled scene name), an "
      "OctoMap .bt/.ot, or a saved Vantage map (.ot + .vmap). Without a box in the mission "
      "file the box is the prior's extents + 2 m on every side and above");
  sub->add_option("--mesh-up", flags->mesh.up,
                  "up axis of a mesh prior: z, or y (most OBJ exports; glTF, COLLADA and FBX are read z up); the prior is in the "
                  "mission's frame (ENU metres, the home point at mission.start_m) and is never moved, "
                  "unless georeferenced (--prior-utm)")
      ->capture_default_str();
  sub->add_option("--mesh-scale", flags->mesh.scale, "metres per unit of a mesh prior (0.01 for cm)")
      ->capture_default_str();
  sub->add_option("--prior-utm", flags->prior_utm,
                  "the mesh prior is georeferenced in this UTM zone of WGS84 (32N, 33S or EPSG:32632): "
                  "x easting, y northing, z height in the home altitude's datum (AMSL); it is converted "
                  "to the mission's frame, and without mission.start_m in the mission file the vehicle "
                  "starts at the home point");
  sub->add_option("--prior-offset", flags->prior_offset,
                  "E,N,H metres added to the prior's coordinates before --prior-utm (the offset a "
                  "photogrammetry export stores beside a shifted model)");
  sub->add_option("--out", flags->out, "output folder (created; replaced as a whole set: a failure leaves the previous set)")
      ->required();
  sub->add_option("--views", flags->views, "viewpoint budget (mission.max_views)");
  sub->add_option("--firmware", flags->firmware,
                  "px4 | ardupilot (for mission.plan and mission.waypoints)")
      ->capture_default_str();
  sub->add_option("--threads", flags->threads, "scoring threads with --prior (default: all cores)");
  sub->add_flag("--quiet,-q", flags->quiet, "no progress display (with --prior)");
  Command command;
  command.app = sub;
  command.run = [flags]() {
    const io::Firmware firmware = io::parseFirmware(flags->firmware, "--firmware");
    std::optional<io::Scene> scene;
    std::string prior_frame;  // " (from UTM 32N)" for a georeferenced prior
    PriorBox prior;
    if (flags->prior.empty() && !(flags->prior_utm.empty() && flags->prior_offset.empty()))
      throw ConfigError("--prior-utm", "--prior-utm and --prior-offset need a mesh --prior");
    if (!flags->prior_offset.empty() && flags->prior_utm.empty())
      throw ConfigError("--prior-offset", "--prior-offset applies with --prior-utm only");
    if (!flags->prior.empty()) {
      prior = [&](mission::Config& config, bool& start_given) -> std::optional<Box> {
        MeshFlags mesh = flags->mesh;
        mesh.frame = "file";  // a prior is in the mission's frame: never moved
        io::MeshPlacement placement = meshPlacement(mesh);
        const bool georeferenced = !flags->prior_utm.empty();
        if (georeferenced) {
          if (isMapPrior(flags->prior))
            throw ConfigError("--prior-utm", "--prior-utm applies to a mesh prior; " + flags->prior +
                                                 " is a map, already in the mission's frame");
          const io::UtmZone zone = io::parseUtmZone(flags->prior_utm, "--prior-utm");
          prior_frame = " (from UTM " + zone.name() + ")";
          Eigen::Vector3d offset = Eigen::Vector3d::Zero();
          if (!flags->prior_offset.empty()) {
            const std::vector<double> o = parseNumbers(flags->prior_offset, "--prior-offset", 3);
            offset = Eigen::Vector3d(o[0], o[1], o[2]);
          }
          if (!start_given) {  // the vehicle takes off at the home point
            config.mission.start_m = Eigen::Vector3d::Zero();
            start_given = true;
          }
          placement.to_world = io::utmToWorld(io::GeodeticFrame(config.home), zone, offset,
                                              config.mission.start_m.head<2>(), flags->prior);
        }
        scene = loadPrior(flags->prior, placement);
        if (georeferenced) checkPriorReach(*scene, config, flags->prior);
        return scene->default_box;
      };
    }
    MissionSetup setup = loadMission(flags->mission_file, prior, "for plan", flags->prior.empty());
    if (flags->views) {
      setup.config.mission.max_views = *flags->views;
      setup.config.validate();
    }
    const mission::Config& config = setup.config;
    if (scene) warnAboutTheBox(*scene, config);
    mission::MissionPlan plan;
    std::string what;
    std::optional<VoxelGrid> unknown_map;       // the survey's: the box, all unknown
    std::optional<io::SimulatedSensor> sensor;  // with a prior (the explorer keeps a reference)
    std::optional<mission::Explorer> explorer;
    PlanReport report;
    if (!scene) {
      std::string end_reason;
      plan = mission::initialSurvey(config, setup.polygon_m, &end_reason);
      what = "initial survey on the first hull (no prior): " + end_reason;
      unknown_map.emplace(config.mission.box, config.map);
      report.map = &*unknown_map;
      report.map_name = "the box, all unknown (no prior)";
    } else {
      sensor.emplace(scene->mesh, config.camera, config.mission.seed);
      io::checkStartOutsideScene(sensor->renderer(), config.mission.start_m);
      explorer.emplace(config, *sensor, mission::SurfaceTruth{}, flags->threads);
      explorer->setGeofence(setup.polygon_m);
      const bool tty = ::isatty(STDERR_FILENO);
      const mission::MissionResult r = explorer->run([&](const mission::Progress& p) {
        if (!flags->quiet) printProgress(p, "", tty);
      });
      if (!flags->quiet && tty) std::fprintf(stderr, "\n");
      report.map = &explorer->map();
      report.map_name = "the map the simulation on the prior ends with";
      report.candidates = io::missionCandidates(r);
      plan = r.plan;
      if (setup.polygon_m.size() >= 3) plan.geofence_m = setup.polygon_m;
      what = std::string("exploration simulated on the prior ") + flags->prior + prior_frame + ": " +
             mission::statusName(r.status) + " (" + r.reason + ")";
    }
    const io::ReportWritten page = writePlanOutputs(plan, config, flags->out, firmware, report);
    printPlanSummary(plan, flags->out, what);
    std::cout << "report: " << page.html_path << " (open it in a browser)\n";
    warnReport(page);
    if (setup.polygon_m.size() >= 3) {  // a last check: the Explorer plans inside the polygon
      FlightArea area;
      area.polygon_m = setup.polygon_m;
      int outside = 0;
      for (const auto& w : plan.waypoints)
        outside += area.containsXY(w.position_m.head<2>()) ? 0 : 1;
      if (outside > 0)
        std::cerr
            << "vantage: warning: " << outside
            << " waypoint(s) lie outside the flight area polygon: check the plan before flying\n";
    }
    return 0;
  };
  return command;
}

}  // namespace vantage::cli
