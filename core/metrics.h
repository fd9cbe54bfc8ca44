#pragma once
// Map metrics (MODEL.md sections 4 and 8).

#include <cstdint>
#include <vector>

#include "core/voxel_grid.h"

namespace vantage {

// MODEL 4, last bullet: unknown sigma_max^2, free 0, occupied lambda_max(Sigma) <= sigma_max^2
// (an occupied voxel without surface data counts as sigma_max^2). m^2.
double voxelUncertainty(const VoxelGrid& grid, std::int64_t i);
// Eq. (19) normalised: sum of sigma_v^2 over the voxels of B / (N sigma_max^2), in [0, 1].
double globalUncertainty(const VoxelGrid& grid);
// Voxels of B that are free or occupied.
std::int64_t exploredVoxels(const VoxelGrid& grid);

// The voxels a surface encloses: not surface voxels themselves, with a surface voxel along each
// of the six axis directions, where leaving the box downwards counts as meeting one (the ground).
// A building's inside; a courtyard open to the sky, or an overhang open on a side, is not
// enclosed; an axis line through an opening (a window) leaves its voxels out. Sorted indices.
// Out-of-range surface indices: InputError.
std::vector<std::int64_t> enclosedVoxels(const VoxelGrid& grid, const std::vector<std::int64_t>& surface_voxels);
// The share of Eq. (19) that `voxels` carry: their sum of sigma_v^2 over N sigma_max^2, N all the
// voxels of B (globalUncertainty's denominator, so that the shares of a partition add up to it).
double uncertaintyShare(const VoxelGrid& grid, const std::vector<std::int64_t>& voxels);

struct SurfaceCoverage {
  double observed_frac = 0;  // truth voxels that are occupied in the map
  double good_frac = 0;      // ... with sigma_v <= good_sigma_m (0.1 m)
};
// `truth_voxels`: voxel indices of the ground-truth surface (out-of-range indices: InputError).
// An empty truth set gives zeros.
SurfaceCoverage surfaceCoverage(const VoxelGrid& grid, const std::vector<std::int64_t>& truth_voxels,
                                double good_sigma_m = 0.1);

}  // namespace vantage
