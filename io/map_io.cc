#include "io/map_io.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <sstream>
#include <thread>
#include <vector>

#include <octomap/OcTree.h>

#include "core/error.h"
#include "core/octomap_convert.h"
#include "io/atomic_file.h"

namespace vantage::io {

namespace {

constexpr char kMagic[8] = {'V', 'A', 'N', 'T', 'V', 'M', 'A', 'P'};

std::uint64_t fnv1a(const char* data, std::size_t n, std::uint64_t h = 1469598103934665603ull) {
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 1099511628211ull;
  }
  return h;
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string errnoText() { return std::strerror(errno); }

testing::CheckpointHook checkpoint_hook = nullptr;

void step(int k) {
  if (checkpoint_hook) checkpoint_hook(k);
}

std::string tmpName(const std::string& path) { return path + ".tmp." + std::to_string(::getpid()); }

// `prev` becomes the file now at `current` (a hard link; a copy where the file system has none).
void keepPrevious(const std::string& current, const std::string& prev) {
  const std::string tmp = tmpName(prev);
  ::unlink(tmp.c_str());
  if (::link(current.c_str(), tmp.c_str()) != 0) {
    std::string bytes;
    try {
      bytes = readFile(current);
    } catch (const InputError& e) {
      throw InputError("cannot keep the previous checkpoint " + current + " as " + prev + ": " + e.what());
    }
    writeFileDurable(tmp, bytes, prev);
  }
  step(2);
  try {
    renameFile(tmp, prev);
  } catch (...) {
    ::unlink(tmp.c_str());
    throw;
  }
  // When `prev` was already a link to `current` (a save killed after step 3), rename(2) does
  // nothing and leaves `tmp` behind.
  ::unlink(tmp.c_str());
  step(3);
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot open map file " + path + ": " + errnoText());
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError("cannot read map file " + path);
  return bytes;
}

class Writer {
 public:
  template <class T>
  void put(const T& v) {
    out_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void putArray(const T* v, std::size_t n) {
    out_.append(reinterpret_cast<const char*>(v), sizeof(T) * n);
  }
  std::string& bytes() { return out_; }

 private:
  std::string out_;
};

class Reader {
 public:
  Reader(const std::string& bytes, std::string path) : bytes_(bytes), path_(std::move(path)) {}
  template <class T>
  T get(const char* what) {
    T v;
    getArray(&v, 1, what);
    return v;
  }
  template <class T>
  void getArray(T* v, std::size_t n, const char* what) {
    const std::size_t need = sizeof(T) * n;
    if (n != 0 && (need / n != sizeof(T) || pos_ + need > bytes_.size() || pos_ + need < pos_))
      throw InputError("map file " + path_ + " is truncated: " + what + " needs " + std::to_string(need) +
                       " bytes at offset " + std::to_string(pos_) + ", the file has " +
                       std::to_string(bytes_.size()));
    if (need != 0) std::memcpy(v, bytes_.data() + pos_, need);
    pos_ += need;
  }
  std::size_t pos() const { return pos_; }

