#pragma once
// The dense voxel map over the exploration box (MODEL.md section 2).
//
// Plain arrays indexed by one integer i = x + nx * (y + ny * z). Every voxel has an occupancy
// log-odds and a state; voxels that have ever been occupied own a "surface slot" holding the
// 3x3 covariance of the surface point and up to K stored view centres. Surface data lives in
// dense arrays indexed by slot, so memory scales with the surface, not the volume.
// OctoMap is the map of record for files (core/octomap_convert.h); this grid is what the hot
// loops read.

#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/box.h"
#include "core/check.h"

namespace vantage {

enum class VoxelState : std::uint8_t { Unknown = 0, Free = 1, Occupied = 2 };

struct MapOptions {
  double voxel_size_m = 0.5;        // s (paper 3.6)
  double prob_hit = 0.7;            // OctoMap sensor model
  double prob_miss = 0.4;
  double clamp_min = 0.12;
  double clamp_max = 0.97;
  double occupancy_threshold = 0.5;
  int max_views_per_voxel = 10;     // K (paper 3.5)
  double sigma_max_sq_m2 = 1e7;     // variance of an unknown voxel (paper 4.2)
  // The surface rule (docs/model.md, decision 19): a ray carves an occupied voxel holding a
  // surface estimate only when it passes within s/4 of the voxel's centre (through its core, not
  // an edge or a corner) and ends more than protectDistanceM() from it: a ray meeting a plane at an angle of
  // at least grazing_angle_deg runs through the plane's voxels only within that distance of its
  // end. false: OctoMap's rule, every voxel on a ray is a miss.
  bool protect_surface = true;
  double grazing_angle_deg = 10.0;
  // With protect_surface, a ray must also pass within s/4 of a confirmed voxel's surface point
  // (where its last frame's hits lay, VoxelGrid::surfacePoint; confirmed: see spaced_misses) to
  // carve it: a surface near a face of its voxel is not carved by rays through the empty core
  // (docs/model.md 29). false: the centre only.
  bool core_at_surface_point = true;
  // With protect_surface, a confirmed voxel (one that reached the upper clamp and has not been
  // free since, VoxelGrid::surfaceConfirmed; it then replaces "at the upper clamp" above too) takes
  // at most one miss per voxel size of camera motion: a frame whose camera is within s of the
  // camera of the voxel's last applied miss repeats that evidence and changes nothing
  // (docs/model.md 30). false: a miss from every frame, and decision 29 at the upper clamp only.
  bool spaced_misses = true;
  // The grid's corner on OctoMap's lattice (docs/model.md, decision 22; the saved .ot then shows
  // each voxel where the planner has it); false: at the box minimum itself (MODEL 2 as first
  // built: the .ot is shifted by up to s/2 per axis).
  bool octomap_lattice = true;

  // sqrt(3) s / sin(grazing angle): beyond it a ray at that angle to a plane is more than a
  // voxel diagonal away from it.
  double protectDistanceM() const {
    return std::sqrt(3.0) * voxel_size_m / std::sin(grazing_angle_deg * 3.14159265358979323846 / 180.0);
  }

  void validate() const {
    requirePositive("map.voxel_size_m", voxel_size_m);
    requireAtMost("map.voxel_size_m", voxel_size_m, 100.0, "m");
    requireOpenRange("map.prob_hit", prob_hit, 0.5, 1.0);
    requireOpenRange("map.prob_miss", prob_miss, 0.0, 0.5);
    requireOpenRange("map.clamp_min", clamp_min, 0.0, 1.0);
    requireOpenRange("map.clamp_max", clamp_max, 0.0, 1.0);
    if (!(clamp_min < clamp_max))
      failOption("map.clamp_min", clamp_min, "must be < map.clamp_max (" + formatValue(clamp_max) + ")");
    requireOpenRange("map.occupancy_threshold", occupancy_threshold, 0.0, 1.0);
    requireRange("map.max_views_per_voxel", max_views_per_voxel, 1, 255);
    requirePositive("map.sigma_max_sq_m2", sigma_max_sq_m2);
    requireAtMost("map.sigma_max_sq_m2", sigma_max_sq_m2, 1e12,
                  "m^2 (a 1000 km standard deviation)");
    requireOpenRange("map.grazing_angle_deg", grazing_angle_deg, 0.0, 90.0);
  }

