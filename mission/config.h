#pragma once
// Everything a run is configured by: one options struct per component, grouped by section.
// io/config_io.h reads and writes it as YAML (mission.yaml, run.yaml).

#include <algorithm>
#include <string>

#include "core/camera.h"
#include "core/cost_options.h"
#include "core/gain_options.h"
#include "core/voxel_grid.h"
#include "geometry/geometry_options.h"
#include "mission/mission_options.h"

namespace vantage::mission {

// The flight area (geofence) as a lat/lon polygon (added by the replan helper). When a polygon
// is given and the mission file sets no box, the box is the polygon's bounding rectangle, inset
// in x and y by hull.offset_m + candidates.clearance_m + 1 m (so the hull fits inside), from
// min_height_m to max_height_m above home. The polygon's own checks (self-intersection, home
// inside) need the geodetic frame and are done by the commands (cli/replan_support.h).
struct AreaOptions {
  std::string polygon_file;    // KML, KMZ, GeoJSON, QGroundControl .plan or Mission Planner .poly; "" = none
  std::string polygon_latlon;  // inline "lat,lon; lat,lon; ..." ; "" = none
  double min_height_m = 0.0;   // box floor above home when the box comes from the polygon
  double max_height_m = 30.0;  // box top above home when the box comes from the polygon

  void validate() const {
    requireNonNegative("area.min_height_m", min_height_m);
    requireAtMost("area.min_height_m", min_height_m, MissionOptions::kMaxHeightM,
                  "m (10 km above home)");
    requirePositive("area.max_height_m", max_height_m);
    requireAtMost("area.max_height_m", max_height_m, MissionOptions::kMaxHeightM,
                  "m (10 km above home)");
    if (!(max_height_m > min_height_m))
      failOption("area.max_height_m", max_height_m,
                 "must be > area.min_height_m (" + formatValue(min_height_m) + ")");
    if (!polygon_file.empty() && !polygon_latlon.empty())
      failOption("area.polygon_latlon", polygon_latlon,
                 "give either area.polygon_file or area.polygon_latlon, not both");
  }
  template <class V>
  void fields(V& v) {
    v("polygon_file", polygon_file, "flight area polygon: a KML, KMZ, GeoJSON, QGroundControl .plan (its geofence) or Mission Planner .poly file, relative to this file (\"\" = none)");
    v("polygon_latlon", polygon_latlon, "flight area polygon inline: \"lat,lon; lat,lon; ...\"");
    v("min_height_m", min_height_m, "box floor above home when the box comes from the polygon");
    v("max_height_m", max_height_m, "box top above home when the box comes from the polygon");
  }
};

struct Config {
  MissionOptions mission;
  HomeOptions home;
  MapOptions map;
  CameraOptions camera;
  GainOptions gain;
  CostOptions cost;
  geometry::HullOptions hull;
  geometry::CandidateOptions candidates;
  geometry::PathOptions paths;
  AreaOptions area;

  // The largest map a mission may have: some 6 GB with two scoring threads.
  static constexpr double kMaxMapVoxels = 2.0e8;

  // Validates every section; ConfigError names the first bad field.
  void validate() const {
    mission.validate();
    home.validate();
    map.validate();
    camera.validate();
    gain.validate();
    cost.validate();
    hull.validate();
    candidates.validate();
    paths.validate();
    area.validate();
    if (mission.box.size().minCoeff() < map.voxel_size_m)
      failOption("mission.box", mission.box.size(),
                 "must be at least one voxel (map.voxel_size_m = " + formatValue(map.voxel_size_m) +
                     ") along every axis");
    // OctoMap keys are 16 bits around the origin: the .ot/.bt maps can hold nothing farther.
    const double reach_m = 32767.0 * map.voxel_size_m;
    const bool min_out = mission.box.min_m.cwiseAbs().maxCoeff() > reach_m;
    if (min_out || mission.box.max_m.cwiseAbs().maxCoeff() > reach_m) {  // the corner names itself
      const Eigen::Vector3d& bad = min_out ? mission.box.min_m : mission.box.max_m;
      const Eigen::Vector3d& other = min_out ? mission.box.max_m : mission.box.min_m;
      failOption(min_out ? "mission.box_min_m" : "mission.box_max_m", bad,
                 std::string("the box (") + (min_out ? "max " : "min ") + formatValue(other) +
                     ") must lie within " + formatValue(reach_m) +
                     " m of the origin on every axis (OctoMap's key range at map.voxel_size_m = " +
                     formatValue(map.voxel_size_m) +
                     "): use local coordinates (a mission's frame is ENU at its home; a scene mesh file "
                     "is moved there with --mesh-frame ground)");
    }
    const double voxels = (mission.box.size() / map.voxel_size_m).array().ceil().prod();
    if (voxels > kMaxMapVoxels)
      failOption("mission.box", mission.box.size(),
                 "holds " + formatValue(voxels) + " voxels at map.voxel_size_m = " + formatValue(map.voxel_size_m) +
                     "; at most " + formatValue(kMaxMapVoxels) +
                     " (the map and each scoring thread's fields take some 30 bytes per voxel): use a "
                     "larger voxel size or a smaller box");
  }

  template <class V>
  void sections(V& v) {
    v("mission", mission, "the box, the start, time and the flight envelope");
    v("home", home, "geodetic origin of the local ENU frame (the start point)");
    v("map", map, "voxel map and OctoMap sensor model (MODEL 2)");
    v("camera", camera, "camera and depth sensor (MODEL 1)");
    v("gain", gain, "information gain (MODEL 5, 9)");
    v("cost", cost, "cost weights (Eq. 16-18, Table 1)");
    v("hull", hull, "alpha-wrapped hull (MODEL 7)");
    v("candidates", candidates, "candidate viewpoints (MODEL 7)");
    v("paths", paths, "collision-free paths (MODEL 6, 7)");
    v("area", area, "flight area (geofence) polygon in lat/lon");
  }
};

}  // namespace vantage::mission
