#include "mission/site.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "core/check.h"
#include "core/error.h"
#include "core/flight_area.h"

namespace vantage::mission {

double areaInsetM(const Config& config) {
  return config.hull.offset_m + config.candidates.clearance_m + 1.0;
}

Box structureBoxFromArea(const std::vector<Eigen::Vector2d>& polygon_m, const Eigen::Vector3d& start_m,
                         const AreaOptions& area, double inset_m, double min_extent_m,
                         const std::string& origin) {
  Eigen::Vector2d lo = polygon_m.front(), hi = polygon_m.front();
  for (const auto& p : polygon_m) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  for (int k = 0; k < 2; ++k)
    if (hi[k] - lo[k] - 2.0 * inset_m < min_extent_m)
      throw ConfigError("area", "flight area " + origin + ": " + (k == 0 ? "east-west" : "north-south") +
                                    " extent " + formatValue(hi[k] - lo[k]) +
                                    " m is too small for a box inset by hull.offset_m + "
                                    "candidates.clearance_m + 1 m = " +
                                    formatValue(inset_m) + " m on each side");
  lo.array() += inset_m;
  hi.array() -= inset_m;
  const Eigen::Vector2d s = start_m.head<2>();
  const Eigen::Vector2d nearest = s.cwiseMax(lo).cwiseMin(hi);
  if ((s - nearest).norm() < inset_m) {
    // The parts east, west, north and south of the start, each inset_m away from it.
    std::array<std::pair<Eigen::Vector2d, Eigen::Vector2d>, 4> parts = {{
        {{std::max(lo.x(), s.x() + inset_m), lo.y()}, hi},
        {lo, {std::min(hi.x(), s.x() - inset_m), hi.y()}},
        {{lo.x(), std::max(lo.y(), s.y() + inset_m)}, hi},
        {lo, {hi.x(), std::min(hi.y(), s.y() - inset_m)}},
    }};
    double best_area = -1.0;
    for (const auto& [a, b] : parts) {
      const Eigen::Vector2d e = b - a;
      if (e.x() < min_extent_m || e.y() < min_extent_m) continue;
      if (e.prod() > best_area) best_area = e.prod(), lo = a, hi = b;
    }
    if (best_area < 0)
      throw ConfigError("mission.box_min_m",
                        "flight area " + origin + ": the home (start) " + formatValue(start_m) +
                            " leaves no part of the flight area at least " + formatValue(min_extent_m) +
                            " m wide beside it for the structure (kept " + formatValue(inset_m) +
                            " m from the start): give the structure's box, mission.box_min_m and "
                            "mission.box_max_m");
  }
  return Box{Eigen::Vector3d(lo.x(), lo.y(), area.min_height_m), Eigen::Vector3d(hi.x(), hi.y(), area.max_height_m)};
}

void checkSite(const MissionOptions& m, const std::vector<Eigen::Vector2d>& polygon_m) {
  if (!(m.box.max_m.z() > 0.0))
    throw ConfigError(
        "mission.box_max_m",
        "mission.box_max_m = " + formatValue(m.box.max_m) +
            ": the box is below ground (its top must be above z = 0, the home's height)");
  const Eigen::Vector3d up(0, 0, m.min_altitude_m);
  const double minimum_s = m.legTimeS(Eigen::Vector3d::Zero(), up) + m.legTimeS(up, Eigen::Vector3d::Zero()) + m.reserve_s;
  if (m.time_limit_s < minimum_s)
    throw ConfigError("mission.time_limit_s",
                      "mission.time_limit_s = " + formatValue(m.time_limit_s) +
                          ": shorter than take-off and landing (the climb to and descent from "
                          "mission.min_altitude_m + mission.reserve_s = " +
                          formatValue(minimum_s) + " s)");
  FlightArea area;
  area.polygon_m = polygon_m;
  if (!area.containsXY(m.start_m.head<2>()))
    throw ConfigError("mission.start_m",
                      "mission.start_m = " + formatValue(m.start_m) +
                          ": the home (start) point is outside the flight area polygon");
}

void checkStartOutsideBox(const MissionOptions& mo) {
  const Eigen::Vector3d start_in_box(mo.start_m.x(), mo.start_m.y(),
                                     std::clamp(mo.start_m.z(), mo.box.min_m.z(), mo.box.max_m.z()));
  if (mo.box.contains(start_in_box))
    throw ConfigError("mission.start_m",
                      "mission.start_m = " + formatValue(mo.start_m) +
                          " lies under the box, which is all unknown before the flight: no take-off "
                          "is possible; put the start outside the box (or give a prior: plan --prior)");
}

std::string structureBeyondBoxNote(const Box& structure, const Box& box, double tolerance_m) {
  std::string faces;
  auto face = [&](const char* name, double beyond_m) {
    if (!(beyond_m > tolerance_m)) return;
    char by[32];
    std::snprintf(by, sizeof by, " by %.2f m", beyond_m);
    faces += std::string(faces.empty() ? "" : ", ") + name + by;
  };
  face("west (x min)", box.min_m.x() - structure.min_m.x());
  face("east (x max)", structure.max_m.x() - box.max_m.x());
  face("south (y min)", box.min_m.y() - structure.min_m.y());
  face("north (y max)", structure.max_m.y() - box.max_m.y());
  face("top (z max)", structure.max_m.z() - box.max_m.z());
  if (faces.empty()) return "";
  return "warning: the structure reaches beyond the box: " + faces +
         ". Only the box is mapped; what lies outside counts as free, so paths near those faces "
         "may pass through it: grow the box (--box or mission.box_*) to take it in";
}

std::string boxAboveStructureNote(double structure_top_z, const Config& config) {
  const CameraOptions& cam = config.camera;
  const double top_m = config.mission.box.max_m.z();
  const double hull_top_m = top_m + config.hull.offset_m;
  const double steepest_rad = std::min(kPi / 2, degToRad(cam.mount_pitch_deg + 0.5 * cam.fov_deg));
  const double sine = std::sin(steepest_rad);
  if (!(sine > 0)) return "";  // the camera never looks down
  const double reach_m = (hull_top_m - structure_top_z) / sine;
  if (!(reach_m > cam.max_range_m)) return "";
  const double largest_top_m = structure_top_z + cam.max_range_m * sine - config.hull.offset_m;
  char text[640];
  std::snprintf(text, sizeof text,
                "warning: the box's top (z = %.2f m) is %.2f m above the structure's (%.2f m): from the hull's "
                "top (z = %.2f m) the camera's steepest ray (%.0f deg down) meets the structure's top at "
                "%.2f m, beyond camera.max_range_m = %.2f m, so views up there see nothing (the planner "
                "learns it from their first frames, but those flights are spent); a box top of at most "
                "%.2f m avoids it (--box or mission.box_max_m)",
                top_m, top_m - structure_top_z, structure_top_z, hull_top_m, radToDeg(steepest_rad), reach_m,
                cam.max_range_m, largest_top_m);
  return text;
}

}  // namespace vantage::mission
