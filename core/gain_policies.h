#pragma once
// Internal: the per-ray logic of every gain model (MODEL.md sections 5 and 9), written once and
// driven by two walkers: the dense grid (gain_model.cc) and the OctoMap tree (reference_gain.cc).
// A walker feeds each voxel of a ray, in order, as a VoxelSample; a policy accumulates.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include <Eigen/Core>
#include <Eigen/LU>

#include "core/camera.h"
#include "core/covariance_intersection.h"
#include "core/depth_uncertainty.h"
#include "core/gain_model.h"
#include "core/gain_options.h"
#include "core/rank_one_ci.h"
#include "core/voxel_grid.h"

namespace vantage::detail {

// A walker hands each voxel of a ray to a policy as a "sample" S with:
//   VoxelState state() const; float logOdds() const; Eigen::Vector3d center() const;
//   bool firstVisit();  // true the first time it is asked for this voxel in this frame (marks it)
//   const double* information() const; const Eigen::Vector3f* views() const; int numViews() const;
//   (surface data of an occupied voxel: VoxelGrid::surfaceInformationArray's values, stored
//   views; null / 0 if none)
//   int noReturnFrames() const;  // VoxelGrid::noReturnFrames of the voxel
// Everything is evaluated lazily, so that free space costs only the state read.

struct PolicyParams {
  DepthModel depth{1.0, 1093.8, 1e7};  // sigma_img, f, sigma_max^2
  double min_visibility = 0.05;
  double unknown_occupancy = 0.5;
  double proximity_max_distance_m = 2.0;
  int num_rays = 1;
  int no_return_frames = 0;  // GainOptions::no_return_frames (0: off)
  // The occupied-voxel gain through the rank-one CI of core/rank_one_ci.h (the dense engine);
  // false: the general 3x3 closed form on formed matrices (the OctoMap reference). Same value.
  bool rank_one_ci = true;
};

// The camera constants of the gain (options validated by the caller).
inline DepthModel depthModelOf(const CameraOptions& camera, const MapOptions& map) {
  return DepthModel(camera.sigma_img_px, camera.modelFocalPx(), map.sigma_max_sq_m2);
}
// The parameters of every policy from the gain options and the camera constants.
inline PolicyParams policyParams(const GainOptions& gain, const DepthModel& depth) {
  PolicyParams p;
  p.depth = depth;
  p.min_visibility = gain.min_visibility;
  p.unknown_occupancy = gain.unknown_occupancy;
  p.proximity_max_distance_m = gain.proximity_max_distance_m;
  p.num_rays = gain.rays_per_axis * gain.rays_per_axis;
  p.no_return_frames = gain.no_return_frames;
  return p;
}

// docs/model.md 27: an unknown voxel with `count` no-return frames is expected empty under the
// threshold GainOptions::no_return_frames (0: never).
inline bool expectedEmpty(int count, int no_return_frames) {
  return (no_return_frames > 0) & (count >= no_return_frames);
}

inline double occupancyOf(VoxelState state, float log_odds, double p_unknown) {
  if (state == VoxelState::Unknown) return p_unknown;
  return 1.0 / (1.0 + std::exp(-static_cast<double>(log_odds)));
}
template <class S>
inline double occupancyOf(const S& s, double p_unknown) {
  if (s.state() == VoxelState::Unknown) return p_unknown;
  return occupancyOf(s.state(), s.logOdds(), p_unknown);
}
inline double entropyOf(double p) {
  if (!(p > 0.0) || !(p < 1.0)) return 0.0;
  return -p * std::log(p) - (1.0 - p) * std::log(1.0 - p);
}
enum class Band { Free, Unknown, Occupied };
inline Band bandOf(double p) { return p < 0.2 ? Band::Free : (p > 0.8 ? Band::Occupied : Band::Unknown); }

// Whether a voxel is passable under `rule` (GainScratch::octantDistance): the very tests the
// policies below make, so that a voxel the walk passes is one whose visit would only have passed
// it (docs/model.md 28). A policy with a rule other than None also says, with skipping(ray),
// whether its ray may still pass voxels, and records with passed(ray) that it passed some.
inline bool passableVoxel(PassRule rule, VoxelState state, float log_odds, int no_return, int no_return_frames,
                          double p_unknown) {
  switch (rule) {
    case PassRule::None:
      return false;
    case PassRule::FreeState:
      return state == VoxelState::Free || (state == VoxelState::Unknown && expectedEmpty(no_return, no_return_frames));
    case PassRule::BelowOccupiedBand:
      return bandOf(occupancyOf(state, log_odds, p_unknown)) != Band::Occupied;
    case PassRule::FreeBand:
      return bandOf(occupancyOf(state, log_odds, p_unknown)) == Band::Free;
  }
  return false;
}

// MODEL 5: gain of an unknown voxel at range r, 1/2 ln(det(smax I) / det(Sigma_first)): Sigma_first
// has sigma_max^2 along the ray and sigma_lat^2 = (r sigma_img / f)^2 twice across it, so the
// gain is ln(sigma_max^2 / sigma_lat^2). Takes r^2.
inline double unknownVoxelGain(double range_sq_m2, const PolicyParams& p) {
  return std::log(p.depth.sigma_max_sq * acrossInformation(range_sq_m2, p.depth));
}

// MODEL 5: gain of fusing the best pair estimate of a new view c_k into an occupied voxel: the
// largest gain over its stored views c_i of the pair (c_i, c_k), or of the single view c_k when
// none is stored. The gain of a pair is max(0, 1/2 ln(det M / det A)), M the CI fusion of A and
// the pair's information; ln is increasing, so the best pair is the one with the largest det M.
template <class S>
inline double occupiedVoxelGainRankOne(const S& s, const Eigen::Vector3d& c_k, const PolicyParams& p) {
  const double* info = s.information();
  double unknown[kInformationEigenSize];
  if (info == nullptr) {
    informationEigenIsotropic(p.depth.sigma_max_sq, unknown);
    info = unknown;
  }
  if (!informationValid(info)) return 0.0;
  const double det_a = info[6];
  const Eigen::Vector3d x = s.center();
  const int num_views = s.numViews();
  const Eigen::Vector3f* views = s.views();
  double best_det = 0.0;
  if (num_views == 0) {
    const RankOneInformation b = singleViewInformationParts(x, c_k, p.depth);
    best_det = rankOneCiMaxDeterminant(info, b.along, b.across, b.d);
  }
  // pairInformationParts for each stored view, without normalising the ray: d only enters as
  // (q_j . xi)^2 / |xi|^2.
  const Eigen::Vector3d a = x - c_k;
  for (int k = 0; k < num_views; ++k) {
    const Eigen::Vector3d c_i = views[k].cast<double>();
    const Eigen::Vector3d xi = x - c_i;
    const double xi2 = xi.squaredNorm();
    double det;
    if (xi2 > 1e-24) {
      const double along = 1.0 / std::max(depthVarianceOf(xi, a, xi2, p.depth), 1e-12);
      det = rankOneCiMaxDeterminant(info, along, acrossInformation(xi2, p.depth), xi, 1.0 / xi2);
    } else {
      const RankOneInformation b = pairInformationParts(x, c_i, c_k, p.depth);
      det = rankOneCiMaxDeterminant(info, b.along, b.across, b.d);
    }
    best_det = std::max(best_det, det);
  }
  if (!(best_det > det_a)) return 0.0;
  return 0.5 * std::log(best_det / det_a);
}

// The same on formed 3x3 matrices with the general closed form (closedFormCiWeight).
template <class S>
inline double occupiedVoxelGainGeneral(const S& s, const Eigen::Vector3d& c_k, const PolicyParams& p) {
  const double* info = s.information();
  const Eigen::Matrix3d A =
      info != nullptr ? informationMatrix(info) : Eigen::Matrix3d(Eigen::Matrix3d::Identity() / p.depth.sigma_max_sq);
  const double det_a = A.determinant();
  if (!(det_a > 0)) return 0.0;
  const Eigen::Vector3d x = s.center();
  double best_det = 0.0;
  auto consider = [&](const Eigen::Matrix3d& B) {
    double det_m = 0.0;
    closedFormCiWeight(A, B, &det_m);
    if (det_m > best_det) best_det = det_m;
  };
  const int num_views = s.numViews();
  const Eigen::Vector3f* views = s.views();
  if (num_views == 0) {
    consider(singleViewInformation(x, c_k, p.depth));
  } else {
    for (int k = 0; k < num_views; ++k) consider(pairInformation(x, views[k].cast<double>(), c_k, p.depth));
  }
  if (!(best_det > det_a)) return 0.0;
  return 0.5 * std::log(best_det / det_a);
}

template <class S>
[[gnu::noinline]] double occupiedVoxelGain(const S& s, const Eigen::Vector3d& c_k, const PolicyParams& p) {
  return p.rank_one_ci ? occupiedVoxelGainRankOne(s, c_k, p) : occupiedVoxelGainGeneral(s, c_k, p);
}

// ---- expected_uncertainty (the paper's, MODEL 5) ----
struct ExpectedUncertaintyPolicy {
  static constexpr PassRule kPass = PassRule::FreeState;  // passes free and expected-empty voxels
  PolicyParams p;
  // The unknown voxels' gains p_vis (ln(sigma_max^2 / k^2) - ln r^2), k = sigma_img / f, summed per
  // visibility class: the j-th unknown voxel of a ray has p_vis = (1 - p_unknown)^j whatever the
  // ray, so each class keeps its count and the product of its r^2 (as mantissa and binary
  // exponent) and a frame takes one logarithm per class instead of one per voxel. The same sum to
  // rounding; a clamped sigma_lat^2 (or a class beyond kClasses) is added on its own.
  static constexpr int kClasses = 24;
  struct Ray {
    double p_vis = 1.0;
    int j = 0;  // unknown voxels met so far
  };
  struct Frame {
    double sum = 0.0;
    Eigen::Vector3d view_m;
    int count[kClasses] = {};
    int exponent[kClasses] = {};
    double product[kClasses];
    double p_vis[kClasses];
    Frame() {
      for (int j = 0; j < kClasses; ++j) product[j] = p_vis[j] = 1.0;
    }
  };
  void beginRay(Ray& r) const { r = Ray{}; }
  template <class S>
  bool visit(S& s, Ray& r, Frame& f) const {
    switch (s.state()) {
      case VoxelState::Free:
        return true;
      case VoxelState::Occupied:
        if (s.firstVisit()) f.sum += occupiedVoxelGain(s, f.view_m, p);
        return false;
      case VoxelState::Unknown:
        break;
    }
    if (expectedEmpty(s.noReturnFrames(), p.no_return_frames)) return true;  // passed like free space
    if (s.firstVisit()) {
      const double r2 = (s.center() - f.view_m).squaredNorm();
      const double lat = r2 * p.depth.lat_per_r2;
      if (r.j < kClasses && lat > 1e-12 && lat < p.depth.sigma_max_sq) {
        ++f.count[r.j];
        f.p_vis[r.j] = r.p_vis;
        double& m = f.product[r.j];
        m *= r2;
        if (!(m < 1e200 && m > 1e-200)) {
          int e = 0;
          m = std::frexp(m, &e);
          f.exponent[r.j] += e;
        }
      } else {
        f.sum += r.p_vis * unknownVoxelGain(r2, p);
      }
    }
    r.p_vis *= 1.0 - p.unknown_occupancy;
    ++r.j;
    return r.p_vis >= p.min_visibility;
  }
  bool skipping(const Ray&) const { return true; }
  void passed(Ray&) const {}
  void endRay(Ray&, Frame&) const {}
  double value(const Frame& f) const {
    const double per_voxel = std::log(p.depth.sigma_max_sq / p.depth.lat_per_r2);
    double sum = f.sum;
    for (int j = 0; j < kClasses; ++j) {
      if (f.count[j] == 0) continue;
      const double ln_product = std::log(f.product[j]) + f.exponent[j] * 0.69314718055994530942;
      sum += f.p_vis[j] * (f.count[j] * per_voxel - ln_product);
    }
    return sum;
  }
};

// ---- occlusion_aware / unobserved_voxel (Isler et al.) ----
template <bool kUnknownOnly>
struct VisibilityEntropyPolicy {
  static constexpr PassRule kPass = PassRule::None;
  PolicyParams p;
  struct Ray { double p_vis = 1.0; };
  struct Frame { double sum = 0.0; Eigen::Vector3d view_m; };
  void beginRay(Ray& r) const { r.p_vis = 1.0; }
  template <class S>
  bool visit(S& s, Ray& r, Frame& f) const {
    const double occ = occupancyOf(s, p.unknown_occupancy);
    const Band b = bandOf(occ);
    if ((!kUnknownOnly || b == Band::Unknown) && s.firstVisit()) f.sum += r.p_vis * entropyOf(occ);
    r.p_vis *= 1.0 - occ;
    return b != Band::Occupied && r.p_vis >= p.min_visibility;
  }
  void endRay(Ray&, Frame&) const {}
  double value(const Frame& f) const { return f.sum; }
};

// ---- rear_side_voxel ----
struct RearSideVoxelPolicy {
  static constexpr PassRule kPass = PassRule::None;
  PolicyParams p;
  struct Ray { bool prev_unknown = false; };
  struct Frame { double sum = 0.0; Eigen::Vector3d view_m; };
  void beginRay(Ray& r) const { r.prev_unknown = false; }
  template <class S>
  bool visit(S& s, Ray& r, Frame& f) const {
    const Band b = bandOf(occupancyOf(s, p.unknown_occupancy));
    if (b == Band::Occupied) {
      if (r.prev_unknown && s.firstVisit()) f.sum += 1.0;
      return false;
    }
    r.prev_unknown = b == Band::Unknown;
    return true;
  }
  void endRay(Ray&, Frame&) const {}
  double value(const Frame& f) const { return f.sum; }
};

// ---- rear_side_entropy ----
struct RearSideEntropyPolicy {
  static constexpr PassRule kPass = PassRule::None;
  PolicyParams p;
  struct Ray { double p_vis = 1.0, run = 0.0; };
  struct Frame { double sum = 0.0; Eigen::Vector3d view_m; };
  void beginRay(Ray& r) const { r = Ray{}; }
  template <class S>
  bool visit(S& s, Ray& r, Frame& f) const {
    const double occ = occupancyOf(s, p.unknown_occupancy);
    const Band b = bandOf(occ);
    if (b == Band::Occupied) {
      f.sum += r.run;
      return false;
    }
    if (b == Band::Unknown) {
      r.run += r.p_vis * entropyOf(occ);
    } else {
      r.run = 0.0;
    }
    r.p_vis *= 1.0 - occ;
    return true;
  }
  void endRay(Ray&, Frame&) const {}
  double value(const Frame& f) const { return f.sum; }
};

// ---- proximity_count ----
struct ProximityCountPolicy {
  // Up to its surface a ray only looks for a voxel above the unknown band; behind it, it reads
  // every voxel.
  static constexpr PassRule kPass = PassRule::BelowOccupiedBand;
  PolicyParams p;
  struct Ray { bool behind = false; double t_surface = 0.0; };
  struct Frame { double sum = 0.0; Eigen::Vector3d view_m; };
  void beginRay(Ray& r) const { r = Ray{}; }
  bool skipping(const Ray& r) const { return !r.behind; }
  void passed(Ray&) const {}
  template <class S>
  bool visit(S& s, Ray& r, Frame& f) const {
    const Band b = bandOf(occupancyOf(s, p.unknown_occupancy));
    const double t = (s.center() - f.view_m).norm();
    if (!r.behind) {
      if (b == Band::Occupied) {
        r.behind = true;
        r.t_surface = t;
      }
      return true;
    }
    const double behind_m = t - r.t_surface;
    if (behind_m > p.proximity_max_distance_m) return false;
    if (b == Band::Unknown && s.firstVisit())
      f.sum += std::max(0.0, 1.0 - behind_m / p.proximity_max_distance_m);
    return true;
  }
  void endRay(Ray&, Frame&) const {}
  double value(const Frame& f) const { return f.sum; }
};

// ---- vasquez_gomez (area factor) ----
inline double areaFactor(double x, double a) {
  if (x <= a) return -2.0 * x * x * x / (a * a * a) + 3.0 * x * x / (a * a);
  const double am1 = a - 1.0;
  return (-2.0 * x * x * x + (3.0 * a + 3.0) * x * x - 6.0 * a * x + (3.0 * a - 1.0)) / (am1 * am1 * am1);
}
struct VasquezGomezPolicy {
  // A ray is classed by its first voxel out of the free band, and by whether a free one came first.
  static constexpr PassRule kPass = PassRule::FreeBand;
  PolicyParams p;
  struct Ray { bool seen_free = false; };
  struct Frame { double occupied = 0, occplane = 0, unobserved = 0; Eigen::Vector3d view_m; };
  void beginRay(Ray& r) const { r.seen_free = false; }
  bool skipping(const Ray&) const { return true; }
  void passed(Ray& r) const { r.seen_free = true; }
  template <class S>
  bool visit(S& s, Ray& r, Frame& f) const {
    const Band b = bandOf(occupancyOf(s, p.unknown_occupancy));
    if (b == Band::Free) {
      r.seen_free = true;
      return true;
    }
    if (b == Band::Occupied) {
      f.occupied += 1;
    } else if (r.seen_free) {
      f.occplane += 1;
    } else {
      f.unobserved += 1;
    }
    return false;
  }
  void endRay(Ray&, Frame&) const {}
  double value(const Frame& f) const {
    const double n = p.num_rays;
    return areaFactor(f.occupied / n, 0.2) + areaFactor(f.occplane / n, 0.8);
  }
};

// ---- average_entropy ----
struct AverageEntropyPolicy {
  static constexpr PassRule kPass = PassRule::None;
  PolicyParams p;
  struct Ray { double h = 0.0; int n = 0; };
  struct Frame { double sum = 0.0; int rays = 0; Eigen::Vector3d view_m; };
  void beginRay(Ray& r) const { r = Ray{}; }
  template <class S>
  bool visit(S& s, Ray& r, Frame& f) const {
    const double occ = occupancyOf(s, p.unknown_occupancy);
    r.h += entropyOf(occ);
    r.n += 1;
    if (bandOf(occ) == Band::Occupied) {
      f.sum += r.h / r.n;
      f.rays += 1;
      return false;
    }
    return true;
  }
  void endRay(Ray&, Frame&) const {}
  double value(const Frame& f) const { return f.rays > 0 ? f.sum / f.rays : 0.0; }
};

// Calls fn(policy) with the policy of `model` (a name of gainModelNames()); returns false when
// the name is unknown.
template <class Fn>
bool withPolicy(const std::string& model, const PolicyParams& p, Fn&& fn) {
  if (model == "expected_uncertainty") { fn(ExpectedUncertaintyPolicy{p}); return true; }
  if (model == "occlusion_aware") { fn(VisibilityEntropyPolicy<false>{p}); return true; }
  if (model == "unobserved_voxel") { fn(VisibilityEntropyPolicy<true>{p}); return true; }
  if (model == "rear_side_voxel") { fn(RearSideVoxelPolicy{p}); return true; }
  if (model == "rear_side_entropy") { fn(RearSideEntropyPolicy{p}); return true; }
  if (model == "proximity_count") { fn(ProximityCountPolicy{p}); return true; }
  if (model == "vasquez_gomez") { fn(VasquezGomezPolicy{p}); return true; }
  if (model == "average_entropy") { fn(AverageEntropyPolicy{p}); return true; }
  return false;
}

}  // namespace vantage::detail
