#include "core/gain_model.h"

#include <algorithm>
#include <cmath>

#include "core/gain_policies.h"
#include "core/gain_walk.h"

namespace vantage {

void GainScratch::beginFrame(std::int64_t n) {
  visited.assign(static_cast<std::size_t>((n + 63) / 64), 0);  // no allocation once sized
}

const std::uint8_t* GainScratch::octantDistance(const VoxelGrid& g, PassRule rule, int no_return_frames,
                                                double unknown_occupancy) {
  const std::int64_t n = g.size();
  OctantKey key;
  key.grid = g.instanceId();
  key.rule = rule;
  if (rule == PassRule::FreeState) {
    key.revision = g.stateRevision();
    key.no_return_frames = no_return_frames;
  } else {  // the band rules read occupancies, not counts
    key.revision = g.occupancyRevision();
    key.unknown_occupancy = unknown_occupancy;
  }
  if (octant_distance && octant_key == key && static_cast<std::int64_t>(octant_distance->size()) == 8 * n)
    return octant_distance->data();
  // Shared fields are never written: another scratch may be reading them.
  if (!octant_distance || octant_distance.use_count() > 1) octant_distance = std::make_shared<OctantFields>();
  octant_distance->resize(static_cast<std::size_t>(8 * n));
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const std::uint8_t* st = g.stateArray().data();
  const std::uint8_t* nr = g.noReturnArray().data();
  const float* lo = g.logOddsArray().data();
  // The passable voxels are the same for every octant, so found once.
  std::vector<std::uint8_t> passable(static_cast<std::size_t>(n)), others(static_cast<std::size_t>(nx));
  for (std::int64_t i = 0; i < n; ++i)
    passable[i] = detail::passableVoxel(rule, static_cast<VoxelState>(st[i]), lo[i], nr[i], no_return_frames,
                                        unknown_occupancy);
  for (int o = 0; o < 8; ++o) {
    const int sx = (o & 1) ? -1 : 1, sy = (o & 2) ? -1 : 1, sz = (o & 4) ? -1 : 1;
    std::uint8_t* e = octant_distance->data() + o * n;
    // E(v) = 1 + min of E over the 7 voxels v + (a sx, b sy, c sz), a, b, c in {0, 1} not all 0
    // (outside the grid: no bound), so v's neighbours towards the octant come first. The six
    // neighbours in rows already done are taken first over the whole row (a loop the compiler
    // vectorises), then the one in this row, x by x.
    for (int zc = 0; zc < nz; ++zc) {
      const int z = sz > 0 ? nz - 1 - zc : zc;
      const bool hz = z + sz >= 0 && z + sz < nz;
      for (int yc = 0; yc < ny; ++yc) {
        const int y = sy > 0 ? ny - 1 - yc : yc;
        const bool hy = y + sy >= 0 && y + sy < ny;
        const std::uint8_t* pass = passable.data() + g.index(0, y, z);
        std::uint8_t* row = e + g.index(0, y, z);
        std::uint8_t* m = others.data();
        std::fill(m, m + nx, std::uint8_t{254});
        for (const std::uint8_t* r : {hy ? e + g.index(0, y + sy, z) : nullptr, hz ? e + g.index(0, y, z + sz) : nullptr,
                                      hy && hz ? e + g.index(0, y + sy, z + sz) : nullptr}) {
          if (r == nullptr) continue;
          for (int x = 0; x < nx; ++x) m[x] = std::min(m[x], r[x]);
          if (sx > 0) {
            for (int x = 0; x + 1 < nx; ++x) m[x] = std::min(m[x], r[x + 1]);
          } else {
            for (int x = 1; x < nx; ++x) m[x] = std::min(m[x], r[x - 1]);
          }
        }
        if (sx > 0) {
          std::uint8_t next = 254;  // E of x + 1 (none beyond the grid)
          for (int x = nx - 1; x >= 0; --x)
            next = row[x] = !pass[x] ? std::uint8_t{0} : static_cast<std::uint8_t>(std::min(m[x], next) + 1);
        } else {
          std::uint8_t next = 254;
          for (int x = 0; x < nx; ++x)
            next = row[x] = !pass[x] ? std::uint8_t{0} : static_cast<std::uint8_t>(std::min(m[x], next) + 1);
        }
      }
    }
  }
  octant_key = key;
  return octant_distance->data();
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
  int noReturnFrames() const { return g->noReturnFrames(i); }
};

// The part [t0, t1] of the ray o + t dir, t in [0, range], inside the box [lo, hi]; false when it
// misses the box. inv holds dir's reciprocals.
bool clipToBox(const Eigen::Vector3f& o, const Eigen::Vector3f& dir, const double inv[3], double range,
               const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double* t0_out) {
  double t0 = 0.0, t1 = range;
  for (int a = 0; a < 3; ++a) {
    const double oa = o[a];
    if (dir[a] == 0.0f) {
      if (oa < lo[a] || oa > hi[a]) return false;
      continue;
    }
    const double ta = (lo[a] - oa) * inv[a], tb = (hi[a] - oa) * inv[a];
    t0 = std::max(t0, std::min(ta, tb));
    t1 = std::min(t1, std::max(ta, tb));
  }
  *t0_out = t0;
  return t0 <= t1;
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

// Rays set up at a time: their starts (48 bytes each) stay in the first-level cache.
constexpr std::size_t kRayBatch = 256;

template <class Policy>
double denseFrameGain(const VoxelGrid& g, const Policy& policy, const std::vector<Eigen::Vector3d>& rays,
                      double r_max, const Pose& view, GainScratch& scratch, bool new_frame = true) {
  const detail::DdaFrame f(g);
  if (new_frame) scratch.beginFrame(g.size());
  const std::uint8_t* state = g.stateArray().data();
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const int ox = f.key_offset.x(), oy = f.key_offset.y(), oz = f.key_offset.z();
  const Eigen::Matrix3d R = rotationWorldCamera(view.yaw_rad, view.pitch_rad);
  const Eigen::Vector3f o = f.toFrame(view.position_m);
  const float range = static_cast<float>(r_max);
  typename Policy::Frame frame;
  frame.view_m = view.position_m;
  std::int64_t steps = 0;
  // Gains with a pass rule skip the voxels it passes (the same voxels reach the policy, in fewer
  // steps; docs/model.md 28).
  constexpr bool kSkip = Policy::kPass != PassRule::None;
  const std::uint8_t* octant_fields =
      kSkip ? scratch.octantDistance(g, Policy::kPass, policy.p.no_return_frames, policy.p.unknown_occupancy)
            : nullptr;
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
  if constexpr (kSkip) {
    // The rays' directions and entry points kRayBatch at a time, in a loop with no walk between
    // them, then their walks: the same arithmetic in the same ray order as one loop, 10 % less
    // time in `core_bench BM_PathGain/large:0` (docs/performance.md).
    auto& starts = scratch.ray_starts;
    starts.resize(std::min<std::size_t>(rays.size(), kRayBatch));
    for (std::size_t first = 0; first < rays.size(); first += kRayBatch) {
      const std::size_t last = std::min(rays.size(), first + kRayBatch);
      std::size_t count = 0;
      for (std::size_t k = first; k < last; ++k) {
        const Eigen::Vector3d& d = rays[k];
        if (!bounds.contains(d)) continue;
        const Eigen::Vector3f dir = (R * d).cast<float>();
        GainScratch::RayStart& r = starts[count];
        r.inv[0] = 1.0 / static_cast<double>(dir.x());
        r.inv[1] = 1.0 / static_cast<double>(dir.y());
        r.inv[2] = 1.0 / static_cast<double>(dir.z());
        r.t_from = 0.0;
        if (!inside && !clipToBox(o, dir, r.inv, static_cast<double>(range), lo, hi, &r.t_from))
          continue;
        r.dir[0] = dir.x();
        r.dir[1] = dir.y();
        r.dir[2] = dir.z();
        ++count;
      }
      for (std::size_t k = 0; k < count; ++k) {
        const GainScratch::RayStart& rs = starts[k];
        const Eigen::Vector3f dir(rs.dir[0], rs.dir[1], rs.dir[2]);
        typename Policy::Ray ray;
        policy.beginRay(ray);
        if (walk.startUnit(f, o, origin_key, dir, rs.inv, rs.t_from, static_cast<double>(range))) {
          const std::uint8_t* free_distance = octant_fields + walk.octant() * g.size();
          std::int64_t seen_at = steps;  // `steps` when the policy last saw a voxel of this ray
          bool go_on = true;             // its last visit's answer
          const auto visit = [&](std::int64_t i, const int* key) {
            s.i = i;
            s.st = static_cast<VoxelState>(state[i]);
            s.key[0] = key[0];
            s.key[1] = key[1];
            s.key[2] = key[2];
            seen_at = steps;
            return go_on = policy.visit(s, ray, frame);
          };
          const auto non_free = [&](std::int64_t i, const int* key) {
            if (steps - 1 > seen_at) policy.passed(ray);  // passable voxels came before this one
            return visit(i, key) && policy.skipping(ray);
          };
          while (walk.step(free_distance, steps, non_free)) {
          }
          // A policy that stopped skipping (proximity count behind its surface) sees the rest of
          // the ray voxel by voxel.
          if (go_on && !policy.skipping(ray))
            while (walk.advance()) {
              ++steps;
              if (!visit(walk.i, walk.r.key)) break;
            }
        }
        policy.endRay(ray, frame);
      }
    }
    scratch.voxel_steps += steps;
    return policy.value(frame);
  }
  // The gains without a pass rule: computeRayKeys' walk, voxel by voxel.
  for (const auto& d : rays) {
    if (!bounds.contains(d)) continue;
    const Eigen::Vector3f dir = (R * d).cast<float>();
    const double inv[3] = {1.0 / static_cast<double>(dir.x()), 1.0 / static_cast<double>(dir.y()),
                           1.0 / static_cast<double>(dir.z())};
    double t_from = 0.0;
    if (!inside && !clipToBox(o, dir, inv, static_cast<double>(range), lo, hi, &t_from))
      continue;  // the ray misses the box
    typename Policy::Ray ray;
    policy.beginRay(ray);
    // From one voxel before the entry point (or o): the same voxels inside the box as from o.
    const double t_start = std::max(0.0, t_from - f.res);
    const Eigen::Vector3f start =
        t_start > 0 ? Eigen::Vector3f(o + dir * static_cast<float>(t_start)) : o;
    const Eigen::Vector3f end = o + dir * range;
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
    policy.endRay(ray, frame);
  }
  scratch.voxel_steps += steps;
  return policy.value(frame);
}

template <class Policy>
class DenseGainModel final : public GainModel {
 public:
  DenseGainModel(const char* name, bool baseline, Policy policy, std::vector<Eigen::Vector3d> rays,
                 double r_max, bool distinct_voxels, int screen_stride)
      : name_(name), baseline_(baseline), policy_(policy), rays_(std::move(rays)), r_max_(r_max),
        distinct_voxels_(distinct_voxels) {
    const int r = static_cast<int>(std::lround(std::sqrt(static_cast<double>(rays_.size()))));
    const int stride = std::min(screen_stride, r);
    for (int row = stride / 2; row < r; row += stride)
      for (int col = stride / 2; col < r; col += stride)
        screen_rays_.push_back(rays_[static_cast<std::size_t>(row * r + col)]);
  }
  const char* name() const override { return name_; }
  bool isBaseline() const override { return baseline_; }
  double frameGain(const VoxelGrid& grid, const Pose& view, GainScratch& scratch) const override {
    return denseFrameGain(grid, policy_, rays_, r_max_, view, scratch);
  }
  double expectedGain(const VoxelGrid& grid, const std::vector<Pose>& views,
                      GainScratch& scratch) const override {
    return pathGain(grid, views, rays_, scratch);
  }
  double screenGain(const VoxelGrid& grid, const std::vector<Pose>& views, GainScratch& scratch) const override {
    return pathGain(grid, views, screen_rays_, scratch);
  }
  void prepare(const VoxelGrid& grid, GainScratch& scratch) const override {
    if constexpr (Policy::kPass != PassRule::None)
      scratch.octantDistance(grid, Policy::kPass, policy_.p.no_return_frames, policy_.p.unknown_occupancy);
  }

 private:
  const char* name_;
  bool baseline_;
  Policy policy_;
  std::vector<Eigen::Vector3d> rays_;
  double r_max_;
  bool distinct_voxels_;
  std::vector<Eigen::Vector3d> screen_rays_;

  double pathGain(const VoxelGrid& grid, const std::vector<Pose>& views,
                  const std::vector<Eigen::Vector3d>& rays, GainScratch& scratch) const {
    // GainOptions::path_gain: distinct_voxels keeps the visited bits over the views, so that a
    // voxel counts once per path, in the first view whose rays reach it.
    double sum = 0;
    if (distinct_voxels_) scratch.beginFrame(grid.size());
    for (const auto& v : views) sum += denseFrameGain(grid, policy_, rays, r_max_, v, scratch, !distinct_voxels_);
    return sum;
  }
};

}  // namespace

double newSurfaceFrameGain(const GainOptions& gain, const CameraOptions& camera, const MapOptions& map,
                           double range_m) {
  const detail::PolicyParams p = detail::policyParams(gain, detail::depthModelOf(camera, map));
  return p.num_rays * detail::unknownVoxelGain(range_m * range_m, p);
}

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
                                                camera.max_range_m, gain.path_gain == "distinct_voxels",
                                                gain.screen_ray_stride);
  });
  if (!model) failOption("gain.model", gain.model, "has no implementation");
  return model;
}

}  // namespace vantage
