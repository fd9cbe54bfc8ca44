#include "cli/sim_setup.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/camera.h"
#include "core/check.h"
#include "core/error.h"
#include "io/atomic_file.h"
#include "io/config_io.h"
#include "mission/site.h"

namespace vantage::cli {

std::vector<double> parseNumbers(const std::string& text, const std::string& flag, std::size_t count) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      std::size_t used = 0;
      out.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw ConfigError(flag, flag + " = \"" + text + "\": \"" + item + "\" is not a number");
    }
  }
  if (out.size() != count)
    throw ConfigError(flag, flag + " = \"" + text + "\": must be " + std::to_string(count) +
                                " comma-separated numbers");
  return out;
}

void addMeshFlags(CLI::App* sub, MeshFlags& f) {
  sub->add_option("--mesh-up", f.up, "Up axis of a PLY, OBJ or STL file: z, or y (most OBJ exports); "
                                     "y turns the mesh +90 deg about x (glTF, COLLADA and FBX "
                                     "state theirs and are read z up: leave z)")
      ->capture_default_str();
  sub->add_option("--mesh-scale", f.scale, "Metres per unit of a mesh file (0.01 for cm, 0.001 for mm)")
      ->capture_default_str();
  sub->add_option("--mesh-frame", f.frame,
                  "ground: a mesh file is moved so that its lowest point is on the simulated ground "
                  "(z = 0) and its x-y centre at the origin, like the bundled scenes; file: its "
                  "coordinates as they are (the ground is the file's z = 0). --box, --start and the "
                  "outputs are in the resulting frame (scene.json records the move)")
      ->capture_default_str();
}

io::MeshPlacement meshPlacement(const MeshFlags& f) {
  io::MeshPlacement p;
  if (f.up == "y" || f.up == "Y") {
    p.up = io::MeshPlacement::Up::Y;
  } else if (f.up != "z" && f.up != "Z") {
    throw ConfigError("--mesh-up", "--mesh-up = \"" + f.up + "\": must be z or y");
  }
  p.scale = f.scale;
  p.validate("--mesh-scale");
  if (f.frame != "ground" && f.frame != "file")
    throw ConfigError("--mesh-frame", "--mesh-frame = \"" + f.frame + "\": must be ground or file");
  p.on_ground = f.frame == "ground";
  return p;
}

namespace {
// v rounded to 0.01, never -0 (a move of -1e-6 m prints +0.00).
double cents(double v) { return std::round(v * 100.0) / 100.0 + 0.0; }
}  // namespace

std::string placementNote(const io::Scene& s) {
  if (s.bundled) return "";
  const io::MeshPlacement& p = s.placement;
  const bool moved = !s.moved_by_m.isZero(0.0);
  if (!moved && p.up == io::MeshPlacement::Up::Z && p.scale == 1.0) return "";
  std::vector<std::string> what;
  if (p.scale != 1.0) what.push_back("scaled by " + formatValue(p.scale));
  if (p.up == io::MeshPlacement::Up::Y) what.push_back("turned from y up to z up");
  if (moved) {
    char line[256];
    std::snprintf(line, sizeof line,
                  "moved by (%+.2f, %+.2f, %+.2f) m so that its lowest point is on the ground (z = 0) and "
                  "its x-y centre at the origin",
                  cents(s.moved_by_m.x()), cents(s.moved_by_m.y()), cents(s.moved_by_m.z()));
    what.push_back(line);
  }
  std::string text = "scene " + s.name + ":";
  for (std::size_t i = 0; i < what.size(); ++i) text += (i ? ", " : " ") + what[i];
  return text + ". --box, --start and every output are in this frame (scene.json" +
         (moved ? "; --mesh-frame file keeps the file's coordinates)" : ")");
}