 private:
  const std::string& bytes_;
  std::string path_;
  std::size_t pos_ = 0;
};

}  // namespace

std::string mapStem(const std::string& path) {
  if (endsWith(path, ".vmap")) return path.substr(0, path.size() - 5);
  if (endsWith(path, ".ot")) return path.substr(0, path.size() - 3);
  return path;
}

std::string previousMapStem(const std::string& path) { return mapStem(path) + ".prev"; }

void writeOctreeBinary(const VoxelGrid& grid, const std::string& bt_path) {
  const std::unique_ptr<octomap::OcTree> tree = toOcTree(grid);
  tree->toMaxLikelihood();  // what OcTree::writeBinary does first
  tree->prune();
  // The header of AbstractOccupancyOcTree::writeBinaryConst, which would then print " done." on
  // stderr (OCTOMAP_DEBUG: Debian builds OctoMap without NDEBUG).
  std::ostringstream s;
  s << "# Octomap OcTree binary file\n# (feel free to add / change comments, but leave the first line as it is!)\n#\n"
    << "id " << tree->getTreeType() << "\n"
    << "size " << tree->size() << "\n"
    << "res " << tree->getResolution() << "\n"
    << "data\n";
  tree->writeBinaryData(s);
  if (!s) throw InputError(bt_path + ": cannot encode the octree");
  writeFileAtomic(bt_path, s.str());
}

bool mapFileExists(const std::string& path) {
  const std::string stem = mapStem(path);
  return ::access((stem + ".vmap").c_str(), F_OK) == 0 || ::access((stem + ".ot").c_str(), F_OK) == 0;
}

std::string saveMap(const VoxelGrid& grid, const std::string& path) {
  const std::string stem = mapStem(path);
  const std::string ot_path = stem + ".ot", vmap_path = stem + ".vmap";
  std::ostringstream ot;
  {
    const std::unique_ptr<octomap::OcTree> tree = toOcTree(grid);
    if (!tree->write(ot)) throw InputError("cannot encode the octree of " + ot_path);
  }
  const std::string ot_bytes = ot.str();

  Writer w;
  w.putArray(kMagic, sizeof(kMagic));
  w.put(kMapFormatVersion);
  const Box& box = grid.box();
  w.putArray(box.min_m.data(), 3);
  w.putArray(box.max_m.data(), 3);
  const MapOptions& o = grid.options();
  for (double v : {o.voxel_size_m, o.prob_hit, o.prob_miss, o.clamp_min, o.clamp_max, o.occupancy_threshold,
                   o.sigma_max_sq_m2})
    w.put(v);
  w.put(static_cast<std::int32_t>(o.max_views_per_voxel));
  w.put(static_cast<std::int32_t>(grid.nx()));
  w.put(static_cast<std::int32_t>(grid.ny()));
  w.put(static_cast<std::int32_t>(grid.nz()));
  w.put(static_cast<std::uint64_t>(ot_bytes.size()));
  w.putArray(ot_bytes.data(), ot_bytes.size());
  const std::uint64_t slots = static_cast<std::uint64_t>(grid.numSlots());
  w.put(slots);
  w.putArray(grid.slotVoxelArray().data(), slots);
  w.putArray(grid.covarianceArray().data(), 6 * slots);
  w.putArray(grid.numViewsArray().data(), slots);
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "packed Vector3f");
  w.putArray(reinterpret_cast<const float*>(grid.viewArray().data()), 3 * grid.viewArray().size());
  w.putArray(reinterpret_cast<const float*>(grid.surfacePointArray().data()), 3 * slots);
  // Version 4: the grid's alignment, then the no-return counts as runs of voxels where they are
  // not 0 (air counted by the same rays lies in long runs along x).
  w.put(static_cast<std::uint8_t>(grid.alignment() == GridAlignment::BoxCorner ? 1 : 0));
  const std::vector<std::uint8_t>& no_return = grid.noReturnArray();
  std::vector<std::pair<std::uint64_t, std::uint32_t>> runs;
  for (std::size_t i = 0; i < no_return.size();) {
    if (no_return[i] == 0) {
      ++i;
      continue;
    }
    const std::size_t start = i;
    while (i < no_return.size() && no_return[i] != 0 && i - start < 0xffffffffu) ++i;
    runs.emplace_back(start, static_cast<std::uint32_t>(i - start));
  }
  w.put(static_cast<std::uint64_t>(runs.size()));
  for (const auto& [start, length] : runs) {
    w.put(start);
    w.put(length);
    w.putArray(no_return.data() + start, length);
  }
  // Version 5: per surface voxel its confirmed flag and the camera of its last applied miss
  // (docs/model.md 30; NaN: none).
  w.putArray(grid.confirmedArray().data(), slots);
  w.putArray(reinterpret_cast<const float*>(grid.lastMissCameraArray().data()), 3 * slots);
  const std::uint64_t checksum = fnv1a(w.bytes().data(), w.bytes().size());
  w.put(checksum);

