#include "geometry/clearance.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vantage::geometry {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kGrazeToleranceM = 1e-3;
constexpr int kPaddingVoxels = 4;  // 2 m at 0.5 m voxels

// Felzenszwalb-Huttenlocher 1-D squared distance transform of f (n samples, +inf = no feature)
// into d. v, z: scratch of n and n + 1 entries.
void distanceTransform1d(const double* f, int n, double* d, int* v, double* z) {
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] == kInf) continue;
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -kInf;
      z[1] = kInf;
      continue;
    }
    // z[0] = -inf, so the loop stops at k = 0 at the latest.
    auto meet = [&](int p) {
      return ((f[q] + double(q) * q) - (f[p] + double(p) * p)) / (2.0 * (q - p));
    };
    double s = meet(v[k]);
    while (s <= z[k]) s = meet(v[--k]);
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  if (k < 0) {
    std::fill(d, d + n, kInf);
    return;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
  }
}

}  // namespace

ClearanceField::ClearanceField(const VoxelGrid& grid)
    : voxel_size_m_(grid.voxelSize()), h_(0.5 * grid.voxelSize()) {
  // The lattice reaches kPaddingVoxels beyond the grid so that distances stay exact just outside
  // it (in voxels, so that the field scales with the map).
  const int pad = 2 * kPaddingVoxels;
  origin_ = grid.origin() - Eigen::Vector3d::Constant(pad * h_);
  const int nx = grid.nx(), ny = grid.ny(), nz = grid.nz();
  lx_ = 2 * nx + 1 + 2 * pad;
  ly_ = 2 * ny + 1 + 2 * pad;
  lz_ = 2 * nz + 1 + 2 * pad;
  const std::int64_t n = static_cast<std::int64_t>(lx_) * ly_ * lz_;
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<std::uint8_t>& state = grid.stateArray();
  const auto free_state = static_cast<std::uint8_t>(VoxelState::Free);
  for (const std::uint8_t s : state) has_obstacles_ |= s != free_state;
  if (!has_obstacles_) return;
  dist_.resize(static_cast<std::size_t>(n));

  // Features: every lattice point of a closed non-free cube. Lattice coordinate 2i + pad .. 2i + 2
  // + pad belongs to voxel i along each axis, so a lattice line along x at (b, c) meets the cubes
  // of at most 2 x 2 voxel rows (iy, iz); its features are the lattice points a with a voxel of
  // those rows non-free at (a - pad) / 2 or, at an even a - pad, at (a - pad) / 2 - 1. The first
  // pass of the separable transform, along x, is then the squared distance to the nearest feature
  // (two sweeps), the second along y, the third along z with the conversion to metres. The first
  // two run plane by plane (z = c), while the plane is in the cache; the second and third on
  // blocks of kBlock neighbouring lines, copied into a buffer kBlock contiguous values per step,
  // so that memory is read in whole cache lines whatever the stride.
  auto voxelRange = [](int l, int count, int& lo, int& hi) {  // the voxels whose cube holds lattice l
    lo = 0, hi = -1;
    if (l < 0 || l > 2 * count) return;
    lo = l % 2 == 0 ? std::max(0, l / 2 - 1) : (l - 1) / 2;
    hi = l % 2 == 0 ? std::min(count - 1, l / 2) : (l - 1) / 2;
  };
  const std::int64_t sz = static_cast<std::int64_t>(lx_) * ly_;
  std::vector<std::uint8_t> row(static_cast<std::size_t>(nx));
  std::vector<std::int32_t> last(static_cast<std::size_t>(lx_));
  auto alongX = [&](int b, int c, float* line) {
    int z0, z1, y0, y1;
    voxelRange(c - pad, nz, z0, z1);
    voxelRange(b - pad, ny, y0, y1);
    bool any = false;
    std::fill(row.begin(), row.end(), std::uint8_t{0});
    for (int iz = z0; iz <= z1; ++iz)
      for (int iy = y0; iy <= y1; ++iy) {
        const std::uint8_t* s = state.data() + grid.index(0, iy, iz);
        for (int ix = 0; ix < nx; ++ix) {
          const std::uint8_t hit = s[ix] != free_state;
          row[static_cast<std::size_t>(ix)] |= hit;
          any |= hit != 0;
        }
      }
    if (!any) {
      std::fill(line, line + lx_, inf);
      return;
    }
    auto feature = [&](int a) {
      const int l = a - pad;
      if (l < 0 || l > 2 * nx) return false;
      const int i = l / 2;
      return (i < nx && row[static_cast<std::size_t>(i)]) ||
             (l % 2 == 0 && i > 0 && row[static_cast<std::size_t>(i - 1)]);
    };
    std::int32_t previous = -1;  // the nearest feature at or before a
    for (int a = 0; a < lx_; ++a) {
      if (feature(a)) previous = a;
      last[static_cast<std::size_t>(a)] = previous;
    }
    std::int32_t next = -1;  // the nearest feature at or after a
    for (int a = lx_ - 1; a >= 0; --a) {
      const std::int32_t p = last[static_cast<std::size_t>(a)];
      if (p == a) next = a;
      std::int64_t gap = std::numeric_limits<std::int32_t>::max();
      if (p >= 0) gap = a - p;
      if (next >= 0) gap = std::min<std::int64_t>(gap, next - a);
      line[a] = next < 0 && p < 0 ? inf : static_cast<float>(gap * gap);
    }
  };

  constexpr int kBlock = 16;
  const int longest = std::max(ly_, lz_);
  std::vector<double> f(static_cast<std::size_t>(longest)), d(static_cast<std::size_t>(longest)),
      z(static_cast<std::size_t>(longest) + 1);
  std::vector<int> v(static_cast<std::size_t>(longest));
  std::vector<float> block(static_cast<std::size_t>(longest) * kBlock);
  // The lines of len samples `stride` apart from base + a, a < lx_; `finish` maps each result.
  auto lines = [&](float* base, int len, std::int64_t stride, auto finish) {
    for (int a0 = 0; a0 < lx_; a0 += kBlock) {
      const int width = std::min(kBlock, lx_ - a0);
      for (int q = 0; q < len; ++q)
        std::copy_n(base + a0 + q * stride, width, block.data() + static_cast<std::size_t>(q) * kBlock);
      for (int w = 0; w < width; ++w) {
        bool all_zero = true, all_inf = true;
        for (int q = 0; q < len; ++q) {
          const float x = block[static_cast<std::size_t>(q) * kBlock + w];
          all_zero &= x == 0.0f;
          all_inf &= x == inf;
          f[static_cast<std::size_t>(q)] = x;
        }
        if (all_zero || all_inf) {  // the transform leaves such a line as it is
          for (int q = 0; q < len; ++q) d[static_cast<std::size_t>(q)] = f[static_cast<std::size_t>(q)];
        } else {
          distanceTransform1d(f.data(), len, d.data(), v.data(), z.data());
        }
        for (int q = 0; q < len; ++q)
          block[static_cast<std::size_t>(q) * kBlock + w] = finish(d[static_cast<std::size_t>(q)]);
      }
      for (int q = 0; q < len; ++q)
        std::copy_n(block.data() + static_cast<std::size_t>(q) * kBlock, width, base + a0 + q * stride);
    }
  };
  auto squared = [](double x) { return static_cast<float>(x); };
  for (int c = 0; c < lz_; ++c) {
    float* plane = dist_.data() + c * sz;
    for (int b = 0; b < ly_; ++b) alongX(b, c, plane + b * static_cast<std::int64_t>(lx_));
    lines(plane, ly_, lx_, squared);  // along y
  }
  // Squared lattice distances are integers below 2^24 for any grid that fits in memory, so the
  // float storage is exact; the last pass converts them to metres (sqrt(inf) = inf).
  const double h = h_;
  auto metres = [h](double x) { return static_cast<float>(std::sqrt(x) * h); };
  for (int b = 0; b < ly_; ++b) lines(dist_.data() + b * static_cast<std::int64_t>(lx_), lz_, sz, metres);  // along z
}

