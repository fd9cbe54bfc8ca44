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
