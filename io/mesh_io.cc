#include "io/mesh_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>
#include <sstream>

#include "core/check.h"
#include "core/error.h"
#include "io/atomic_file.h"
#include "io/assimp_reader.h"
#include "io/gltf_reader.h"

namespace vantage::io {
namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// A mesh as read, in the file's coordinates and in double (readMesh places it, then stores it as
// float).
using detail::RawMesh;

// Checks shared by PLY and OBJ once the mesh is assembled: `face_of_index` names the file's face
// of each raw index; `index_base` is added to indices in messages (OBJ counts from 1).
void checkMesh(const std::string& path, const RawMesh& mesh,
               const std::vector<std::int64_t>& raw_indices, const char* face_word,
               const std::vector<int>& face_of_index, int index_base) {
  const std::int64_t n = static_cast<std::int64_t>(mesh.vertices.size());
  for (std::size_t k = 0; k < raw_indices.size(); ++k) {
    const std::int64_t i = raw_indices[k];
    if (i < 0 || i >= n) {
      throw InputError(path + ": " + face_word + " " + std::to_string(face_of_index[k]) +
                       " uses vertex index " + std::to_string(i + index_base) + ", but the mesh has " +
                       std::to_string(n) + " vertices");
    }
  }
  if (mesh.triangles.empty()) throw InputError(path + ": the mesh has no triangles");
}

// ---------------------------------------------------------------- PLY

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool parsePlyType(const std::string& s, PlyType& t) {
  if (s == "char" || s == "int8") t = PlyType::Int8;
  else if (s == "uchar" || s == "uint8") t = PlyType::UInt8;
  else if (s == "short" || s == "int16") t = PlyType::Int16;
  else if (s == "ushort" || s == "uint16") t = PlyType::UInt16;
  else if (s == "int" || s == "int32") t = PlyType::Int32;
  else if (s == "uint" || s == "uint32") t = PlyType::UInt32;
  else if (s == "float" || s == "float32") t = PlyType::Float32;
  else if (s == "double" || s == "float64") t = PlyType::Float64;
  else return false;
  return true;
}

int plyTypeSize(PlyType t) {
  switch (t) {
    case PlyType::Int8: case PlyType::UInt8: return 1;
    case PlyType::Int16: case PlyType::UInt16: return 2;
    case PlyType::Int32: case PlyType::UInt32: case PlyType::Float32: return 4;
    case PlyType::Float64: return 8;
  }
  return 0;
}

struct PlyProperty {
  std::string name;
  bool is_list = false;
  PlyType count_type = PlyType::UInt8;
  PlyType type = PlyType::Float32;
};

struct PlyElement {
  std::string name;
  std::int64_t count = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyFormat { Ascii, BinaryLittle, BinaryBig };

// Reads values of the data section, ascii or binary, with truncation checks.
class PlyReader {
 public:
  PlyReader(const std::string& path, const std::string& data, std::size_t pos, PlyFormat format)
      : path_(path), data_(data), pos_(pos), format_(format) {}

  void setContext(const std::string& element, std::int64_t item) {
    element_ = element;
    item_ = item;
  }

  double read(PlyType t) {
    if (format_ == PlyFormat::Ascii) return readAscii();
    const int size = plyTypeSize(t);
    if (pos_ + static_cast<std::size_t>(size) > data_.size()) truncated();
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, static_cast<std::size_t>(size));
    pos_ += static_cast<std::size_t>(size);
    const bool little_host = hostIsLittle();
    const bool little_file = format_ == PlyFormat::BinaryLittle;
    if (little_host != little_file) std::reverse(b, b + size);
    switch (t) {
      case PlyType::Int8: { std::int8_t v; std::memcpy(&v, b, 1); return v; }
      case PlyType::UInt8: { std::uint8_t v; std::memcpy(&v, b, 1); return v; }
      case PlyType::Int16: { std::int16_t v; std::memcpy(&v, b, 2); return v; }
      case PlyType::UInt16: { std::uint16_t v; std::memcpy(&v, b, 2); return v; }
      case PlyType::Int32: { std::int32_t v; std::memcpy(&v, b, 4); return v; }
      case PlyType::UInt32: { std::uint32_t v; std::memcpy(&v, b, 4); return v; }
      case PlyType::Float32: { float v; std::memcpy(&v, b, 4); return v; }
      case PlyType::Float64: { double v; std::memcpy(&v, b, 8); return v; }
    }
    return 0;
  }

