#include "core/metrics.h"

#include <algorithm>
#include <string>

#include <Eigen/Eigenvalues>

#include "core/error.h"

namespace vantage {

double voxelUncertainty(const VoxelGrid& grid, std::int64_t i) {
  const double smax = grid.options().sigma_max_sq_m2;
  switch (grid.state(i)) {
    case VoxelState::Unknown:
      return smax;
    case VoxelState::Free:
      return 0.0;
    case VoxelState::Occupied:
      break;
  }
  const std::int32_t s = grid.slot(i);
  if (s < 0) return smax;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(grid.covariance(s), Eigen::EigenvaluesOnly);
  const double l = es.eigenvalues().maxCoeff();
  if (!(l >= 0)) return smax;
  return std::min(l, smax);
}

double globalUncertainty(const VoxelGrid& grid) {
  double sum = 0;
  const std::int64_t n = grid.size();
  for (std::int64_t i = 0; i < n; ++i) sum += voxelUncertainty(grid, i);
  return sum / (static_cast<double>(n) * grid.options().sigma_max_sq_m2);
}

std::int64_t exploredVoxels(const VoxelGrid& grid) {
  const auto& st = grid.stateArray();
  return static_cast<std::int64_t>(
      std::count_if(st.begin(), st.end(), [](std::uint8_t s) { return s != 0; }));
}

std::vector<std::int64_t> enclosedVoxels(const VoxelGrid& grid, const std::vector<std::int64_t>& surface_voxels) {
  const std::int64_t n = grid.size();
  // Bit d of sides[i]: a surface voxel lies along axis direction d of voxel i (+x, -x, +y, -y,
  // +z, -z), found by one sweep per direction that carries "met one" along each line.
  std::vector<std::uint8_t> surface(static_cast<std::size_t>(n), 0), sides(static_cast<std::size_t>(n), 0);
  for (std::int64_t i : surface_voxels) {
    if (i < 0 || i >= n)
      throw InputError("surface voxel index " + std::to_string(i) + " is outside the grid of " + std::to_string(n) +
                       " voxels");
    surface[static_cast<std::size_t>(i)] = 1;
  }
  const int dims[3] = {grid.nx(), grid.ny(), grid.nz()};
  const std::int64_t stride[3] = {1, dims[0], static_cast<std::int64_t>(dims[0]) * dims[1]};
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    for (int kb = 0; kb < dims[b]; ++kb)
      for (int kc = 0; kc < dims[c]; ++kc) {
        const std::int64_t base = kb * stride[b] + kc * stride[c];
        // Walking the line from `first` by `step`, marks `bit` behind the first surface voxel.
        auto sweep = [&](int first, int step, int bit, bool met) {
          for (int k = first; k >= 0 && k < dims[a]; k += step) {
            const std::size_t i = static_cast<std::size_t>(base + k * stride[a]);
            if (met) sides[i] |= static_cast<std::uint8_t>(1u << bit);
            met = met || surface[i];
          }
        };
        sweep(0, 1, 2 * a + 1, a == 2);  // direction -a: what lies below; -z starts on the ground
        sweep(dims[a] - 1, -1, 2 * a, false);  // direction +a
      }
  }
  std::vector<std::int64_t> out;
  for (std::int64_t i = 0; i < n; ++i)
    if (!surface[static_cast<std::size_t>(i)] && sides[static_cast<std::size_t>(i)] == 0x3F) out.push_back(i);
  return out;
}

double uncertaintyShare(const VoxelGrid& grid, const std::vector<std::int64_t>& voxels) {
  double sum = 0;
  for (std::int64_t i : voxels) sum += voxelUncertainty(grid, i);
  return sum / (static_cast<double>(grid.size()) * grid.options().sigma_max_sq_m2);
}

SurfaceCoverage surfaceCoverage(const VoxelGrid& grid, const std::vector<std::int64_t>& truth_voxels,
                                double good_sigma_m) {
  SurfaceCoverage c;
  if (truth_voxels.empty()) return c;
  const double good_var = good_sigma_m * good_sigma_m;
  std::int64_t observed = 0, good = 0;
  for (std::int64_t i : truth_voxels) {
    if (i < 0 || i >= grid.size())
      throw InputError("surface coverage: truth voxel index " + std::to_string(i) +
                       " is outside the map (" + std::to_string(grid.size()) + " voxels)");
    if (grid.state(i) != VoxelState::Occupied) continue;
    ++observed;
    if (voxelUncertainty(grid, i) <= good_var) ++good;
  }
  const double n = static_cast<double>(truth_voxels.size());
  c.observed_frac = observed / n;
  c.good_frac = good / n;
  return c;
}

}  // namespace vantage
