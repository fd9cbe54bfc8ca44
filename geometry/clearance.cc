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
  lx_ = 2 * grid.nx() + 1 + 2 * pad;
  ly_ = 2 * grid.ny() + 1 + 2 * pad;
  lz_ = 2 * grid.nz() + 1 + 2 * pad;
  const std::int64_t n = static_cast<std::int64_t>(lx_) * ly_ * lz_;
  const float inf = std::numeric_limits<float>::infinity();
  dist_.assign(static_cast<std::size_t>(n), inf);
  auto lat = [&](int a, int b, int c) {
    return a + static_cast<std::int64_t>(lx_) * (b + static_cast<std::int64_t>(ly_) * c);
  };
  // Features: every lattice point of a closed non-free cube (27 per voxel).
  const std::vector<std::uint8_t>& state = grid.stateArray();
  const auto free_state = static_cast<std::uint8_t>(VoxelState::Free);
  for (int iz = 0; iz < grid.nz(); ++iz)
    for (int iy = 0; iy < grid.ny(); ++iy)
      for (int ix = 0; ix < grid.nx(); ++ix) {
        if (state[grid.index(ix, iy, iz)] == free_state) continue;
        has_obstacles_ = true;
        for (int c = pad + 2 * iz; c <= pad + 2 * iz + 2; ++c)
          for (int b = pad + 2 * iy; b <= pad + 2 * iy + 2; ++b)
            for (int a = pad + 2 * ix; a <= pad + 2 * ix + 2; ++a) dist_[lat(a, b, c)] = 0.0f;
      }
  if (!has_obstacles_) return;

  const int longest = std::max(lx_, std::max(ly_, lz_));
  std::vector<double> f(longest), d(longest), z(longest + 1);
  std::vector<int> v(longest);
  auto pass = [&](int len, std::int64_t stride, int count_a, std::int64_t stride_a, int count_b,
                  std::int64_t stride_b) {
    for (int b = 0; b < count_b; ++b)
      for (int a = 0; a < count_a; ++a) {
        float* line = dist_.data() + a * stride_a + b * stride_b;
        for (int q = 0; q < len; ++q) f[q] = line[q * stride];
        distanceTransform1d(f.data(), len, d.data(), v.data(), z.data());
        for (int q = 0; q < len; ++q) line[q * stride] = static_cast<float>(d[q]);
      }
  };
  const std::int64_t sx = 1, sy = lx_, sz = static_cast<std::int64_t>(lx_) * ly_;
  pass(lx_, sx, ly_, sy, lz_, sz);  // along x
  pass(ly_, sy, lx_, sx, lz_, sz);  // along y
  pass(lz_, sz, lx_, sx, ly_, sy);  // along z
  // Squared lattice distances are integers below 2^24 for any grid that fits in memory, so the
  // float storage above is exact; convert to metres.
  for (float& x : dist_) x = x == inf ? inf : static_cast<float>(std::sqrt(double(x)) * h_);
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
