#include "io/visible_surface.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <random>
#include <thread>

#include "core/camera.h"
#include "core/check.h"
#include "core/flight_area.h"
#include "core/gain_walk.h"
#include "geometry/candidates.h"
#include "geometry/clearance.h"
#include "geometry/hull.h"
#include "io/scene.h"
#include "io/sim_camera.h"

namespace vantage::io {
namespace {

// sampleCandidates takes at most this many draws per call (CandidateOptions::validate).
constexpr int kMaxDrawsPerCall = 100000;
// Beyond this a spacing is a typo, not a request (each kept draw is a rendered frame).
constexpr double kMaxDraws = 1e7;

// One bit per voxel of the grid.
class VoxelBits {
 public:
  explicit VoxelBits(std::int64_t voxels) : words_(static_cast<std::size_t>((voxels + 63) / 64), 0) {}
  void set(std::int64_t i) { words_[static_cast<std::size_t>(i >> 6)] |= std::uint64_t{1} << (i & 63); }
  bool test(std::int64_t i) const { return (words_[static_cast<std::size_t>(i >> 6)] >> (i & 63)) & 1u; }
  void orWith(const VoxelBits& o) {
    for (std::size_t w = 0; w < words_.size(); ++w) words_[w] |= o.words_[w];
  }

 private:
  std::vector<std::uint64_t> words_;
};

// Viewpoints on the hull of the fully observed scene, where and as the planner's candidates are.
// Several sampleCandidates calls when the draws exceed its per-call limit; the rng runs on, so the
// result depends on the seed only.
std::vector<Pose> envelopePoses(const geometry::Hull& hull, const VoxelGrid& truth_map,
                                const mission::Config& config, const VisibleSurfaceOptions& options) {
  const geometry::ClearanceField clearance(truth_map);
  FlightArea area;
  area.polygon_m = options.geofence_m;
  area.min_altitude_m = config.mission.min_altitude_m;
  area.max_altitude_m = config.mission.max_altitude_m;
  geometry::CandidateOptions draw = config.candidates;
  draw.max_resample_rounds = 0;  // a redraw would crowd the kept part beyond spacing_m
  const double draws = std::ceil(hull.areaM2() / (options.spacing_m * options.spacing_m));
  if (draws > kMaxDraws)
    failOption("visible_surface.spacing_m", options.spacing_m,
               "gives " + formatValue(draws) + " viewpoint draws on the hull's " + formatValue(hull.areaM2()) +
                   " m^2; at most " + formatValue(kMaxDraws));
  std::int64_t left = static_cast<std::int64_t>(draws);
  std::mt19937_64 rng(options.seed);
  std::vector<Pose> poses;
  while (left > 0) {
    draw.count = static_cast<int>(std::min<std::int64_t>(left, kMaxDrawsPerCall));
    left -= draw.count;
    for (const geometry::Candidate& c :
         geometry::sampleCandidates(hull, clearance, area, truth_map.box(), draw, config.camera, rng))
      poses.push_back(c.pose);
  }
  return poses;
}

// Marks the grid voxels holding a pixel's end point, as MapUpdater::integrate keys them (same
// float arithmetic and DDA frame), when the voxel centre is within the frame's max range.
void markEndPoints(const DepthFrame& frame, const VoxelGrid& grid, const detail::DdaFrame& dda,
                   VoxelBits& seen) {
  const Eigen::Matrix3d r = frame.T_world_camera.linear();
  const Eigen::Vector3d t = frame.T_world_camera.translation();
  const Eigen::Vector3f origin = dda.toFrame(t);
  const Eigen::Vector3i dims = grid.dims();
  for (int row = 0; row < frame.height; ++row) {
    const double y = (row + 0.5 - frame.cy_px) / frame.fy_px;
    for (int col = 0; col < frame.width; ++col) {
      const float z = frame.depth_m[static_cast<std::size_t>(row) * frame.width + col];
      if (!(z > 0.0f)) continue;
      const double x = (col + 0.5 - frame.cx_px) / frame.fx_px;
      const Eigen::Vector3f p = (r * Eigen::Vector3d(x * z, y * z, z) + t).cast<float>();
      const Eigen::Vector3f q = dda.aligned ? p : dda.toFrame(p.cast<double>());
      const Eigen::Vector3i world_key(dda.keyOf(q.x()), dda.keyOf(q.y()), dda.keyOf(q.z()));
      const Eigen::Vector3i k = world_key - dda.key_offset;
      if ((k.array() < 0).any() || (k.array() >= dims.array()).any()) continue;
      const Eigen::Vector3f c(static_cast<float>(dda.keyToCoord(world_key.x())),
                              static_cast<float>(dda.keyToCoord(world_key.y())),
                              static_cast<float>(dda.keyToCoord(world_key.z())));
      const Eigen::Vector3f d = c - origin;
      const double range = std::sqrt(static_cast<double>(d.x() * d.x() + d.y() * d.y() + d.z() * d.z()));
      if (!(range <= frame.max_range_m)) continue;
      seen.set(grid.index(k.x(), k.y(), k.z()));
    }
  }
}

// Renders every pose on `threads` threads, each OR-ing into its own bitmap; the union does not
// depend on which thread took which pose.
VoxelBits renderAll(const DepthRenderer& renderer, const std::vector<Pose>& poses, const VoxelGrid& grid,
                    const CameraOptions& camera, int size_px, int threads) {
  const detail::DdaFrame dda(grid);
  std::vector<VoxelBits> seen(static_cast<std::size_t>(threads), VoxelBits(grid.size()));
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(threads));
  std::atomic<std::size_t> next{0};
  auto work = [&](int w) {
    try {
      for (std::size_t i = next++; i < poses.size(); i = next++)
        markEndPoints(renderer.render(poses[i], camera, size_px, 0), grid, dda, seen[static_cast<std::size_t>(w)]);
    } catch (...) {
      errors[static_cast<std::size_t>(w)] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < threads; ++w) pool.emplace_back(work, w);
  work(0);
  for (std::thread& th : pool) th.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  for (std::size_t w = 1; w < seen.size(); ++w) seen[0].orWith(seen[w]);
  return std::move(seen[0]);
}

// groundTruthMap with the surface voxels already known (`grid` is over their box and options).
VoxelGrid fullyObservedMap(VoxelGrid grid, const std::vector<std::int64_t>& surface_voxels) {
  const float occupied = grid.occupiedThresholdLogOdds() + 2.0f;
  const float free_l = grid.occupiedThresholdLogOdds() - 2.0f;
  for (std::int64_t i = 0; i < grid.size(); ++i) grid.setLogOdds(i, free_l);
  for (std::int64_t i : surface_voxels) grid.setLogOdds(i, occupied);
  const int ground = grid.groundLayer();
  if (ground >= 0 && ground < grid.nz())
    for (int iy = 0; iy < grid.ny(); ++iy)
      for (int ix = 0; ix < grid.nx(); ++ix) grid.setLogOdds(grid.index(ix, iy, ground), occupied);
  return grid;
}

}  // namespace

VoxelGrid groundTruthMap(const TriangleMesh& mesh, const Box& box, const MapOptions& map_options,
                         GridAlignment alignment) {
  VoxelGrid grid(box, map_options, alignment);
  const std::vector<std::int64_t> surface = groundTruthSurfaceVoxels(mesh, grid);
  return fullyObservedMap(std::move(grid), surface);
}

void VisibleSurfaceOptions::validate() const {
  requirePositive("visible_surface.spacing_m", spacing_m);
  requireRange("visible_surface.size_px", size_px, 0, 8192);
  requireRange("visible_surface.threads", threads, 0, 1024);
}

int visibleSurfaceSizePx(const CameraOptions& camera, double voxel_size_m) {
  // Centre pixel footprint at range R is R / f with f = (W/2) / tan(FOV/2); 2 R / f <= s.
  const double w = 4.0 * camera.max_range_m * std::tan(0.5 * degToRad(camera.fov_deg)) / voxel_size_m;
  return static_cast<int>(std::clamp(std::ceil(w - 1e-9), 1.0, 8192.0));
}

VisibleSurface visibleSurfaceVoxels(const TriangleMesh& mesh, const VoxelGrid& grid,
                                    const mission::Config& config, const VisibleSurfaceOptions& options) {
  options.validate();
  config.validate();
  VisibleSurface out;
  out.truth = groundTruthSurfaceVoxels(mesh, grid);
  out.truth_voxels = static_cast<std::int64_t>(out.truth.size());

  const VoxelGrid truth_map = fullyObservedMap(VoxelGrid(grid.box(), grid.options(), grid.alignment()), out.truth);
  const geometry::Hull hull = geometry::buildHull(truth_map, config.hull);
  out.hull_area_m2 = hull.areaM2();
  const std::vector<Pose> poses = envelopePoses(hull, truth_map, config, options);
  out.viewpoints = static_cast<int>(poses.size());

  CameraOptions camera = config.camera;
  camera.depth_noise = false;  // the truth is where the surface is, not where noise puts it
  out.size_px = options.size_px > 0 ? options.size_px : visibleSurfaceSizePx(camera, grid.voxelSize());
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = std::max(1, std::min(options.threads > 0 ? options.threads : cores,
                                           static_cast<int>(poses.size())));
  const DepthRenderer renderer(mesh, true);
  const VoxelBits seen = renderAll(renderer, poses, grid, camera, out.size_px, threads);
  for (std::int64_t i : out.truth)
    if (seen.test(i)) out.voxels.push_back(i);
  return out;
}

}  // namespace vantage::io
