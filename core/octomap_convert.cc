#include "core/octomap_convert.h"

#include <cmath>

#include "core/check.h"
#include "core/error.h"

namespace vantage {

namespace {
octomap::point3d toPoint(const Eigen::Vector3d& p) {
  return octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
}
}  // namespace

std::unique_ptr<octomap::OcTree> toOcTree(const VoxelGrid& grid) {
  const MapOptions& o = grid.options();
  auto tree = std::make_unique<octomap::OcTree>(grid.voxelSize());
  tree->setProbHit(o.prob_hit);
  tree->setProbMiss(o.prob_miss);
  tree->setClampingThresMin(o.clamp_min);
  tree->setClampingThresMax(o.clamp_max);
  tree->setOccupancyThres(o.occupancy_threshold);
  const std::int64_t n = grid.size();
  for (std::int64_t i = 0; i < n; ++i) {
    if (grid.state(i) == VoxelState::Unknown) continue;
    octomap::OcTreeKey key;
    if (!tree->coordToKeyChecked(toPoint(grid.center(i)), key))
      throw InputError("map voxel " + std::to_string(i) + " at " + formatValue(grid.center(i)) +
                       " is outside OctoMap's coordinate range");
    tree->setNodeValue(key, grid.logOdds(i), true);
  }
  tree->updateInnerOccupancy();
  return tree;
}

void occupancyFromOcTree(const octomap::OcTree& tree, VoxelGrid& grid) {
  if (std::abs(tree.getResolution() - grid.voxelSize()) > 1e-12 * grid.voxelSize())
    throw InputError("octree resolution " + formatValue(tree.getResolution()) +
                     " m differs from the map voxel size " + formatValue(grid.voxelSize()) + " m");
  std::vector<float> log_odds(static_cast<std::size_t>(grid.size()), 0.0f);
  std::vector<std::uint8_t> state(log_odds.size(), static_cast<std::uint8_t>(VoxelState::Unknown));
  const float thr = grid.occupiedThresholdLogOdds();
  // toOcTree's values are clamped by OctoMap, in float, to the map's clamping range.
  const float lo = octomap::logodds(grid.options().clamp_min);
  const float hi = octomap::logodds(grid.options().clamp_max);
  for (std::int64_t i = 0; i < grid.size(); ++i) {
    octomap::OcTreeKey key;
    if (!tree.coordToKeyChecked(toPoint(grid.center(i)), key)) continue;
    const octomap::OcTreeNode* node = tree.search(key);
    if (node == nullptr) continue;
    const float l = node->getLogOdds();
    if (!(l >= lo && l <= hi))
      throw InputError("the octree's node of map voxel " + std::to_string(i) + " at " +
                       formatValue(grid.center(i)) + " holds log-odds " + formatValue(l) +
                       ", outside the map's clamping range [" + formatValue(lo) + ", " +
                       formatValue(hi) + "] (map.clamp_min, map.clamp_max): a corrupt octree");
    log_odds[i] = l;
    state[i] = static_cast<std::uint8_t>(l > thr ? VoxelState::Occupied : VoxelState::Free);
  }
  std::vector<std::int64_t> slot_voxel = grid.slotVoxelArray();
  std::vector<double> cov = grid.covarianceArray();
  std::vector<std::uint8_t> nv = grid.numViewsArray();
  std::vector<Eigen::Vector3f> views = grid.viewArray();
  std::vector<Eigen::Vector3f> pts = grid.surfacePointArray();
  // The confirmed flags and last-miss cameras are kept where the voxel stays occupied.
  std::vector<std::uint8_t> confirmed = grid.confirmedArray();
  std::vector<Eigen::Vector3f> cameras = grid.lastMissCameraArray();
  for (std::size_t s = 0; s < confirmed.size(); ++s)
    if (state[slot_voxel[s]] != static_cast<std::uint8_t>(VoxelState::Occupied)) {
      confirmed[s] = 0;
      cameras[s] = VoxelGrid::noMissCamera();
    }
  grid.restore(std::move(log_odds), std::move(state), std::move(slot_voxel), std::move(cov),
               std::move(nv), std::move(views), std::move(pts), std::move(confirmed),
               std::move(cameras));
}

}  // namespace vantage
