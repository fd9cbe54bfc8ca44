#pragma once
// The site of a mission: what the operator means by the flight area (where the drone may fly)
// and by the box (the structure to reconstruct), and the checks that tie them to the start.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/box.h"
#include "mission/config.h"

namespace vantage::mission {

// The structure's box when the mission gives only a flight area polygon (world frame x, y): the
// polygon's bounding rectangle inset by `inset_m` on every side (so that the hull and the
// candidates' clearance around the box stay inside a rectangular area), from
// area.min_height_m to area.max_height_m above home. A start (home) within `inset_m` of that
// rectangle would take off under the hull or the box: the box is then the largest of the four
// parts of the rectangle east, west, north or south of the start at `inset_m` from it (ties in
// that order), so that the start keeps the same clearance. ConfigError naming `origin` when no
// part is at least `min_extent_m` wide on both axes: then the mission file must give the box.
Box structureBoxFromArea(const std::vector<Eigen::Vector2d>& polygon_m, const Eigen::Vector3d& start_m,
                         const AreaOptions& area, double inset_m, double min_extent_m,
                         const std::string& origin);

// The clearance structureBoxFromArea keeps: hull.offset_m + candidates.clearance_m + 1 m.
double areaInsetM(const Config& config);

// The operator checks of a site: ConfigError for a box below ground (box_max_m z <= 0), a time
// limit shorter than take-off and landing (the climb to and descent from min_altitude_m + reserve_s),
// a start (home) outside the flight area `polygon_m` (fewer than 3 points: none).
void checkSite(const MissionOptions& mission, const std::vector<Eigen::Vector2d>& polygon_m);

// ConfigError (mission.start_m) when the start lies under the box: before the flight the box is
// all unknown, so no take-off is possible there (the survey of `plan`, mission/survey.h).
void checkStartOutsideBox(const MissionOptions& mission);

// What the operator should know when a structure (the bounds of a scene mesh or prior) reaches
// beyond the box's sides or top by more than `tolerance_m`: the map covers the box only, so what
// lies outside is never mapped and counts as free, and paths near those faces may pass through
// it. Names each face crossed and by how much; "" when none is.
std::string structureBeyondBoxNote(const Box& structure, const Box& box, double tolerance_m);

// What the operator should know when the box's top is so far above the structure's top
// (`structure_top_z`) that from the hull's top (the box top + hull.offset_m) the camera's
// steepest ray (camera.mount_pitch_deg + fov_deg / 2 below horizontal, at most straight down)
// meets nothing within camera.max_range_m: views up there see no surface, so their frames change
// nothing (a depth camera returns nothing beyond its range), while the unknown air keeps
// promising gain. Names the largest box top that avoids it; "" when there is no such problem.
std::string boxAboveStructureNote(double structure_top_z, const Config& config);

}  // namespace vantage::mission
