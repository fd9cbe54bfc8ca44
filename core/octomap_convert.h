#pragma once
// OctoMap <-> VoxelGrid occupancy (OctoMap is the map of record; MODEL.md section 2).
// Voxel i corresponds to the OcTree leaf whose key is coordToKey(center(i)); the tree has
// resolution s and the map's sensor model. Surface data (covariances, views) is not part of an
// OcTree: see io/map_io.h for the side file.

#include <memory>

#include <octomap/OcTree.h>

#include "core/voxel_grid.h"

namespace vantage {

// One leaf per known (free or occupied) voxel holding its log-odds exactly; unknown voxels have
// no node. Inner nodes are updated, nothing is pruned.
std::unique_ptr<octomap::OcTree> toOcTree(const VoxelGrid& grid);
// Sets every voxel of `grid` from the tree: no node -> unknown (log-odds 0), else the node's
// log-odds (state by the grid's threshold). Surface data is left as it is. InputError when the
// tree's resolution differs from the grid's voxel size, or when a node's log-odds is not in the
// map's clamping range (toOcTree never writes one: a corrupt octree).
void occupancyFromOcTree(const octomap::OcTree& tree, VoxelGrid& grid);

}  // namespace vantage
