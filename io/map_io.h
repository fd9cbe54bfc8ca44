#pragma once
// Saving and loading the whole map state (docs/map_format.md).
//
// A map is two files on one stem: `<stem>.ot`, a standard OctoMap OcTree (log-odds of every known
// voxel, opens in octovis; OctoMap is the map of record), and `<stem>.vmap`, a versioned binary
// side file with the box, the map options, the surface covariances, stored views and surface
// points, and the size and FNV-1a hash of the .ot it belongs to. `path` may be the stem or
// either file name. The state survives save + load bit for bit (VoxelGrid::operator==).

#include <string>

#include "core/voxel_grid.h"

namespace vantage::io {

// The stem of a map path: strips a trailing ".ot" or ".vmap".
std::string mapStem(const std::string& path);

// Writes <stem>.ot then <stem>.vmap, each to a temporary name, fsync, rename; a file being
// replaced is kept as <name>.prev. InputError when a file cannot be written.
void saveMap(const VoxelGrid& grid, const std::string& path);

// InputError naming the file when a file is missing, truncated, corrupt, of an unknown format
// version, or when the .vmap does not belong to the .ot beside it.
VoxelGrid loadMap(const std::string& path);

constexpr std::uint32_t kMapFormatVersion = 1;

}  // namespace vantage::io
