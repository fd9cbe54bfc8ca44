#pragma once
// Options of the hull, the candidate sampler and the path planner (MODEL.md section 7).

#include <string>

#include "core/check.h"

namespace vantage::geometry {

struct HullOptions {
  double offset_m = 5.0;  // distance of the hull from the non-free voxels (paper 4.1)
  double alpha_m = 2.0;   // alpha_wrap_3 alpha; larger alphas cut closer than the offset
  // Added by the geometry helper: faces of the raw wrap bridge concave creases (wall meets
  // ground, inner corners) up to about 0.8 m beyond the offset at alpha 2. Edges whose midpoint
  // is more than this far off the offset are split and the midpoint projected onto the offset
  // surface along the edge normal, for a few rounds. 0 = the raw alpha wrap. The refined mesh
  // stays closed and 2-manifold but may fold slightly where three creases meet (a building's
  // corner on the ground); the raw wrap does not self-intersect.
  double refine_tolerance_m = 0.2;

  // Every field (HullCache reuses a hull only for equal options).
  bool operator==(const HullOptions& o) const {
    return offset_m == o.offset_m && alpha_m == o.alpha_m &&
           refine_tolerance_m == o.refine_tolerance_m;
  }
  void validate() const {
    requirePositive("hull.offset_m", offset_m);
    requireAtMost("hull.offset_m", offset_m, 1000.0, "m (1 km)");
    requirePositive("hull.alpha_m", alpha_m);
    requireAtMost("hull.alpha_m", alpha_m, 1000.0, "m (1 km)");
    requireNonNegative("hull.refine_tolerance_m", refine_tolerance_m);
    requireAtMost("hull.refine_tolerance_m", refine_tolerance_m, 1000.0, "m (1 km)");
  }
  template <class V>
  void fields(V& v) {
    v("offset_m", offset_m, "hull distance from the non-free voxels (paper 4.1)");
    v("alpha_m", alpha_m, "alpha of CGAL alpha_wrap_3 (larger alphas cut corners)");
    v("refine_tolerance_m", refine_tolerance_m,
      "split hull edges whose midpoint is further than this off the offset; 0 = raw wrap");
  }
};

struct CandidateOptions {
  int count = 100;               // N_c (paper 4.1)
  int max_resample_rounds = 10;  // bounded resampling of rejected samples
  double clearance_m = 1.0;      // to occupied and unknown voxels (MODEL 7)

  void validate() const {
    requireRange("candidates.count", count, 1, 100000);
    requireRange("candidates.max_resample_rounds", max_resample_rounds, 0, 1000);
    requireNonNegative("candidates.clearance_m", clearance_m);
    requireAtMost("candidates.clearance_m", clearance_m, 1000.0, "m (1 km)");
  }
  template <class V>
  void fields(V& v) {
    v("count", count, "N_c, candidate viewpoints per decision (paper 4.1)");
    v("max_resample_rounds", max_resample_rounds, "rounds of resampling rejected candidates");
    v("clearance_m", clearance_m, "minimum distance to occupied and unknown voxels");
  }
};

struct PathOptions {
  std::string planner = "rrt_connect";  // rrt_connect | rrt_star
  int max_iterations = 2000;             // OMPL iterations per query (deterministic end)
  double time_cap_s = 1.0;               // wall-clock guard per query (machine-dependent)
  // Shortcut an OMPL path: from each kept point to the farthest later point in clear sight
  // (our own greedy pass, path_planner.cc; OMPL's PathSimplifier draws random shortcuts from an
  // RNG it seeds itself, which would make runs with several scoring threads unrepeatable).
  bool simplify = true;
  double check_step_m = 0.0;             // clearance checks along segments; 0 = voxel_size/2

  void validate() const {
    if (planner != "rrt_connect" && planner != "rrt_star")
      failOption("paths.planner", planner, "must be one of rrt_connect, rrt_star");
    requireRange("paths.max_iterations", max_iterations, 1, 100000000);
    requirePositive("paths.time_cap_s", time_cap_s);
    requireAtMost("paths.time_cap_s", time_cap_s, 3600.0, "s (1 h per path query)");
    requireNonNegative("paths.check_step_m", check_step_m);
    if (check_step_m > 0 && !(check_step_m >= 0.01))
      failOption("paths.check_step_m", check_step_m, "must be 0 (voxel_size_m/2) or >= 0.01 m");
    requireAtMost("paths.check_step_m", check_step_m, 1000.0, "m (1 km)");
  }
  template <class V>
  void fields(V& v) {
    v("planner", planner, "OMPL planner when the straight segment is blocked: rrt_connect, rrt_star");
    v("max_iterations", max_iterations,
      "OMPL iterations per path query: the search ends there on any machine (repeatable runs)");
    v("time_cap_s", time_cap_s,
      "wall-clock guard per path query; a query it stops fails, the one machine-dependent end");
    v("simplify", simplify,
      "shortcut OMPL paths greedily: from each kept point to the farthest one in clear sight "
      "(deterministic; not OMPL's randomised PathSimplifier)");
    v("check_step_m", check_step_m, "clearance check spacing along a segment; 0 = voxel_size_m/2");
  }
};

}  // namespace vantage::geometry