  template <class V>
  void fields(V& v) {
    v("voxel_size_m", voxel_size_m, "voxel edge s (paper 3.6)");
    v("prob_hit", prob_hit, "OctoMap sensor model: hit probability");
    v("prob_miss", prob_miss, "OctoMap sensor model: miss probability");
    v("clamp_min", clamp_min, "OctoMap clamping, lower");
    v("clamp_max", clamp_max, "OctoMap clamping, upper");
    v("occupancy_threshold", occupancy_threshold, "occupied above this probability");
    v("max_views_per_voxel", max_views_per_voxel, "K, stored view centres per surface voxel");
    v("sigma_max_sq_m2", sigma_max_sq_m2, "variance of an unknown voxel (paper 4.2)");
    v("protect_surface", protect_surface,
      "a ray carves an occupied surface voxel only through its core and far from its own end "
      "(docs/model.md 19); false: OctoMap's rule");
    v("grazing_angle_deg", grazing_angle_deg,
      "with protect_surface: rays meeting a surface at this angle or steeper do not carve it");
    v("core_at_surface_point", core_at_surface_point,
      "with protect_surface: a ray carves a surface voxel at the upper clamp only if it also "
      "passes within s/4 of where the voxel's hits lay (docs/model.md 29); false: its centre only");
    v("spaced_misses", spaced_misses,
      "with protect_surface: a confirmed surface voxel takes at most one miss per voxel size of "
      "camera motion (frames from nearly the same place repeat one piece of evidence; "
      "docs/model.md 30); false: one from every frame");
    v("octomap_lattice", octomap_lattice,
      "the grid's corner on OctoMap's lattice (the box minimum rounded down to a multiple of "
      "voxel_size_m), so that map.ot shows each voxel in place; false: at the box minimum");
  }
};

inline float logit(double p) { return static_cast<float>(std::log(p / (1.0 - p))); }

// What a voxel of the map costs in memory across the planner (map, map update, distance field,
// gain scratch, ground truth of a simulation): measured 82-97 bytes with `vantage simulate` on a
// 64 x 44 x 22 m box at 0.1 and 0.2 m voxels (peak RSS / voxels); docs/performance.md.
constexpr double kPlannerBytesPerVoxel = 100.0;
// This machine's physical memory (sysconf), 0 when unknown.
double physicalMemoryBytes();

// Where the grid's voxels lie. OctoMapLattice: the grid's minimum corner is the box minimum
// rounded down to a multiple of the voxel size on each axis, so that every voxel is exactly one
// OctoMap leaf at the same resolution (OctoMap's leaves are centred at (n + 1/2) s): the saved .ot
// shows the map where the planner has it. BoxCorner: the corner is the box minimum itself (maps
// of format 1 and 2 were built so and load so; their .ot is shifted by up to s/2 per axis).
// FromOptions: MapOptions::octomap_lattice decides.
enum class GridAlignment { FromOptions, OctoMapLattice, BoxCorner };

class VoxelGrid {
 public:
  // Throws InputError when the box is not finite, inverted, or smaller than one voxel on an axis,
  // or when its voxels at kPlannerBytesPerVoxel would need more than physicalMemoryBytes().
  VoxelGrid(const Box& box, const MapOptions& options,
            GridAlignment alignment = GridAlignment::FromOptions);

  const Box& box() const { return box_; }
  const MapOptions& options() const { return options_; }
  double voxelSize() const { return voxel_size_m_; }
  Eigen::Vector3i dims() const { return {nx_, ny_, nz_}; }
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  int nz() const { return nz_; }
  std::int64_t size() const { return static_cast<std::int64_t>(nx_) * ny_ * nz_; }
  // World position of the grid's minimum corner: the box minimum, rounded down to the OctoMap
  // lattice unless built with GridAlignment::BoxCorner. The grid covers the box.
  const Eigen::Vector3d& origin() const { return origin_; }
  GridAlignment alignment() const { return alignment_; }  // never FromOptions