  // Bytes of the data section not read yet.
  std::size_t remaining() const { return data_.size() - pos_; }

 private:
  static bool hostIsLittle() {
    const std::uint16_t one = 1;
    unsigned char c;
    std::memcpy(&c, &one, 1);
    return c == 1;
  }

  double readAscii() {
    while (pos_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[pos_]))) ++pos_;
    if (pos_ >= data_.size()) truncated();
    std::size_t end = pos_;
    while (end < data_.size() && !std::isspace(static_cast<unsigned char>(data_[end]))) ++end;
    const std::string token = data_.substr(pos_, end - pos_);
    pos_ = end;
    char* stop = nullptr;
    const double v = std::strtod(token.c_str(), &stop);
    if (stop == token.c_str() || *stop != '\0') {
      throw InputError(path_ + ": PLY data: \"" + token + "\" is not a number (element " +
                       element_ + " " + std::to_string(item_) + ")");
    }
    return v;
  }

  [[noreturn]] void truncated() const {
    throw InputError(path_ + ": truncated: the file ends inside element " + element_ + " " +
                     std::to_string(item_));
  }

  const std::string& path_;
  const std::string& data_;
  std::size_t pos_;
  PlyFormat format_;
  std::string element_;
  std::int64_t item_ = 0;
};

struct PlyParse {
  RawMesh mesh;
  std::vector<std::int64_t> raw_indices;
  std::vector<int> face_of_index;
  std::vector<std::string> comments;
};

