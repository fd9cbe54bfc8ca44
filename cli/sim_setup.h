#pragma once
// What `simulate` and `compare` share: the scene, box, start and configuration flags.

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "io/scene.h"
#include "mission/config.h"

namespace vantage::cli {

// How a mesh file given as a scene is placed in the world (io::MeshPlacement).
struct MeshFlags {
  std::string up = "z";         // --mesh-up z|y
  double scale = 1.0;           // --mesh-scale
  std::string frame = "ground";  // --mesh-frame ground|file
};
// Registers --mesh-up, --mesh-scale and --mesh-frame on `sub`.
void addMeshFlags(CLI::App* sub, MeshFlags& flags);
// ConfigError naming the flag for a bad value.
io::MeshPlacement meshPlacement(const MeshFlags& flags);
// One line for the operator on how a mesh file was placed; empty when the scene is as stored.
std::string placementNote(const io::Scene& scene);
// scene.json: the scene's name, placement, the translation it added and the mesh bounds.
void writeSceneJson(const io::Scene& scene, const std::string& path);

struct SimArgs {
  std::string scene;        // bundled name or mesh file
  MeshFlags mesh;
  std::string config_file;  // optional mission.yaml
  std::vector<double> box;  // xmin,ymin,zmin,xmax,ymax,zmax
  std::vector<double> start;  // x,y
  std::optional<double> time_limit_s;
  std::optional<double> cruise_speed_mps;
  std::optional<double> climb_speed_mps;
  std::optional<double> descent_speed_mps;
  std::optional<int> views;
  std::optional<std::string> method;
  std::optional<std::uint64_t> seed;
  std::optional<int> image_size_px;
  std::optional<double> frame_rate_hz;
  std::optional<int> candidates;
  std::optional<int> rays;
  bool no_return_guarantee = false;
  bool no_time_cost = false;
  bool utility_stop = false;
  int threads = 0;
  std::string out;
};

// Registers the flags shared by simulate and compare on `sub`.
void addSimFlags(CLI::App* sub, SimArgs& args, bool with_method_and_start);

// The effective configuration: `defaults`, then --config, then the flags; the box defaults to the
// scene's (bundled suggestion, else mesh bounds + 2 m on every side and above) and the start to
// defaultStart(). Validated (ConfigError).
mission::Config effectiveConfig(const SimArgs& args, const io::Scene& scene, mission::Config defaults = {});

// Prints mission::structureBeyondBoxNote's warning to stderr when the scene reaches beyond the
// mission's box, and mission::boxAboveStructureNote's when the box's top is too far above it.
void warnAboutTheBox(const io::Scene& scene, const mission::Config& config);

// --box's six numbers xmin,ymin,zmin,xmax,ymax,zmax as a box; ConfigError naming --box when they
// are not six finite numbers or not a valid box.
Box parseBox(const std::vector<double>& v);

// The documented default start: on the ground, south of the box centre, one hull offset outside
// the box: (centre x, min y - hull offset, 0).
Eigen::Vector3d defaultStart(const Box& box, double hull_offset_m);

// Starts for the paper's protocol: n points equally spaced on a circle on the ground around the
// box (radius: half the box diagonal in x-y plus the hull offset), the first one south.
std::vector<Eigen::Vector3d> circleStarts(const Box& box, double hull_offset_m, int n);

// Parses "a,b,c" lists given as one CLI11 value.
std::vector<double> parseNumbers(const std::string& text, const std::string& flag, std::size_t count);

}  // namespace vantage::cli
