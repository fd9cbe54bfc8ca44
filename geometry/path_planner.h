#pragma once
// Collision-free paths between viewpoints (MODEL.md sections 6-7): the straight segment when its
// clearance holds, else OMPL (RRTConnect or RRT*) inside the flight area, its path shortcut by our own greedy
// pass (PathOptions::simplify).

#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "core/box.h"
#include "core/flight_area.h"
#include "geometry/clearance.h"
#include "geometry/geometry_options.h"
#include "geometry/path.h"

namespace vantage::geometry {

struct PathResult {
  bool reachable = false;
  Path path;           // from .. to when reachable, else empty
  std::string reason;  // why not reachable ("" when reachable)
  bool planned = false;  // true when OMPL was needed (the straight segment was blocked)
};

// Keeps a reference to `clearance` (it must outlive the planner), copies `area`. One planner per
// thread. ConfigError for bad options or a negative clearance.
class PathPlanner {
 public:
  PathPlanner(const ClearanceField& clearance, const FlightArea& area, const Box& planning_bounds,
              const PathOptions& options, double clearance_m, std::uint64_t seed);

  // A path from `from` to `to` whose every point is at least clearance_m from every non-free
  // voxel cube, inside the flight area (altitude band and polygon) and the planning bounds.
  // Every returned path has been re-verified densely. Deterministic: the same planner, map and
  // query give the same path (the OMPL sampler is seeded from the seed and the query). One
  // exception to the clearance: a `from` that new data left closer than clearance_m to a surface
  // (but valid otherwise) is left by a straight segment along the distance field's gradient whose
  // clearance never falls below from's (less 2 mm), to the first point with the full clearance (at most two
  // clearances away); the path then goes on from there.
  PathResult plan(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const;

  // The validity rules plan() uses, for callers and tests. Empty string = valid.
  std::string pointProblem(const Eigen::Vector3d& p) const;
  bool segmentValid(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;
  double checkStepM() const { return step_m_; }

 private:
  // pointProblem without the clearance: finite, in the flight band, the polygon and the bounds.
  std::string placeProblem(const Eigen::Vector3d& p) const;
  // The escape point of plan(), if there is one.
  std::optional<Eigen::Vector3d> escapePoint(const Eigen::Vector3d& from) const;

  const ClearanceField& clearance_;
  FlightArea area_;  // a copy (small)
  Box bounds_;  // planning bounds clipped to the altitude band
  PathOptions options_;
  double clearance_m_;
  std::uint64_t seed_;
  double step_m_;
};

}  // namespace vantage::geometry