  // The .vmap is the checkpoint: one file, replaced by one rename.
  const std::string vmap_tmp = tmpName(vmap_path);
  writeFileDurable(vmap_tmp, w.bytes(), vmap_path);
  step(1);
  try {
    if (::access(vmap_path.c_str(), F_OK) == 0) keepPrevious(vmap_path, previousMapStem(stem) + ".vmap");
    renameFile(vmap_tmp, vmap_path);
  } catch (...) {
    ::unlink(vmap_tmp.c_str());
    throw;
  }
  step(4);
  syncFolderOf(vmap_path);
  step(5);
  // The .ot for OctoMap's tools, after the commit (loading never reads it).
  const std::string ot_tmp = tmpName(ot_path);
  try {
    writeFileDurable(ot_tmp, ot_bytes, ot_path);
    step(6);
    renameFile(ot_tmp, ot_path);
  } catch (const InputError& e) {
    ::unlink(ot_tmp.c_str());
    return std::string(e.what()) + " (the checkpoint " + vmap_path + " was written; " + ot_path +
           ", octovis' copy, is the previous one)";
  }
  step(7);
  syncFolderOf(ot_path);
  return "";
}

namespace {

VoxelGrid loadMapFile(const std::string& stem) {
  const std::string ot_path = stem + ".ot", vmap_path = stem + ".vmap";
  const std::string vmap = readAll(vmap_path);
  Reader r(vmap, vmap_path);
  char magic[sizeof(kMagic)];
  r.getArray(magic, sizeof(magic), "the magic number");
  if (std::memcmp(magic, kMagic, sizeof(kMagic)) != 0)
    throw InputError("map file " + vmap_path + " is not a Vantage map file (bad magic number)");
  const auto version = r.get<std::uint32_t>("the format version");
  if (version < 1 || version > kMapFormatVersion)
    throw InputError("map file " + vmap_path + " has format version " + std::to_string(version) +
                     "; this build reads versions 1 to " + std::to_string(kMapFormatVersion));
  Box box;
  r.getArray(box.min_m.data(), 3, "the box");
  r.getArray(box.max_m.data(), 3, "the box");
  MapOptions o;
  o.voxel_size_m = r.get<double>("the map options");
  o.prob_hit = r.get<double>("the map options");
  o.prob_miss = r.get<double>("the map options");
  o.clamp_min = r.get<double>("the map options");
  o.clamp_max = r.get<double>("the map options");
  o.occupancy_threshold = r.get<double>("the map options");
  o.sigma_max_sq_m2 = r.get<double>("the map options");
  o.max_views_per_voxel = r.get<std::int32_t>("the map options");
  const auto nx = r.get<std::int32_t>("the grid size");
  const auto ny = r.get<std::int32_t>("the grid size");
  const auto nz = r.get<std::int32_t>("the grid size");
  const auto ot_size = r.get<std::uint64_t>("the octree size");
  std::string ot;
  std::uint64_t ot_hash = 0;
  if (version == 1) {
    ot_hash = r.get<std::uint64_t>("the octree hash");
  } else {
    if (ot_size > vmap.size())
      throw InputError("map file " + vmap_path + " is truncated: it declares an octree of " +
                       std::to_string(ot_size) + " bytes, the file has " + std::to_string(vmap.size()));
    ot.resize(static_cast<std::size_t>(ot_size));
    r.getArray(ot.data(), ot.size(), "the octree");
  }
  const auto slots = r.get<std::uint64_t>("the surface count");
  try {
    o.validate();
  } catch (const ConfigError& e) {
    throw InputError("map file " + vmap_path + " holds invalid map options: " + e.what());
  }
  const std::uint64_t max_slots = vmap.size() / 8;
  if (slots > max_slots)
    throw InputError("map file " + vmap_path + " is truncated: it declares " + std::to_string(slots) +
                     " surface voxels");
  const std::size_t ns = static_cast<std::size_t>(slots);
  const std::size_t k = static_cast<std::size_t>(o.max_views_per_voxel);
  if (k != 0 && ns > max_slots / k)
    throw InputError("map file " + vmap_path + " is truncated: it declares " + std::to_string(slots) +
                     " surface voxels of " + std::to_string(k) + " views");
  std::vector<std::int64_t> slot_voxel(ns);
  std::vector<double> cov(6 * ns);
  std::vector<std::uint8_t> num_views(ns);
  std::vector<Eigen::Vector3f> views(k * ns), points(ns);
  r.getArray(slot_voxel.data(), ns, "the surface voxel indices");
  r.getArray(cov.data(), 6 * ns, "the covariances");
  r.getArray(num_views.data(), ns, "the view counts");
  r.getArray(reinterpret_cast<float*>(views.data()), 3 * k * ns, "the stored views");
  r.getArray(reinterpret_cast<float*>(points.data()), 3 * ns, "the surface points");
  // Versions 1 and 2 have the grid at the box corner, 3 on the lattice; 4 says which, and holds
  // the no-return counts (checked once the grid's size is known).
  GridAlignment alignment = version >= 3 ? GridAlignment::OctoMapLattice : GridAlignment::BoxCorner;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> runs;  // start, length
  std::vector<std::uint8_t> counts;                            // every run's counts, in order
  if (version >= 4) {
    const auto a = r.get<std::uint8_t>("the grid alignment");
    if (a > 1)
      throw InputError("map file " + vmap_path + " has grid alignment " + std::to_string(a) +
                       ": must be 0 (OctoMap lattice) or 1 (box corner)");
    alignment = a == 1 ? GridAlignment::BoxCorner : GridAlignment::OctoMapLattice;
    const auto m = r.get<std::uint64_t>("the no-return run count");
    if (m > vmap.size() / 13)
      throw InputError("map file " + vmap_path + " is truncated: it declares " + std::to_string(m) +
                       " runs of no-return counts");
    for (std::uint64_t j = 0; j < m; ++j) {
      const auto start = r.get<std::uint64_t>("a no-return run's start");
      const auto length = r.get<std::uint32_t>("a no-return run's length");
      runs.emplace_back(start, length);
      if (runs.back().second > vmap.size() - r.pos())
        throw InputError("map file " + vmap_path + " is truncated: no-return run " + std::to_string(j) +
                         " declares " + std::to_string(runs.back().second) + " counts at offset " +
                         std::to_string(r.pos()) + ", the file has " + std::to_string(vmap.size()));
      const std::size_t at = counts.size();
      counts.resize(at + runs.back().second);
      r.getArray(counts.data() + at, runs.back().second, "the no-return counts");
    }
  }
  // Version 5 holds the confirmed flags and last-miss cameras; before it they are derived: a voxel
  // at the upper clamp is confirmed, with no miss yet (checked once the occupancy is known).
  std::vector<std::uint8_t> confirmed;
  std::vector<Eigen::Vector3f> miss_cameras(ns, VoxelGrid::noMissCamera());
  if (version >= 5) {
    confirmed.resize(ns);
    r.getArray(confirmed.data(), ns, "the confirmed flags");
    r.getArray(reinterpret_cast<float*>(miss_cameras.data()), 3 * ns, "the last-miss cameras");
  }
  const std::size_t body = r.pos();
  const auto checksum = r.get<std::uint64_t>("the checksum");
  if (r.pos() != vmap.size())
    throw InputError("map file " + vmap_path + " has " + std::to_string(vmap.size() - r.pos()) +
                     " unexpected trailing bytes");
  if (checksum != fnv1a(vmap.data(), body))
    throw InputError("map file " + vmap_path + " is corrupt (checksum mismatch)");
  const std::string& octree_file = version == 1 ? ot_path : vmap_path;
  if (version == 1) {
    ot = readAll(ot_path);
    if (ot.size() != ot_size)
      throw InputError("map file " + ot_path + " has " + std::to_string(ot.size()) + " bytes, " + vmap_path +
                       " expects " + std::to_string(ot_size) + " (truncated, or not the octree of this map)");
    if (fnv1a(ot.data(), ot.size()) != ot_hash)
      throw InputError("map file " + ot_path + " does not match " + vmap_path +
                       " (hash mismatch: corrupt, or written by another save)");
  }

  VoxelGrid grid(box, o, alignment);
  if (grid.nx() != nx || grid.ny() != ny || grid.nz() != nz)
    throw InputError("map file " + vmap_path + " declares " + std::to_string(nx) + " x " + std::to_string(ny) +
                     " x " + std::to_string(nz) + " voxels, its box gives " + std::to_string(grid.nx()) +
                     " x " + std::to_string(grid.ny()) + " x " + std::to_string(grid.nz()));
  // The .ot header ("# Octomap OcTree file", "id OcTree", "size N", "res R", "data"), parsed here
  // so that OctoMap's reader does not print; the body goes to OcTree::readData.
  std::istringstream ot_in(ot);
  std::string line, id;
  double res = 0;
  long long nodes = -1;
  bool data = false;
  if (!std::getline(ot_in, line) || line.rfind("# Octomap OcTree file", 0) != 0)
    throw InputError("map file " + octree_file + " does not hold an OctoMap .ot octree");
  while (std::getline(ot_in, line)) {
    std::istringstream fields(line);
    std::string token;
    fields >> token;
    if (token == "id") fields >> id;
    if (token == "res") fields >> res;
    if (token == "size") fields >> nodes;
    if (token == "data") {
      data = true;
      break;
    }
  }
  if (!data || id != "OcTree" || !(res > 0))
    throw InputError("map file " + octree_file + " does not hold an OctoMap OcTree (id \"" + id + "\")");
  auto tree = std::make_unique<octomap::OcTree>(res);
  if (nodes != 0) tree->readData(ot_in);  // an empty tree (a map before its first frame) has no data
  if (!ot_in) throw InputError("map file " + octree_file + " is truncated or corrupt (octree data)");
  try {
    occupancyFromOcTree(*tree, grid);
    if (version < 5) {
      const float clamp_max = logit(o.clamp_max);
      confirmed.resize(ns);
      for (std::size_t j = 0; j < ns; ++j)
        confirmed[j] = slot_voxel[j] >= 0 && slot_voxel[j] < grid.size() &&
                       grid.state(slot_voxel[j]) == VoxelState::Occupied &&
                       grid.logOdds(slot_voxel[j]) >= clamp_max;
    }
    grid.restore(grid.logOddsArray(), grid.stateArray(), std::move(slot_voxel), std::move(cov),
                 std::move(num_views), std::move(views), std::move(points), std::move(confirmed),
                 std::move(miss_cameras));
    std::vector<std::uint8_t> no_return(static_cast<std::size_t>(grid.size()), 0);
    std::uint64_t end = 0;  // of the previous run
    std::size_t at = 0;
    for (std::size_t j = 0; j < runs.size(); ++j) {
      const auto [start, length] = runs[j];
      const bool zero = std::find(counts.begin() + at, counts.begin() + at + length, 0) != counts.begin() + at + length;
      if (length == 0 || start < end || start > no_return.size() || length > no_return.size() - start || zero)
        throw InputError("no-return run " + std::to_string(j) + " (voxels " + std::to_string(start) + " to " +
                         std::to_string(start + length) + ") breaks the rule: runs of 1 or more counts, each "
                         "after the previous one and inside the grid's " + std::to_string(no_return.size()) +
                         " voxels, every count > 0");
      std::copy(counts.begin() + at, counts.begin() + at + length, no_return.begin() + start);
      end = start + length;
      at += length;
    }
    grid.restoreNoReturnFrames(std::move(no_return));
  } catch (const InputError& e) {
    throw InputError("map file " + vmap_path + ": " + e.what());
  }
  return grid;
}

}  // namespace

VoxelGrid loadMap(const std::string& path) {
  const std::string stem = mapStem(path);
  try {
    return loadMapFile(stem);
  } catch (const InputError& e) {
    const std::string prev = previousMapStem(stem);
    if (::access((prev + ".vmap").c_str(), F_OK) != 0) throw;
    throw InputError(std::string(e.what()) + "; the previous checkpoint " + prev +
                     ".vmap is beside it: give --map " + prev + " to use it");
  }
}

int removeStaleMapTemporaries(const std::string& path) {
  const std::string stem = mapStem(path);
  const std::string folder = folderOf(stem);
  const std::string base = stem.substr(stem.find_last_of('/') == std::string::npos ? 0 : stem.find_last_of('/') + 1);
  DIR* d = ::opendir(folder.c_str());
  if (!d) return 0;
  int removed = 0;
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name.rfind(base + ".", 0) != 0) continue;
    const std::size_t tmp = name.rfind(".tmp.");
    if (tmp == std::string::npos || tmp + 5 >= name.size()) continue;
    if (temporaryWriterAlive(name.substr(tmp + 5))) continue;
    if (::unlink((folder + "/" + name).c_str()) == 0) ++removed;
  }
  ::closedir(d);
  return removed;
}