PlyParse parsePly(const std::string& path, bool want_faces) {
  const std::string data = readFile(path);
  std::size_t pos = 0;
  int line_no = 0;
  auto nextLine = [&](std::string& line) {
    if (pos >= data.size()) return false;
    std::size_t end = data.find('\n', pos);
    if (end == std::string::npos) end = data.size();
    line = data.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    pos = std::min(end + 1, data.size());
    ++line_no;
    return true;
  };
  auto headerError = [&](const std::string& what) -> InputError {
    return InputError(path + ":" + std::to_string(line_no) + ": PLY header: " + what);
  };

  std::string line;
  if (!nextLine(line) || line != "ply") throw InputError(path + ": not a PLY file (the first line is not \"ply\")");
  PlyParse out;
  std::vector<PlyElement> elements;
  bool have_format = false, have_end = false;
  PlyFormat format = PlyFormat::Ascii;
  while (nextLine(line)) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key.empty()) continue;
    if (key == "end_header") {
      have_end = true;
      break;
    }
    if (key == "comment" || key == "obj_info") {
      if (key == "comment") out.comments.push_back(line.size() > 8 ? line.substr(8) : "");
      continue;
    }
    if (key == "format") {
      std::string f, version;
      words >> f >> version;
      if (f == "ascii") format = PlyFormat::Ascii;
      else if (f == "binary_little_endian") format = PlyFormat::BinaryLittle;
      else if (f == "binary_big_endian") format = PlyFormat::BinaryBig;
      else throw headerError("unknown format \"" + f + "\"");
      have_format = true;
    } else if (key == "element") {
      PlyElement e;
      std::string count;
      words >> e.name >> count;
      char* stop = nullptr;
      const long long c = std::strtoll(count.c_str(), &stop, 10);
      if (e.name.empty() || count.empty() || *stop != '\0' || c < 0)
        throw headerError("bad element line \"" + line + "\"");
      e.count = c;
      elements.push_back(e);
    } else if (key == "property") {
      if (elements.empty()) throw headerError("property before any element");
      PlyProperty p;
      std::string t;
      words >> t;
      if (t == "list") {
        std::string ct, it;
        words >> ct >> it >> p.name;
        p.is_list = true;
        if (!parsePlyType(ct, p.count_type)) throw headerError("unknown property type \"" + ct + "\"");
        if (!parsePlyType(it, p.type)) throw headerError("unknown property type \"" + it + "\"");
      } else {
        words >> p.name;
        if (!parsePlyType(t, p.type)) throw headerError("unknown property type \"" + t + "\"");
      }
      if (p.name.empty()) throw headerError("property without a name");
      elements.back().properties.push_back(p);
    } else {
      throw headerError("unknown keyword \"" + key + "\"");
    }
  }
  if (!have_end) throw InputError(path + ": PLY header has no end_header line (truncated file?)");
  if (!have_format) throw InputError(path + ": PLY header has no format line");

  PlyReader reader(path, data, pos, format);
  bool saw_vertex = false;
  for (const PlyElement& e : elements) {
    const bool is_vertex = e.name == "vertex";
    const bool is_face = e.name == "face";
    int ix = -1, iy = -1, iz = -1, iface = -1;
    for (std::size_t k = 0; k < e.properties.size(); ++k) {
      const auto& p = e.properties[k];
      if (is_vertex && !p.is_list) {
        if (p.name == "x") ix = static_cast<int>(k);
        if (p.name == "y") iy = static_cast<int>(k);
        if (p.name == "z") iz = static_cast<int>(k);
      }
      if (is_face && p.is_list && (iface < 0 || p.name == "vertex_indices" || p.name == "vertex_index"))
        iface = static_cast<int>(k);
    }
    if (is_vertex) {
      saw_vertex = true;
      if (ix < 0 || iy < 0 || iz < 0)
        throw InputError(path + ": PLY header: element vertex lacks property x, y or z");
    }
    if (e.properties.empty()) continue;  // items without properties hold no bytes
    if (is_vertex) {
      // Room for no more vertices than the bytes left can hold (the count is only the header's
      // word; a file that ends sooner is refused as truncated where it ends): binary, the
      // scalars and list lengths of an item; ascii, a character and a separator per property.
      std::size_t item_bytes = 0;
      for (const auto& p : e.properties)
        item_bytes +=
            format == PlyFormat::Ascii ? 2 : plyTypeSize(p.is_list ? p.count_type : p.type);
      const std::size_t fit = (reader.remaining() + 1) / item_bytes;
      out.mesh.vertices.reserve(std::min(static_cast<std::size_t>(e.count), fit));
    }
    std::vector<std::int64_t> poly;
    for (std::int64_t item = 0; item < e.count; ++item) {
      reader.setContext(e.name, item);
      Eigen::Vector3d v = Eigen::Vector3d::Zero();
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const auto& p = e.properties[k];
        if (!p.is_list) {
          const double value = reader.read(p.type);
          if (is_vertex) {
            if (static_cast<int>(k) == ix) v.x() = value;
            if (static_cast<int>(k) == iy) v.y() = value;
            if (static_cast<int>(k) == iz) v.z() = value;
          }
          continue;
        }
        const double count_d = reader.read(p.count_type);
        if (!(count_d >= 0) || count_d > 1e6)
          throw InputError(path + ": PLY data: element " + e.name + " " + std::to_string(item) +
                           " has a bad list length");
        const int count = static_cast<int>(count_d);
        const bool indices = is_face && static_cast<int>(k) == iface && want_faces;
        poly.clear();
        for (int j = 0; j < count; ++j) {
          const double index = reader.read(p.type);
          if (!indices) continue;
          if (!(index == std::floor(index) && std::abs(index) < 9e18))
            throw InputError(path + ": PLY data: face " + std::to_string(item) +
                             " has vertex index " + formatValue(index) + ": not a whole number");
          poly.push_back(static_cast<std::int64_t>(index));
        }
        if (indices) {
          for (int j = 1; j + 1 < count; ++j) {
            out.raw_indices.insert(out.raw_indices.end(), {poly[0], poly[static_cast<std::size_t>(j)],
                                                            poly[static_cast<std::size_t>(j) + 1]});
            out.face_of_index.insert(out.face_of_index.end(), 3, static_cast<int>(item));
          }
        }
      }
      if (is_vertex) {
        if (!v.allFinite())
          throw InputError(path + ": vertex " + std::to_string(item) + " has a non-finite coordinate");
        out.mesh.vertices.push_back(v);
      }
    }
  }
  if (!saw_vertex) throw InputError(path + ": PLY header has no vertex element");
  return out;
}