double ClearanceField::latticeLowerBound(const Eigen::Vector3d& u) const {
  const int a0 = std::clamp(static_cast<int>(std::floor(u.x())), 0, lx_ - 2);
  const int b0 = std::clamp(static_cast<int>(std::floor(u.y())), 0, ly_ - 2);
  const int c0 = std::clamp(static_cast<int>(std::floor(u.z())), 0, lz_ - 2);
  double best = -kInf;
  for (int dc = 0; dc <= 1; ++dc)
    for (int db = 0; db <= 1; ++db)
      for (int da = 0; da <= 1; ++da) {
        const int a = a0 + da, b = b0 + db, c = c0 + dc;
        const double value =
            dist_[a + static_cast<std::int64_t>(lx_) * (b + static_cast<std::int64_t>(ly_) * c)];
        const double ex = u.x() - a, ey = u.y() - b, ez = u.z() - c;
        // 1-Lipschitz: D(p) >= D(q) - |p - q| for every lattice point q.
        best = std::max(best, value - std::sqrt(ex * ex + ey * ey + ez * ez) * h_);
      }
  return std::max(best, 0.0);
}

double ClearanceField::distanceM(const Eigen::Vector3d& p) const {
  if (!has_obstacles_) return kInf;
  const Eigen::Vector3d u = (p - origin_) / h_;
  const Eigen::Vector3d hi(lx_ - 1, ly_ - 1, lz_ - 1);
  const Eigen::Vector3d q = u.cwiseMax(Eigen::Vector3d::Zero()).cwiseMin(hi);
  const double lower = latticeLowerBound(q);
  if (q == u) return lower;
  // Outside the lattice every cube lies on the near side of the clamped point on each clamped
  // axis, so D(p)^2 >= D(q)^2 + |p - q|^2.
  const double outside_m = (u - q).norm() * h_;
  return std::sqrt(lower * lower + outside_m * outside_m);
}

bool ClearanceField::segmentClear(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                  double clearance_m, double step_m) const {
  if (!has_obstacles_) return true;
  const double length = (b - a).norm();
  const Eigen::Vector3d dir = length > 0 ? Eigen::Vector3d((b - a) / length) : Eigen::Vector3d::Zero();
  const double step = step_m > 0 ? step_m : 0.5 * voxel_size_m_;
  double t = 0.0;
  for (;;) {
    const Eigen::Vector3d x = t >= length ? b : Eigen::Vector3d(a + dir * t);
    const double radius = distanceM(x) - clearance_m;  // the ball of this radius is clear
    if (!(radius >= kGrazeToleranceM)) return false;
    if (t >= length) return true;
    t = std::min(length, t + std::min(radius, step));
  }
}

}  // namespace vantage::geometry
