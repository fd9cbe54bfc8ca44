#pragma once
// Saving and loading the whole map state (docs/map_format.md).
//
// A map is one file, `<stem>.vmap` (format version 4): a versioned binary file with the box, the
// map options, the OctoMap OcTree of the occupancy (the bytes of a standard `.ot`: OctoMap is the
// map of record), the surface covariances, stored views and surface points, the no-return
// counts, and a checksum.
// Every save also writes `<stem>.ot`, the same OcTree as a file of its own for octovis and other
// OctoMap tools; loading never reads it. `path` may be the stem or either file name. The state
// survives save + load bit for bit (VoxelGrid::operator==).
//
// The checkpoint guarantee: whatever the moment of a kill, a power cut or a write error during
// saveMap, `<stem>.vmap` on disk is the previous checkpoint or the new one, complete, and loads.
// The checkpoint before it is kept as `<stem>.prev.vmap` (a map of its own: stem `<stem>.prev`).

#include <string>

#include "core/voxel_grid.h"

namespace vantage::io {

// The stem of a map path: strips a trailing ".ot" or ".vmap".
std::string mapStem(const std::string& path);
// The previous checkpoint's stem: "<stem>.prev".
std::string previousMapStem(const std::string& path);

// One checkpoint: the new .vmap to <stem>.vmap.tmp.<pid>, fsync; the current .vmap hard-linked
// (or copied) as <stem>.prev.vmap; the temporary renamed over <stem>.vmap (the commit); the
// folder fsynced; then <stem>.ot written the same way (temporary, fsync, rename). InputError when
// the .vmap cannot be written: the map on disk is then the previous checkpoint. When only the .ot
// (octovis' copy) cannot be written, the checkpoint stands and the returned text says why the
// .ot is stale; "" when everything was written.
std::string saveMap(const VoxelGrid& grid, const std::string& path);

// InputError naming the file when it is missing, truncated, corrupt, of an unknown format
// version, or (version 1: two files) when the .vmap does not belong to the .ot beside it. When
// <stem>.prev.vmap exists the message says so.
VoxelGrid loadMap(const std::string& path);

// The map's occupancy as an OctoMap binary tree file (`.bt`: maximum likelihood, pruned, as
// OcTree::writeBinary writes it), for octovis; written to a temporary name and renamed.
// InputError naming the file when it cannot be written. (OcTree::writeBinary itself prints a
// debug line on stderr in Debian's build, and the library never prints.)
void writeOctreeBinary(const VoxelGrid& grid, const std::string& bt_path);

// True when <stem>.vmap exists (or, for a version 1 map, <stem>.ot).
bool mapFileExists(const std::string& path);

// Removes the temporary files (<stem>.*.tmp.<pid>) that writers no longer alive left beside the
// map. Returns how many were removed.
int removeStaleMapTemporaries(const std::string& path);

// The one writer of a map: an exclusive flock(2) on <stem>.lock (created beside the map; it holds
// the holder's pid). Released when destroyed (or when the process dies, whatever the way).
class MapLock {
 public:
  // Takes the lock, waiting up to `wait_s` seconds for another holder; InputError naming the
  // holder's pid (and program) when it is still held, or when the lock file cannot be created
  // (missing or read-only folder). Removes stale temporaries once held.
  static MapLock acquire(const std::string& path, double wait_s = 0.0);
  MapLock(MapLock&& other) noexcept;
  MapLock& operator=(MapLock&&) = delete;
  MapLock(const MapLock&) = delete;
  ~MapLock();

 private:
  explicit MapLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

// Version 4: the layout of version 3, then the grid's alignment (core/voxel_grid.h GridAlignment)
// and the no-return counts (VoxelGrid::noReturnFrames). Version 3 had the grid on the OctoMap
// lattice, versions 1 and 2 at the box corner; they load so (with no no-return counts) and are
// saved as version 4 with that alignment, so that a map keeps its voxels where they were.
constexpr std::uint32_t kMapFormatVersion = 5;

namespace testing {
// Called after each step k of saveMap (1 new .vmap written to its temporary, 2 the current one
// linked as the .prev temporary, 3 renamed to .prev.vmap, 4 the new .vmap committed, 5 folder
// synced, 6 .ot temporary written, 7 .ot renamed). Tests stop the process there (a kill at each
// step); nullptr (the default) for none.
using CheckpointHook = void (*)(int step);
void setCheckpointHook(CheckpointHook hook);
}  // namespace testing

}  // namespace vantage::io
