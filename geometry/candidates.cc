#include "geometry/candidates.h"

#include <algorithm>
#include <cmath>

namespace vantage::geometry {

std::vector<Candidate> sampleCandidates(const Hull& hull, const ClearanceField& clearance,
                                        const FlightArea& area, const Box& box,
                                        const CandidateOptions& options,
                                        const CameraOptions& camera, std::mt19937_64& rng) {
  options.validate();
  std::vector<Candidate> out;
  // Cumulative triangle areas: a triangle is drawn with probability proportional to its area.
  std::vector<double> cumulative;
  cumulative.reserve(hull.triangles.size());
  double total = 0.0;
  for (const Eigen::Vector3i& t : hull.triangles) {
    const Eigen::Vector3d& a = hull.vertices[t[0]];
    total += 0.5 * (hull.vertices[t[1]] - a).cross(hull.vertices[t[2]] - a).norm();
    cumulative.push_back(total);
  }
  if (!(total > 0.0)) return out;
  out.reserve(options.count);
  const Eigen::Vector2d axis_xy = box.center().head<2>();
  const double pitch_rad = degToRad(camera.mount_pitch_deg);
  int missing = options.count;
  for (int round = 0; round <= options.max_resample_rounds && missing > 0; ++round) {
    const int draws = missing;
    for (int k = 0; k < draws; ++k) {
      const double r = uniform01(rng) * total;
      const std::size_t f = std::min<std::size_t>(
          std::upper_bound(cumulative.begin(), cumulative.end(), r) - cumulative.begin(),
          cumulative.size() - 1);
      // Uniform point in the triangle (square-root parametrisation).
      const double s = std::sqrt(uniform01(rng));
      const double u = uniform01(rng);
      const Eigen::Vector3i& t = hull.triangles[f];
      const Eigen::Vector3d p = (1.0 - s) * hull.vertices[t[0]] +
                                s * (1.0 - u) * hull.vertices[t[1]] + s * u * hull.vertices[t[2]];
      if (!area.contains(p)) continue;
      const double c = clearance.distanceM(p);
      if (!(c >= options.clearance_m)) continue;
      Candidate candidate;
      candidate.pose.position_m = p;
      candidate.pose.yaw_rad = yawTowardsAxis(p, axis_xy);
      candidate.pose.pitch_rad = pitch_rad;
      candidate.clearance_m = c;
      out.push_back(candidate);
      --missing;
    }
  }
  return out;
}

}  // namespace vantage::geometry