namespace {

std::string holderOf(int fd) {
  char buf[64] = {};
  const ssize_t n = ::pread(fd, buf, sizeof(buf) - 1, 0);
  std::string pid = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "";
  while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
  if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) return "a process of unknown pid";
  std::ifstream comm("/proc/" + pid + "/comm");
  std::string program;
  std::getline(comm, program);
  return "pid " + pid + (program.empty() ? "" : " (" + program + ")");
}

}  // namespace

MapLock MapLock::acquire(const std::string& path, double wait_s) {
  const std::string lock_path = mapStem(path) + ".lock";
  const int fd = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0)
    throw InputError(lock_path + ": cannot create the map's lock file: " + errnoText() +
                     (errno == ENOENT ? " (the folder " + folderOf(lock_path) + " does not exist)" : ""));
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(std::max(0.0, wait_s));
  while (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    if (errno == EINTR) continue;
    if (errno != EWOULDBLOCK) {
      const std::string why = errnoText();
      ::close(fd);
      throw InputError(lock_path + ": cannot lock the map: " + why);
    }
    if (std::chrono::steady_clock::now() >= until) {
      const std::string holder = holderOf(fd);
      ::close(fd);
      throw InputError("map " + mapStem(path) + " is being written by " + holder + " (lock " + lock_path +
                       "): one writer at a time; wait for it to finish, or give --wait SECONDS");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    const std::string why = errnoText();
    ::close(fd);
    throw InputError(lock_path + ": cannot write the map's lock file: " + why);
  }
  removeStaleMapTemporaries(path);
  return MapLock(fd);
}

MapLock::MapLock(MapLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }

MapLock::~MapLock() {
  if (fd_ >= 0) ::close(fd_);
}

namespace testing {
void setCheckpointHook(CheckpointHook hook) { checkpoint_hook = hook; }
}  // namespace testing

}  // namespace vantage::io
