#pragma once
// Candidate viewpoints sampled on the hull (MODEL.md section 7, paper 3.2).

#include <random>
#include <vector>

#include "core/box.h"
#include "core/camera.h"
#include "core/flight_area.h"
#include "geometry/clearance.h"
#include "geometry/geometry_options.h"
#include "geometry/hull.h"

namespace vantage::geometry {

struct Candidate {
  Pose pose;                 // yaw towards the vertical axis through the box centroid, mount pitch
  double clearance_m = 0.0;  // ClearanceField::distanceM at the position (lower bound)
};

// Up to options.count points uniform by area on the hull, kept when inside the flight area
// (altitude band and polygon) and at least options.clearance_m from every non-free voxel cube.
// Rejected samples are redrawn for at most options.max_resample_rounds rounds, so fewer than
// options.count may come back (none when the hull has no area). Deterministic for a given rng
// state. ConfigError for bad options.
std::vector<Candidate> sampleCandidates(const Hull& hull, const ClearanceField& clearance,
                                        const FlightArea& area, const Box& box,
                                        const CandidateOptions& options,
                                        const CameraOptions& camera, std::mt19937_64& rng);

// A uniform double in [0, 1) from 53 bits of the generator (same on every standard library).
inline double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
}

}  // namespace vantage::geometry
