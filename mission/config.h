#pragma once
// Everything a run is configured by: one options struct per component, grouped by section.
// io/config_io.h reads and writes it as YAML (mission.yaml, run.yaml).

#include "core/camera.h"
#include "core/cost_options.h"
#include "core/gain_options.h"
#include "core/voxel_grid.h"
#include "geometry/geometry_options.h"
#include "mission/mission_options.h"

namespace vantage::mission {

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
    if (mission.box.size().minCoeff() < map.voxel_size_m)
      failOption("mission.box", mission.box.size(),
                 "must be at least one voxel (map.voxel_size_m = " + formatValue(map.voxel_size_m) +
                     ") along every axis");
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
  }
};

}  // namespace vantage::mission