void assembleTriangles(PlyParse& p) {
  const std::int64_t n = static_cast<std::int64_t>(p.mesh.vertices.size());
  p.mesh.triangles.reserve(p.raw_indices.size() / 3);
  for (std::size_t k = 0; k + 2 < p.raw_indices.size(); k += 3) {
    bool ok = true;
    for (int j = 0; j < 3; ++j) ok = ok && p.raw_indices[k + j] >= 0 && p.raw_indices[k + j] < n;
    if (ok)
      p.mesh.triangles.emplace_back(static_cast<int>(p.raw_indices[k]), static_cast<int>(p.raw_indices[k + 1]),
                                    static_cast<int>(p.raw_indices[k + 2]));
  }
}

RawMesh readPly(const std::string& path) {
  PlyParse p = parsePly(path, true);
  assembleTriangles(p);
  checkMesh(path, p.mesh, p.raw_indices, "face", p.face_of_index, 0);
  return std::move(p.mesh);
}

// ---------------------------------------------------------------- OBJ

RawMesh readObj(const std::string& path) {
  const std::string data = readFile(path);
  PlyParse p;
  std::istringstream in(data);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string key;
    words >> key;
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    if (key == "v") {
      std::string t[3];
      words >> t[0] >> t[1] >> t[2];
      Eigen::Vector3d v;
      for (int a = 0; a < 3; ++a) {
        char* stop = nullptr;
        v[a] = std::strtod(t[a].c_str(), &stop);
        if (t[a].empty() || *stop != '\0') throw InputError(where + "vertex needs three numbers x y z");
      }
      if (!v.allFinite()) throw InputError(where + "vertex has a non-finite coordinate");
      p.mesh.vertices.push_back(v);
    } else if (key == "f") {
      std::vector<std::int64_t> poly;
      std::string token;
      while (words >> token) {
        char* stop = nullptr;
        const long long i = std::strtoll(token.c_str(), &stop, 10);
        if (stop == token.c_str() || (*stop != '\0' && *stop != '/') || i == 0)
          throw InputError(where + "face index \"" + token + "\" is not a vertex number");
        // 1-based; negative counts back from the last vertex defined so far.
        poly.push_back(i > 0 ? i - 1 : static_cast<std::int64_t>(p.mesh.vertices.size()) + i);
      }
      if (poly.size() < 3) throw InputError(where + "face needs at least three vertices");
      for (std::size_t j = 1; j + 1 < poly.size(); ++j) {
        p.raw_indices.insert(p.raw_indices.end(), {poly[0], poly[j], poly[j + 1]});
        p.face_of_index.insert(p.face_of_index.end(), 3, line_no);
      }
    }
  }
  assembleTriangles(p);
  // OBJ faces are named by their line, indices as written (1-based).
  checkMesh(path, p.mesh, p.raw_indices, "face on line", p.face_of_index, 1);
  return std::move(p.mesh);
}

// ---------------------------------------------------------------- through Assimp

// Assimp tells a binary STL from an ascii one by its size (84 + 50 bytes a triangle); a binary
// file cut short would only get "Failed to determine STL storage representation".
void checkStlSize(const std::string& path, const std::string& data) {
  std::size_t first = 0;
  while (first < data.size() && std::isspace(static_cast<unsigned char>(data[first]))) ++first;
  if (data.compare(first, 5, "solid") == 0) return;  // ascii, or a binary one that says "solid"
  if (data.size() < 84)
    throw InputError(path + ": truncated binary STL: " + std::to_string(data.size()) +
                     " bytes, shorter than the 84-byte header");
  std::uint32_t n = 0;
  std::memcpy(&n, data.data() + 80, 4);  // little-endian hosts only
  if (data.size() != 84 + 50ull * n)
    throw InputError(path + ": truncated binary STL: the header announces " + std::to_string(n) +
                     " triangles (" + std::to_string(84 + 50ull * n) + " bytes) but the file has " +
                     std::to_string(data.size()) + " bytes");
}

const char* const kSupported = ".ply, .obj, .gltf, .glb, .stl, .dae, .fbx, .3ds";

