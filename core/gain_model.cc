#include "core/gain_model.h"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "core/gain_policies.h"
#include "core/gain_walk.h"

namespace vantage {

void GainScratch::beginFrame(std::int64_t n) {
  visited.assign(static_cast<std::size_t>((n + 63) / 64), 0);  // no allocation once sized
}

const std::uint8_t* GainScratch::freeDistance(const VoxelGrid& g) {
  if (free_distance_grid == g.instanceId() && free_distance_revision == g.stateRevision() &&
      static_cast<std::int64_t>(free_distance.size()) == g.size())
    return free_distance.data();
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  free_distance.resize(static_cast<std::size_t>(g.size()));
  const std::uint8_t* st = g.stateArray().data();
  std::uint8_t* d = free_distance.data();
  for (std::int64_t i = 0; i < g.size(); ++i)
    d[i] = st[i] == static_cast<std::uint8_t>(VoxelState::Free) ? 255 : 0;
  // Two-pass chamfer with unit weights over the 26-neighbourhood: exact Chebyshev distance.
  auto pass = [&](int sgn) {
    const int z0 = sgn > 0 ? 0 : nz - 1, y0 = sgn > 0 ? 0 : ny - 1, x0 = sgn > 0 ? 0 : nx - 1;
    for (int z = z0; z >= 0 && z < nz; z += sgn)
      for (int y = y0; y >= 0 && y < ny; y += sgn)
        for (int x = x0; x >= 0 && x < nx; x += sgn) {
          const std::int64_t i = g.index(x, y, z);
          int best = d[i];
          if (best == 0) continue;
          for (int dz = -1; dz <= 0; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
              for (int dx = -1; dx <= 1; ++dx) {
                if (dz == 0 && (dy > 0 || (dy == 0 && dx >= 0))) continue;  // causal half only
                const int xx = x + sgn * dx, yy = y + sgn * dy, zz = z + sgn * dz;
                if (xx < 0 || yy < 0 || zz < 0 || xx >= nx || yy >= ny || zz >= nz) continue;
                best = std::min(best, d[g.index(xx, yy, zz)] + 1);
              }
          d[i] = static_cast<std::uint8_t>(best);
        }
  };
  pass(+1);
  pass(-1);
  free_distance_grid = g.instanceId();
  free_distance_revision = g.stateRevision();
  return free_distance.data();
}

std::vector<Eigen::Vector3d> gainRayDirections(int rays_per_axis, double fov_deg) {
  const int r = std::max(1, rays_per_axis);
  const double f = 0.5 * r / std::tan(0.5 * degToRad(fov_deg));
  std::vector<Eigen::Vector3d> rays;
  rays.reserve(static_cast<std::size_t>(r) * r);
  for (int row = 0; row < r; ++row)
    for (int col = 0; col < r; ++col)
      rays.push_back(Eigen::Vector3d((col + 0.5 - 0.5 * r) / f, (row + 0.5 - 0.5 * r) / f, 1.0).normalized());
  return rays;
}

namespace {

// A voxel of the dense grid as a policy sample (gain_policies.h); all but the state is lazy.
struct DenseSample {
  const VoxelGrid* g = nullptr;
  std::uint64_t* visited = nullptr;
  const Eigen::Vector3d* shift = nullptr;
  double res = 0.5;
  std::int64_t i = 0;
  int key[3] = {0, 0, 0};
  VoxelState st = VoxelState::Unknown;

  VoxelState state() const { return st; }
  float logOdds() const { return g->logOddsArray()[static_cast<std::size_t>(i)]; }
  bool firstVisit() {
    std::uint64_t& word = visited[i >> 6];
    const std::uint64_t bit = std::uint64_t{1} << (i & 63);
    if (word & bit) return false;
    word |= bit;
    return true;
  }
  Eigen::Vector3d center() const {
    return Eigen::Vector3d((key[0] + 0.5) * res, (key[1] + 0.5) * res, (key[2] + 0.5) * res) + *shift;
  }
  std::int32_t slotOf() const { return st == VoxelState::Occupied ? g->slot(i) : -1; }
  const double* information() const {
    const std::int32_t s = slotOf();
    return s < 0 ? nullptr : g->surfaceInformationArray().data() + kInformationEigenSize * static_cast<std::size_t>(s);
  }
  const Eigen::Vector3f* views() const {
    const std::int32_t s = slotOf();
    return s < 0 ? nullptr : g->viewArray().data() + static_cast<std::size_t>(s) * g->maxViews();
  }
  int numViews() const {
    const std::int32_t s = slotOf();
    return s < 0 ? 0 : g->numViews(s);
  }
};

// Clips the ray o + t dir, t in [0, range], to the box [lo, hi]; false when it misses the box.
// Otherwise `start` is one voxel before the entry point (or o inside the box): walking from there
// meets the same voxels inside the box as walking from o.
bool clipToBox(const Eigen::Vector3f& o, const Eigen::Vector3f& dir, float range, const Eigen::Vector3d& lo,
               const Eigen::Vector3d& hi, double res, Eigen::Vector3f* start) {
  double t0 = 0.0, t1 = range;
  for (int a = 0; a < 3; ++a) {
    const double oa = o[a], da = dir[a];
    if (std::abs(da) < 1e-12) {
      if (oa < lo[a] || oa > hi[a]) return false;
      continue;
    }
    const double inv = 1.0 / da;
    const double ta = (lo[a] - oa) * inv, tb = (hi[a] - oa) * inv;
    t0 = std::max(t0, std::min(ta, tb));
    t1 = std::min(t1, std::max(ta, tb));
  }
  if (t0 > t1) return false;
  const double t_start = std::max(0.0, t0 - res);
  *start = t_start > 0 ? Eigen::Vector3f(o + dir * static_cast<float>(t_start)) : o;
  return true;
}

// A rectangle of the image plane (camera x / z, y / z) that holds the camera image of a box; the
// whole plane unless the box is all in front of the camera.
struct ImageBounds {
  double u0 = -1e300, u1 = 1e300, v0 = -1e300, v1 = 1e300;
  // A camera-frame direction (z > 0) inside the rectangle.
  bool contains(const Eigen::Vector3d& d) const {
    return d.x() >= u0 * d.z() && d.x() <= u1 * d.z() && d.y() >= v0 * d.z() && d.y() <= v1 * d.z();
  }
};

// The bounding rectangle of the images of the box's corners, seen from o with rotation R (world
// from camera): the image of a box in front of the camera is the convex hull of its corners'
// images, so a ray outside the rectangle misses the box. The margin is far above rounding.
ImageBounds boxImageBounds(const Eigen::Matrix3d& R, const Eigen::Vector3d& o, const Eigen::Vector3d& lo,
                           const Eigen::Vector3d& hi) {
  ImageBounds b;
  double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(), (c & 4) ? hi.z() : lo.z());
    const Eigen::Vector3d q = R.transpose() * (corner - o);
    if (!(q.z() > 1e-3)) return b;  // a corner behind the camera: no bound
    umin = std::min(umin, q.x() / q.z());
    umax = std::max(umax, q.x() / q.z());
    vmin = std::min(vmin, q.y() / q.z());
    vmax = std::max(vmax, q.y() / q.z());
  }
  constexpr double kMargin = 1e-4;  // image-plane units (rad near the axis)
  b.u0 = umin - kMargin;
  b.u1 = umax + kMargin;
  b.v0 = vmin - kMargin;
  b.v1 = vmax + kMargin;
  return b;
}

template <class Policy>
double denseFrameGain(const VoxelGrid& g, const Policy& policy, const std::vector<Eigen::Vector3d>& rays,
                      double r_max, const Pose& view, GainScratch& scratch) {
  const detail::DdaFrame f(g);
  scratch.beginFrame(g.size());
  const std::uint8_t* state = g.stateArray().data();
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const int ox = f.key_offset.x(), oy = f.key_offset.y(), oz = f.key_offset.z();
  const Eigen::Matrix3d R = rotationWorldCamera(view.yaw_rad, view.pitch_rad);
  const Eigen::Vector3f o = f.toFrame(view.position_m);
  const float range = static_cast<float>(r_max);
  typename Policy::Frame frame;
  frame.view_m = view.position_m;
  std::int64_t steps = 0;
  // The paper's gain skips free space (the same voxels reach the policy, in fewer steps).
  constexpr bool kSkipFree = std::is_same<Policy, detail::ExpectedUncertaintyPolicy>::value;
  const std::uint8_t* free_distance = kSkipFree ? scratch.freeDistance(g) : nullptr;
  const int origin_key[3] = {f.keyOf(o.x()), f.keyOf(o.y()), f.keyOf(o.z())};  // shared by unclipped rays
  detail::SkippingWalk walk;
  {
    const int offset[3] = {ox, oy, oz}, n[3] = {nx, ny, nz};
    walk.setGrid(offset, n);
  }
  DenseSample s;
  s.g = &g;
  s.visited = scratch.visited.data();
  s.shift = &f.shift_m;
  s.res = f.res;
  // The grid's bounds in the DDA frame: each ray is walked only from just before it enters the
  // box (space outside the box adds nothing), which saves the steps of views outside the box.
  const Eigen::Vector3d lo = f.key_offset.cast<double>() * f.res;
  const Eigen::Vector3d hi = lo + Eigen::Vector3d(nx, ny, nz) * f.res;
  // From a view inside the box every ray starts at the view; from outside, rays outside the box's
  // camera image are dropped before clipping.
  const bool inside = (o.cast<double>().array() >= lo.array()).all() && (o.cast<double>().array() <= hi.array()).all();
  const ImageBounds bounds = inside ? ImageBounds{} : boxImageBounds(R, o.cast<double>(), lo, hi);
  for (const auto& d : rays) {
    if (!bounds.contains(d)) continue;
    const Eigen::Vector3f dir = (R * d).cast<float>();
    Eigen::Vector3f start = o;
    if (!inside && !clipToBox(o, dir, range, lo, hi, f.res, &start)) continue;  // the ray misses the box
    typename Policy::Ray ray;
    policy.beginRay(ray);
    const Eigen::Vector3f end = o + dir * range;
    if constexpr (kSkipFree) {
      if (walk.start(f, start, end, start == o ? origin_key : nullptr)) {
        const auto non_free = [&](std::int64_t i, const int* key) {
          s.i = i;
          s.st = static_cast<VoxelState>(state[i]);
          s.key[0] = key[0];
          s.key[1] = key[1];
          s.key[2] = key[2];
          return policy.visit(s, ray, frame);
        };
        while (walk.step(free_distance, steps, non_free)) {
        }
      }
    } else {
      bool entered = false;
      detail::walkOctoRay(f, start, end, [&](int kx, int ky, int kz) {
        const int ix = kx - ox, iy = ky - oy, iz = kz - oz;
        if (static_cast<unsigned>(ix) >= static_cast<unsigned>(nx) ||
            static_cast<unsigned>(iy) >= static_cast<unsigned>(ny) ||
            static_cast<unsigned>(iz) >= static_cast<unsigned>(nz))
          return !entered;
        entered = true;
        ++steps;
        s.i = ix + static_cast<std::int64_t>(nx) * (iy + static_cast<std::int64_t>(ny) * iz);
        s.st = static_cast<VoxelState>(state[s.i]);
        s.key[0] = kx;
        s.key[1] = ky;
        s.key[2] = kz;
        return policy.visit(s, ray, frame);
      });
    }
    policy.endRay(ray, frame);
  }
  scratch.voxel_steps += steps;
  return policy.value(frame);
}

template <class Policy>
class DenseGainModel final : public GainModel {
 public:
  DenseGainModel(const char* name, bool baseline, Policy policy, std::vector<Eigen::Vector3d> rays,
                 double r_max)
      : name_(name), baseline_(baseline), policy_(policy), rays_(std::move(rays)), r_max_(r_max) {}
  const char* name() const override { return name_; }
  bool isBaseline() const override { return baseline_; }
  double frameGain(const VoxelGrid& grid, const Pose& view, GainScratch& scratch) const override {
    return denseFrameGain(grid, policy_, rays_, r_max_, view, scratch);
  }
  double expectedGain(const VoxelGrid& grid, const std::vector<Pose>& views,
                      GainScratch& scratch) const override {
    double sum = 0;
    for (const auto& v : views) sum += denseFrameGain(grid, policy_, rays_, r_max_, v, scratch);
    return sum;
  }

 private:
  const char* name_;
  bool baseline_;
  Policy policy_;
  std::vector<Eigen::Vector3d> rays_;
  double r_max_;
};

}  // namespace

std::unique_ptr<GainModel> makeGainModel(const GainOptions& gain, const CameraOptions& camera,
                                         const MapOptions& map) {
  gain.validate();
  camera.validate();
  map.validate();
  const detail::PolicyParams p = detail::policyParams(gain, detail::depthModelOf(camera, map));
  std::unique_ptr<GainModel> model;
  const char* name = nullptr;
  for (const auto& n : gainModelNames())
    if (n == gain.model) name = n.c_str();
  detail::withPolicy(gain.model, p, [&](auto policy) {
    using P = decltype(policy);
    model = std::make_unique<DenseGainModel<P>>(name, gain.model != "expected_uncertainty", policy,
                                                gainRayDirections(gain.rays_per_axis, camera.fov_deg),
                                                camera.max_range_m);
  });
  if (!model) failOption("gain.model", gain.model, "has no implementation");
  return model;
}

}  // namespace vantage