void writeSceneJson(const io::Scene& s, const std::string& path) {
  nlohmann::ordered_json j;
  auto arr = [](const Eigen::Vector3d& v) { return nlohmann::ordered_json::array({v.x(), v.y(), v.z()}); };
  j["scene"] = s.name;
  j["bundled"] = s.bundled;
  j["mesh_up"] = io::meshUpName(s.placement.up);
  j["mesh_scale"] = s.placement.scale;
  j["mesh_frame"] = s.bundled || s.placement.on_ground ? "ground" : "file";
  j["moved_by_m"] = arr(s.moved_by_m);
  j["mesh_bounds_min_m"] = arr(s.mesh_bounds.min_m);
  j["mesh_bounds_max_m"] = arr(s.mesh_bounds.max_m);
  j["triangles"] = s.mesh.triangles.size();
  io::writeFileAtomic(path, j.dump(2) + "\n");
}

void addSimFlags(CLI::App* sub, SimArgs& a, bool with_method_and_start) {
  sub->add_option("--scene", a.scene, "Bundled scene name (see 'vantage scenes') or a PLY/OBJ/STL/glTF/COLLADA/FBX/3DS mesh file")
      ->required();
  addMeshFlags(sub, a.mesh);
  sub->add_option("--config", a.config_file, "Mission file (YAML); flags below override it");
  sub->add_option("--box", a.box, "Exploration box xmin,ymin,zmin,xmax,ymax,zmax in metres "
                                  "(default: the scene's extents + 2 m on every side and above)")
      ->delimiter(',')
      ->expected(6);
  if (with_method_and_start) {
    sub->add_option("--start", a.start, "Start point x,y on the ground in metres (default: "
                                        "south of the box centre, one hull offset outside the box)")
        ->delimiter(',')
        ->expected(2);
    sub->add_option("--method", a.method, "Gain model: expected_uncertainty (the paper's), "
                                          "proximity_count, vasquez_gomez, occlusion_aware, "
                                          "unobserved_voxel, rear_side_voxel, rear_side_entropy, "
                                          "average_entropy");
  }
  sub->add_option("--time-limit", a.time_limit_s, "Time limit t_max in seconds (mission.time_limit_s)");
  sub->add_option("--cruise-speed", a.cruise_speed_mps,
                  "Horizontal cruise speed in m/s (mission.cruise_speed_mps; default 5, compare: 1, MODEL's)");
  sub->add_option("--climb-speed", a.climb_speed_mps,
                  "Largest climb rate in m/s (mission.climb_speed_mps; default 2.5; 0 and compare: legs at "
                  "the cruise speed along their 3-D length, MODEL's)");
  sub->add_option("--descent-speed", a.descent_speed_mps,
                  "Largest descent rate in m/s (mission.descent_speed_mps; default 1.5; 0 and compare: "
                  "as --climb-speed)");
  sub->add_option("--views", a.views, "Viewpoint budget (mission.max_views)");
  sub->add_option("--seed", a.seed, "Random seed: the same seed repeats the same run (mission.seed)");
  sub->add_option("--size", a.image_size_px, "Simulated depth image size in pixels (camera.render_image_size_px)");
  sub->add_option("--frame-rate", a.frame_rate_hz, "Frames integrated per second of flight (camera.frame_rate_hz)");
  sub->add_option("--candidates", a.candidates, "Candidates per decision (candidates.count)");
  sub->add_option("--rays", a.rays, "Rays per axis of a predicted frame (gain.rays_per_axis)");
  if (with_method_and_start) {  // compare fixes these to the paper's protocol (MODEL 10)
    sub->add_flag("--no-return-guarantee", a.no_return_guarantee,
                  "Do not drop candidates from which home is out of time (the paper's setting)");
    sub->add_flag("--no-time-cost", a.no_time_cost, "Disable the time-dependent cost of Eq. (17)");
    sub->add_flag("--utility-stop", a.utility_stop,
                  "End when no candidate has U > 0 (mission.stop_on_nonpositive_utility; default: "
                  "always fly to argmax U, paper Eq. 5)");
  }
  if (with_method_and_start)  // compare runs each run on one thread (its --jobs)
    sub->add_option(
        "--threads", a.threads,
        "Scoring threads (default: all cores); with more than one, the simulated flight "
        "also renders its next frames on a second thread (the same frames)");
  sub->add_option("--out", a.out, "Output folder (created; replaced as a whole set at the end: a failure or a kill leaves the previous set)")->required();
}

