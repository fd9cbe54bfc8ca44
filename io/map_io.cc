#include "io/map_io.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <sstream>
#include <vector>

#include <octomap/OcTree.h>

#include "core/error.h"
#include "core/octomap_convert.h"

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

// Writes bytes to `path` atomically: temp file, fsync, keep the old file as .prev, rename.
void writeAtomically(const std::string& path, const std::string& bytes) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError("cannot write " + tmp + ": " + errnoText());
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t w = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      const std::string why = errnoText();
      ::close(fd);
      ::unlink(tmp.c_str());
      throw InputError("cannot write " + tmp + ": " + why);
    }
    done += static_cast<std::size_t>(w);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const std::string why = errnoText();
    ::unlink(tmp.c_str());
    throw InputError("cannot write " + tmp + ": " + why);
  }
  if (::access(path.c_str(), F_OK) == 0) {
    const std::string prev = path + ".prev";
    if (::rename(path.c_str(), prev.c_str()) != 0) {
      const std::string why = errnoText();
      ::unlink(tmp.c_str());
      throw InputError("cannot keep the previous " + path + " as " + prev + ": " + why);
    }
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = errnoText();
    ::unlink(tmp.c_str());
    throw InputError("cannot rename " + tmp + " to " + path + ": " + why);
  }
  const std::size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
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

void saveMap(const VoxelGrid& grid, const std::string& path) {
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
  w.put(fnv1a(ot_bytes.data(), ot_bytes.size()));
  const std::uint64_t slots = static_cast<std::uint64_t>(grid.numSlots());
  w.put(slots);
  w.putArray(grid.slotVoxelArray().data(), slots);
  w.putArray(grid.covarianceArray().data(), 6 * slots);
  w.putArray(grid.numViewsArray().data(), slots);
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "packed Vector3f");
  w.putArray(reinterpret_cast<const float*>(grid.viewArray().data()), 3 * grid.viewArray().size());
  w.putArray(reinterpret_cast<const float*>(grid.surfacePointArray().data()), 3 * slots);
  const std::uint64_t checksum = fnv1a(w.bytes().data(), w.bytes().size());
  w.put(checksum);

  writeAtomically(ot_path, ot_bytes);
  writeAtomically(vmap_path, w.bytes());
}

VoxelGrid loadMap(const std::string& path) {
  const std::string stem = mapStem(path);
  const std::string ot_path = stem + ".ot", vmap_path = stem + ".vmap";
  const std::string vmap = readAll(vmap_path);
  Reader r(vmap, vmap_path);
  char magic[sizeof(kMagic)];
  r.getArray(magic, sizeof(magic), "the magic number");
  if (std::memcmp(magic, kMagic, sizeof(kMagic)) != 0)
    throw InputError("map file " + vmap_path + " is not a Vantage map side file (bad magic number)");
  const auto version = r.get<std::uint32_t>("the format version");
  if (version != kMapFormatVersion)
    throw InputError("map file " + vmap_path + " has format version " + std::to_string(version) +
                     "; this build reads version " + std::to_string(kMapFormatVersion));
  if (vmap.size() < sizeof(std::uint64_t))
    throw InputError("map file " + vmap_path + " is truncated");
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
  const auto ot_hash = r.get<std::uint64_t>("the octree hash");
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
  std::vector<std::int64_t> slot_voxel(ns);
  std::vector<double> cov(6 * ns);
  std::vector<std::uint8_t> num_views(ns);
  std::vector<Eigen::Vector3f> views(k * ns), points(ns);
  r.getArray(slot_voxel.data(), ns, "the surface voxel indices");
  r.getArray(cov.data(), 6 * ns, "the covariances");
  r.getArray(num_views.data(), ns, "the view counts");
  r.getArray(reinterpret_cast<float*>(views.data()), 3 * k * ns, "the stored views");
  r.getArray(reinterpret_cast<float*>(points.data()), 3 * ns, "the surface points");
  const std::size_t body = r.pos();
  const auto checksum = r.get<std::uint64_t>("the checksum");
  if (r.pos() != vmap.size())
    throw InputError("map file " + vmap_path + " has " + std::to_string(vmap.size() - r.pos()) +
                     " unexpected trailing bytes");
  if (checksum != fnv1a(vmap.data(), body))
    throw InputError("map file " + vmap_path + " is corrupt (checksum mismatch)");

  const std::string ot = readAll(ot_path);
  if (ot.size() != ot_size)
    throw InputError("map file " + ot_path + " has " + std::to_string(ot.size()) + " bytes, " + vmap_path +
                     " expects " + std::to_string(ot_size) + " (truncated, or not the octree of this map)");
  if (fnv1a(ot.data(), ot.size()) != ot_hash)
    throw InputError("map file " + ot_path + " does not match " + vmap_path +
                     " (hash mismatch: corrupt, or written by another save)");

  VoxelGrid grid(box, o);
  if (grid.nx() != nx || grid.ny() != ny || grid.nz() != nz)
    throw InputError("map file " + vmap_path + " declares " + std::to_string(nx) + " x " + std::to_string(ny) +
                     " x " + std::to_string(nz) + " voxels, its box gives " + std::to_string(grid.nx()) +
                     " x " + std::to_string(grid.ny()) + " x " + std::to_string(grid.nz()));
  // The .ot header ("# Octomap OcTree file", "id OcTree", "size N", "res R", "data"), parsed here
  // so that OctoMap's reader does not print; the body goes to OcTree::readData.
  std::istringstream ot_in(ot);
  std::string line, id;
  double res = 0;
  bool data = false;
  if (!std::getline(ot_in, line) || line.rfind("# Octomap OcTree file", 0) != 0)
    throw InputError("map file " + ot_path + " is not an OctoMap .ot file");
  while (std::getline(ot_in, line)) {
    std::istringstream fields(line);
    std::string token;
    fields >> token;
    if (token == "id") fields >> id;
    if (token == "res") fields >> res;
    if (token == "data") {
      data = true;
      break;
    }
  }
  if (!data || id != "OcTree" || !(res > 0))
    throw InputError("map file " + ot_path + " is not an OctoMap OcTree (.ot) file (id \"" + id + "\")");
  auto tree = std::make_unique<octomap::OcTree>(res);
  tree->readData(ot_in);
  if (!ot_in) throw InputError("map file " + ot_path + " is truncated or corrupt (octree data)");
  occupancyFromOcTree(*tree, grid);
  grid.restore(grid.logOddsArray(), grid.stateArray(), std::move(slot_voxel), std::move(cov),
               std::move(num_views), std::move(views), std::move(points));
  return grid;
}

}  // namespace vantage::io