RawMesh readRawMesh(const std::string& path) {
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  if (ext == ".ply") return readPly(path);
  if (ext == ".obj") return readObj(path);
  if (ext == ".gltf" || ext == ".glb") {
    if (std::optional<RawMesh> mesh = detail::readGltf(path)) return std::move(*mesh);
    return detail::readWithAssimp(path, "", detail::AssimpFormat::Gltf);  // Draco
  }
  using detail::AssimpFormat;
  AssimpFormat format;
  if (ext == ".stl") format = AssimpFormat::Stl;
  else if (ext == ".dae") format = AssimpFormat::Collada;
  else if (ext == ".fbx") format = AssimpFormat::Fbx;
  else if (ext == ".3ds") format = AssimpFormat::ThreeDs;
  else throw InputError(path + ": unknown mesh format \"" + ext + "\" (supported: " + kSupported + ")");
  const std::string bytes = readFile(path);
  if (format == AssimpFormat::Stl) checkStlSize(path, bytes);
  return detail::readWithAssimp(path, bytes, format);
}

}  // namespace

const char* meshUpName(MeshPlacement::Up up) { return up == MeshPlacement::Up::Y ? "y" : "z"; }

void MeshPlacement::validate(const std::string& scale_field) const {
  if (!(std::isfinite(scale) && scale > 0)) failOption(scale_field, scale, "must be a finite number > 0");
}

TriangleMesh readMesh(const std::string& path, const MeshPlacement& placement, Eigen::Vector3d* moved_by_m) {
  placement.validate();
  RawMesh raw = readRawMesh(path);
  for (auto& v : raw.vertices) {
    v *= placement.scale;
    if (placement.up == MeshPlacement::Up::Y) v = Eigen::Vector3d(v.x(), -v.z(), v.y());  // +90 deg about x
    if (placement.to_world) v = placement.to_world(v);
  }
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  if (placement.on_ground) {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const auto& v : raw.vertices) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    // 0 - x, not -x: no -0 in scene.json
    shift = Eigen::Vector3d(0.0 - 0.5 * (lo.x() + hi.x()), 0.0 - 0.5 * (lo.y() + hi.y()), 0.0 - lo.z());
  }
  TriangleMesh mesh;
  mesh.vertices_m.reserve(raw.vertices.size());
  for (const auto& v : raw.vertices) {
    const Eigen::Vector3f w = (v + shift).cast<float>();
    if (!w.allFinite())
      throw InputError(path + ": a vertex is beyond float range after scaling by " + formatValue(placement.scale));
    mesh.vertices_m.push_back(w);
  }
  mesh.triangles = std::move(raw.triangles);
  if (moved_by_m) *moved_by_m = shift;
  return mesh;
}

PlyPoints readPlyPoints(const std::string& path) {
  PlyParse p = parsePly(path, false);
  PlyPoints out;
  out.points.reserve(p.mesh.vertices.size());
  for (std::size_t k = 0; k < p.mesh.vertices.size(); ++k) {
    out.points.push_back(p.mesh.vertices[k].cast<float>());
    if (!out.points.back().allFinite())
      throw InputError(path + ": vertex " + std::to_string(k) + " is beyond float range");
  }
  out.comments = std::move(p.comments);
  return out;
}

void writePlyMesh(const std::string& path, const TriangleMesh& mesh,
                  const std::vector<std::string>& comments) {
  std::ostringstream header;
  header << "ply\nformat binary_little_endian 1.0\n";
  for (const auto& c : comments) header << "comment " << c << "\n";
  header << "element vertex " << mesh.vertices_m.size() << "\nproperty float x\nproperty float y\n"
         << "property float z\nelement face " << mesh.triangles.size()
         << "\nproperty list uchar int vertex_indices\nend_header\n";
  std::string out = header.str();
  const std::size_t head = out.size();
  out.resize(head + 12 * mesh.vertices_m.size() + 13 * mesh.triangles.size());
  char* w = out.data() + head;
  for (const auto& v : mesh.vertices_m) {
    std::memcpy(w, v.data(), 12);  // little-endian hosts
    w += 12;
  }
  for (const auto& t : mesh.triangles) {
    *w++ = 3;
    std::memcpy(w, t.data(), 12);
    w += 12;
  }
  writeFileAtomic(path, out);
}

}  // namespace vantage::io