  std::int64_t index(int ix, int iy, int iz) const {
    return ix + static_cast<std::int64_t>(nx_) * (iy + static_cast<std::int64_t>(ny_) * iz);
  }
  Eigen::Vector3i key(std::int64_t i) const {
    const int ix = static_cast<int>(i % nx_);
    const std::int64_t r = i / nx_;
    return {ix, static_cast<int>(r % ny_), static_cast<int>(r / ny_)};
  }
  bool inside(const Eigen::Vector3i& k) const {
    return k.x() >= 0 && k.y() >= 0 && k.z() >= 0 && k.x() < nx_ && k.y() < ny_ && k.z() < nz_;
  }
  // Key of the voxel containing p (may be outside the grid: check inside()).
  Eigen::Vector3i keyOf(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d q = (p - origin_) / voxel_size_m_;
    return {static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y())),
            static_cast<int>(std::floor(q.z()))};
  }
  Eigen::Vector3d center(const Eigen::Vector3i& k) const {
    return origin_ + (k.cast<double>().array() + 0.5).matrix() * voxel_size_m_;
  }
  Eigen::Vector3d center(std::int64_t i) const { return center(key(i)); }

  VoxelState state(std::int64_t i) const { return static_cast<VoxelState>(state_[i]); }
  float logOdds(std::int64_t i) const { return log_odds_[i]; }
  // Ground voxels: the layer whose cubes contain z = 0 (the ground is a surface; MODEL 2).
  bool isGround(std::int64_t i) const { return key(i).z() == ground_layer_; }
  int groundLayer() const { return ground_layer_; }

  // Surface data (voxels ever occupied). slot(i) < 0 when the voxel has none.
  std::int32_t slot(std::int64_t i) const { return surface_slot_[i]; }
  std::int32_t numSlots() const { return static_cast<std::int32_t>(slot_voxel_.size()); }
  std::int64_t slotVoxel(std::int32_t s) const { return slot_voxel_[s]; }
  int maxViews() const { return max_views_; }
  int numViews(std::int32_t s) const { return num_views_[s]; }
  const Eigen::Vector3f& view(std::int32_t s, int k) const { return views_[s * max_views_ + k]; }
  // Covariance of the surface point, upper triangle xx, xy, xz, yy, yz, zz (m^2, double).
  Eigen::Matrix3d covariance(std::int32_t s) const;
  // Its information matrix (inverse), from the eigen-decomposition below. A voxel seen once has
  // sigma_max^2 = 1e7 m^2 along the ray and ~1e-5 m^2 across it: inverting that by cofactors
  // (Matrix3d::inverse) loses every digit of the small eigenvalues, the decomposition does not.
  Eigen::Matrix3d information(std::int32_t s) const;
  // Where the surface lies in the voxel: the mean of the points of the last frame that hit it
  // (world frame; the voxel's centre until a frame sets it, and in maps saved before 2026-12-24).
  const Eigen::Vector3f& surfacePoint(std::int32_t s) const { return surface_point_[s]; }
  // Confirmed: the voxel reached the upper clamp and has not been free since (docs/model.md 30).
  bool surfaceConfirmed(std::int32_t s) const { return confirmed_[s] != 0; }
  // The camera centre of the last miss applied to a confirmed voxel since it was confirmed
  // (world; NaN: none).
  const Eigen::Vector3f& lastMissCamera(std::int32_t s) const { return miss_camera_[s]; }
  // The last-miss camera of a voxel that has none (all NaN), and the test for it.
  static Eigen::Vector3f noMissCamera() {
    return Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  }
  static bool isNoMissCamera(const Eigen::Vector3f& c) { return c.array().isNaN().all(); }

  // --- mutation (used by the map update; kept small and explicit) ---
  void setLogOdds(std::int64_t i, float l);  // updates state from the threshold
  std::int32_t ensureSlot(std::int64_t i);    // creates a slot (covariance sigma_max^2 I)
  void setCovariance(std::int32_t s, const Eigen::Matrix3d& c);
  void setSurfacePoint(std::int32_t s, const Eigen::Vector3f& p) { surface_point_[s] = p; }
  void setSurfaceConfirmed(std::int32_t s) { confirmed_[s] = 1; }
  void clearSurfaceConfirmed(std::int32_t s);  // and the last-miss camera
  void setLastMissCamera(std::int32_t s, const Eigen::Vector3f& c) { miss_camera_[s] = c; }
  // Appends a view centre if fewer than K are stored; returns false when full.
  bool addView(std::int32_t s, const Eigen::Vector3f& c);

  // No-return evidence (docs/model.md, decision 27): the number of frames whose no-return rays
  // crossed voxel i within the frame's range while it was unknown, saturating at 255. The
  // occupancy never reads it; only the gain's expectation of unknown space does.
  std::uint8_t noReturnFrames(std::int64_t i) const { return no_return_[i]; }
  void addNoReturnFrame(std::int64_t i) {
    if (no_return_[i] == 255) return;
    ++no_return_[i];
    ++stamp_.revision;
  }
  // Restores the counts (serialisation): InputError when the size is not the grid's.
  void restoreNoReturnFrames(std::vector<std::uint8_t> counts);  // (bumps the revision)

  // Raw arrays for hot loops and serialisation.
  const std::vector<float>& logOddsArray() const { return log_odds_; }
  const std::vector<std::uint8_t>& stateArray() const { return state_; }
  const std::vector<std::int32_t>& slotArray() const { return surface_slot_; }
  const std::vector<double>& covarianceArray() const { return covariance_; }  // 6 per slot
  // Derived from the covariance whenever it is set or restored (not saved): the invariants of its
  // information matrix from its eigen-decomposition, kInformationEigenSize (16) per slot, laid
  // out as core/rank_one_ci.h says.
  const std::vector<double>& surfaceInformationArray() const { return surface_information_; }
  const std::vector<Eigen::Vector3f>& viewArray() const { return views_; }    // K per slot
  const std::vector<std::uint8_t>& numViewsArray() const { return num_views_; }
  const std::vector<Eigen::Vector3f>& surfacePointArray() const { return surface_point_; }
  const std::vector<std::uint8_t>& confirmedArray() const { return confirmed_; }
  const std::vector<Eigen::Vector3f>& lastMissCameraArray() const { return miss_camera_; }
  const std::vector<std::int64_t>& slotVoxelArray() const { return slot_voxel_; }
  const std::vector<std::uint8_t>& noReturnArray() const { return no_return_; }

  float occupiedThresholdLogOdds() const { return threshold_log_odds_; }

  // Identity of this grid object (new for every copy) and a counter bumped whenever a voxel
  // changes state or no-return count: caches derived from them (GainScratch) key on the pair.
  // occupancyRevision() is bumped whenever a voxel's log-odds (or state) changes: for caches
  // that read occupancies (the baselines' free-space fields).
  std::uint64_t instanceId() const { return stamp_.id; }
  std::uint64_t stateRevision() const { return stamp_.revision; }
  std::uint64_t occupancyRevision() const { return stamp_.occupancy_revision; }

  // Restores the whole state from raw arrays (serialisation); sizes are checked, InputError (also
  // a confirmed flag not 0 or 1, or set on a voxel that is not occupied, and a last-miss camera
  // neither finite nor all NaN, or on a voxel that is not confirmed). The no-return counts start at
  // 0 (restoreNoReturnFrames).
  void restore(std::vector<float> log_odds, std::vector<std::uint8_t> state,
               std::vector<std::int64_t> slot_voxel, std::vector<double> covariance,
               std::vector<std::uint8_t> num_views, std::vector<Eigen::Vector3f> views,
               std::vector<Eigen::Vector3f> surface_points, std::vector<std::uint8_t> confirmed,
               std::vector<Eigen::Vector3f> miss_cameras);

  bool operator==(const VoxelGrid& o) const;

 private:
  Box box_;
  MapOptions options_;
  double voxel_size_m_;
  Eigen::Vector3d origin_;
  GridAlignment alignment_ = GridAlignment::OctoMapLattice;
  int nx_, ny_, nz_;
  int max_views_;
  int ground_layer_;
  float threshold_log_odds_;

  void updateInformation(std::int32_t s);

  std::vector<float> log_odds_;
  std::vector<std::uint8_t> state_;
  std::vector<std::int32_t> surface_slot_;

  std::vector<std::int64_t> slot_voxel_;
  std::vector<double> covariance_;
  std::vector<double> surface_information_;
  std::vector<std::uint8_t> num_views_;
  std::vector<Eigen::Vector3f> views_;
  std::vector<Eigen::Vector3f> surface_point_;
  std::vector<std::uint8_t> confirmed_;
  std::vector<Eigen::Vector3f> miss_camera_;
  std::vector<std::uint8_t> no_return_;

  struct Stamp {
    std::uint64_t id = next();
    std::uint64_t revision = 0;
    std::uint64_t occupancy_revision = 0;
    Stamp() = default;
    Stamp(const Stamp&) : id(next()) {}
    Stamp& operator=(const Stamp&) {
      id = next();
      revision = 0;
      occupancy_revision = 0;
      return *this;
    }
    static std::uint64_t next() {
      static std::atomic<std::uint64_t> counter{0};
      return ++counter;
    }
  };
  Stamp stamp_;
};

}  // namespace vantage