Eigen::Vector3d defaultStart(const Box& box, double hull_offset_m) {
  return {box.center().x(), box.min_m.y() - hull_offset_m, 0.0};
}

std::vector<Eigen::Vector3d> circleStarts(const Box& box, double hull_offset_m, int n) {
  const Eigen::Vector2d c = box.center().head<2>();
  const double radius = 0.5 * box.size().head<2>().norm() + hull_offset_m;
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < n; ++i) {
    const double a = -0.5 * kPi + 2.0 * kPi * i / n;
    out.emplace_back(c.x() + radius * std::cos(a), c.y() + radius * std::sin(a), 0.0);
  }
  return out;
}

void warnAboutTheBox(const io::Scene& scene, const mission::Config& config) {
  for (const std::string& note :
       {mission::structureBeyondBoxNote(scene.mesh_bounds, config.mission.box, config.map.voxel_size_m),
        mission::boxAboveStructureNote(std::min(scene.mesh_bounds.max_m.z(), config.mission.box.max_m.z()), config)})
    if (!note.empty()) std::fprintf(stderr, "%s\n", note.c_str());
}

mission::Config effectiveConfig(const SimArgs& a, const io::Scene& scene, mission::Config c) {
  std::string text;
  const std::string name = a.config_file == "-" ? "<stdin>" : a.config_file;
  bool box_from_file = false, start_from_file = false;
  if (!a.config_file.empty()) {
    text = io::readFile(a.config_file);
    const auto keys = io::overlayConfig(c, text, name);
    box_from_file = keys.count("mission.box_min_m") + keys.count("mission.box_max_m") > 0;
    start_from_file = keys.count("mission.start_m") > 0;
  }
  if (!a.box.empty()) {
    c.mission.box.min_m = Eigen::Vector3d(a.box[0], a.box[1], a.box[2]);
    c.mission.box.max_m = Eigen::Vector3d(a.box[3], a.box[4], a.box[5]);
  } else if (!box_from_file) {
    c.mission.box = scene.default_box;
  }
  if (!a.start.empty()) {
    c.mission.start_m = Eigen::Vector3d(a.start[0], a.start[1], 0.0);
  } else if (!start_from_file) {
    c.mission.start_m = defaultStart(c.mission.box, c.hull.offset_m);
  }
  if (a.time_limit_s) c.mission.time_limit_s = *a.time_limit_s;
  if (a.cruise_speed_mps) c.mission.cruise_speed_mps = *a.cruise_speed_mps;
  if (a.climb_speed_mps) c.mission.climb_speed_mps = *a.climb_speed_mps;
  if (a.descent_speed_mps) c.mission.descent_speed_mps = *a.descent_speed_mps;
  if (a.views) c.mission.max_views = *a.views;
  if (a.method) c.gain.model = *a.method;
  if (a.seed) c.mission.seed = *a.seed;
  if (a.image_size_px) c.camera.render_image_size_px = *a.image_size_px;
  if (a.frame_rate_hz) c.camera.frame_rate_hz = *a.frame_rate_hz;
  if (a.candidates) c.candidates.count = *a.candidates;
  if (a.rays) c.gain.rays_per_axis = *a.rays;
  if (a.no_return_guarantee) c.mission.return_guarantee = false;
  if (a.no_time_cost) c.mission.time_cost = false;
  if (a.utility_stop) c.mission.stop_on_nonpositive_utility = true;
  io::validateConfig(c, a.config_file.empty() ? "" : name, text);
  return c;
}

Box parseBox(const std::vector<double>& v) {
  bool finite = v.size() == 6;
  for (double x : v) finite = finite && std::isfinite(x);
  if (!finite) {
    std::ostringstream text;
    for (std::size_t i = 0; i < v.size(); ++i) text << (i ? "," : "") << v[i];
    throw ConfigError("--box", "--box = \"" + text.str() +
                                   "\": must be six finite numbers xmin,ymin,zmin,xmax,ymax,zmax");
  }
  Box box;
  box.min_m = {v[0], v[1], v[2]};
  box.max_m = {v[3], v[4], v[5]};
  box.validate("--box");
  return box;
}

}  // namespace vantage::cli
