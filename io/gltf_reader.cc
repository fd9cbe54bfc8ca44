#include "io/gltf_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <utility>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/json_message.h"
#include "io/little_endian.h"

#if __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "io/gltf_reader.cc reads glTF's little-endian buffers by memcpy: little-endian hosts only"
#endif

namespace vantage::io::detail {
namespace {

using nlohmann::json;

std::string decodeBase64(const std::string& s, std::size_t from, bool* ok) {
  std::string out;
  out.reserve((s.size() - from) / 4 * 3);
  std::uint32_t acc = 0;
  int bits = 0;
  *ok = true;
  for (std::size_t k = from; k < s.size(); ++k) {
    const char c = s[k];
    int v;
    if (c >= 'A' && c <= 'Z')
      v = c - 'A';
    else if (c >= 'a' && c <= 'z')
      v = c - 'a' + 26;
    else if (c >= '0' && c <= '9')
      v = c - '0' + 52;
    else if (c == '+' || c == '-')
      v = 62;
    else if (c == '/' || c == '_')
      v = 63;
    else if (c == '=')
      break;
    else {
      *ok = false;
      return out;
    }
    acc = (acc << 6) | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((acc >> bits) & 0xFF));
    }
  }
  return out;
}

std::string percentDecode(const std::string& s) {
  std::string out;
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (s[k] == '%' && k + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[k + 1])) &&
        std::isxdigit(static_cast<unsigned char>(s[k + 2]))) {
      out.push_back(static_cast<char>(std::stoi(s.substr(k + 1, 2), nullptr, 16)));
      k += 2;
    } else {
      out.push_back(s[k]);
    }
  }
  return out;
}

// Extensions a file may require that change nothing in its geometry, or that this reader reads.
bool extensionReadable(const std::string& name) {
  for (const char* prefix : {"KHR_materials_", "KHR_texture_", "EXT_texture_", "KHR_lights_"})
    if (name.rfind(prefix, 0) == 0) return true;
  return name == "KHR_mesh_quantization" || name == "EXT_mesh_gpu_instancing";
}

// Byte offsets and lengths are held to 2^53 (the integers JSON numbers hold exactly), so that
// their sums and products below cannot overflow.
constexpr std::int64_t kMaxBytes = std::int64_t{1} << 53;

class GltfFile {
 public:
  explicit GltfFile(std::string path) : path_(std::move(path)) {}

  std::optional<RawMesh> read() {
    load();
    if (needsDraco()) return std::nullopt;
    RawMesh mesh;
    for (const auto& [node, parent] : rootNodes()) addNodeTree(node, parent, mesh);
    if (mesh.triangles.empty())
      throw InputError(path_ + ": the default scene has no triangles (" +
                       std::to_string(skipped_primitives_) +
                       " primitives of points or lines skipped)");
    for (auto& v : mesh.vertices) v = Eigen::Vector3d(v.x(), -v.z(), v.y());  // y up -> z up
    return mesh;
  }

 private:
  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw InputError(path_ + ": " + where + ": " + what);
  }

  // ------------------------------------------------------------ JSON access with named members
  const json& member(const json& obj, const char* key, const std::string& where) const {
    if (!obj.is_object() || !obj.contains(key)) fail(where, std::string("has no \"") + key + "\"");
    return obj.at(key);
  }
  const json& array(const char* key) const {
    static const json kEmpty = json::array();
    if (!doc_.contains(key)) return kEmpty;
    if (!doc_.at(key).is_array()) fail(key, "is not an array");
    return doc_.at(key);
  }
  std::int64_t integer(const json& v, const std::string& where, std::int64_t lo,
                       std::int64_t hi) const {
    if (!v.is_number_integer() || v.get<std::int64_t>() < lo || v.get<std::int64_t>() > hi)
      fail(where, jsonForMessage(v) + " is not an integer in [" + std::to_string(lo) + ", " +
                      std::to_string(hi) + "]");
    return v.get<std::int64_t>();
  }
  // An index into the top-level array `key`.
  std::size_t indexInto(const json& v, const char* key, const std::string& where) const {
    const auto n = static_cast<std::int64_t>(array(key).size());
    if (n == 0)
      fail(where, jsonForMessage(v) + " refers to " + key + ", which is empty or missing");
    return static_cast<std::size_t>(integer(v, where, 0, n - 1));
  }
  std::int64_t optionalInteger(const json& obj, const char* key, const std::string& where,
                               std::int64_t fallback, std::int64_t lo = 0,
                               std::int64_t hi = kMaxBytes) const {
    return obj.contains(key) ? integer(obj.at(key), where + "." + key, lo, hi) : fallback;
  }
  std::vector<double> numbers(const json& obj, const char* key, const std::string& where,
                              std::size_t n) const {
    const json& a = obj.at(key);
    if (!a.is_array() || a.size() != n)
      fail(where + "." + key, "is not an array of " + std::to_string(n) + " numbers");
    std::vector<double> out;
    for (const auto& x : a) {
      if (!x.is_number() || !std::isfinite(x.get<double>()))
        fail(where + "." + key, jsonForMessage(x) + " is not a finite number");
      out.push_back(x.get<double>());
    }
    return out;
  }

  // ------------------------------------------------------------ file, chunks, buffers
  void load() {
    data_ = readFile(path_);
    std::string text;
    if (data_.size() >= 4 && data_.compare(0, 4, "glTF") == 0) {
      if (data_.size() < 20)
        throw InputError(path_ + ": truncated GLB: " + std::to_string(data_.size()) + " bytes");
      const std::uint32_t version = readLe32(data_, 4), length = readLe32(data_, 8);
      if (version != 2)
        throw InputError(path_ + ": GLB version " + std::to_string(version) +
                         ": only glTF 2.0 is read");
      if (length > data_.size())
        throw InputError(path_ + ": truncated GLB: the header announces " + std::to_string(length) +
                         " bytes, the file has " + std::to_string(data_.size()));
      std::size_t at = 12;
      bool first = true;
      while (at + 8 <= length) {
        const std::uint32_t chunk_length = readLe32(data_, at), type = readLe32(data_, at + 4);
        if (at + 8 + chunk_length > length)
          throw InputError(path_ + ": truncated GLB: a chunk of " + std::to_string(chunk_length) +
                           " bytes at byte " + std::to_string(at) + " runs past the end");
        if (first && type != 0x4E4F534Au)
          throw InputError(path_ + ": GLB: the first chunk is not JSON");
        if (first) text = data_.substr(at + 8, chunk_length);
        if (!first && type == 0x004E4942u && !glb_bin_)
          glb_bin_ = std::make_pair(at + 8, chunk_length);
        first = false;
        at += 8 + ((chunk_length + 3u) & ~3u);
      }
      if (first) throw InputError(path_ + ": GLB: no JSON chunk");
    } else {
      if (hasSuffix(path_, ".glb"))
        throw InputError(path_ + ": not a binary glTF file (no \"glTF\" magic)");
      text = data_;
    }
    try {
      doc_ = json::parse(text);
    } catch (const json::exception& e) {  // parse_error, out_of_range (1e999)
      throw InputError(path_ + ": the glTF JSON does not parse: " + e.what());
    }
    if (!doc_.is_object()) throw InputError(path_ + ": the glTF JSON is not an object");
    const json& asset = member(doc_, "asset", "the glTF JSON");
    const json& version = member(asset, "version", "asset");
    if (!version.is_string() || version.get<std::string>().rfind("2", 0) != 0)
      fail("asset.version", jsonForMessage(version) + ": only glTF 2.0 is read");
    buffers_.resize(array("buffers").size());
  }

  // True when the file needs Draco, which Assimp decodes; InputError for an extension that
  // neither reads. Assimp ignores EXT_mesh_gpu_instancing and misreads KHR_mesh_quantization:
  // a Draco file that also uses either is refused.
  bool needsDraco() const {
    bool draco = false;
    for (const auto& e : array("extensionsRequired")) {
      const std::string name = e.is_string() ? e.get<std::string>() : jsonForMessage(e);
      if (name == "KHR_draco_mesh_compression") {
        draco = true;
        continue;
      }
      if (extensionReadable(name)) continue;
      fail("extensionsRequired",
           "the file needs " + name + ", which Vantage does not read" +
               (name == "EXT_meshopt_compression"
                    ? " (write the file uncompressed, e.g. gltf-transform copy)"
                    : ""));
    }
    if (!draco) return false;
    for (const char* key : {"extensionsUsed", "extensionsRequired"})
      for (const auto& e : array(key))
        if (e == "KHR_mesh_quantization" || e == "EXT_mesh_gpu_instancing")
          fail(key, "the file uses KHR_draco_mesh_compression with " + e.get<std::string>() +
                        ": Vantage reads Draco through Assimp, which misreads " +
                        e.get<std::string>() +
                        " (write the file without Draco, e.g. gltf-transform copy)");
    return true;
  }

  const std::string& buffer(std::size_t b) {
    if (buffers_[b]) return *buffers_[b];
    const std::string where = "buffers[" + std::to_string(b) + "]";
    const json& buf = array("buffers")[b];
    const std::int64_t length =
        integer(member(buf, "byteLength", where), where + ".byteLength", 1, kMaxBytes);
    std::string bytes;
    if (!buf.contains("uri")) {
      if (b != 0 || !glb_bin_) fail(where, "has no uri and is not the GLB's binary chunk");
      bytes = data_.substr(glb_bin_->first, glb_bin_->second);
    } else {
      if (!buf.at("uri").is_string()) fail(where + ".uri", "is not a string");
      const std::string uri = buf.at("uri").get<std::string>();
      if (uri.rfind("data:", 0) == 0) {
        const std::size_t comma = uri.find(";base64,");
        if (comma == std::string::npos) fail(where + ".uri", "a data URI that is not base64");
        bool ok = true;
        bytes = decodeBase64(uri, comma + 8, &ok);
        if (!ok) fail(where + ".uri", "its base64 data has a character outside the alphabet");
      } else {
        if (uri.find("://") != std::string::npos)
          fail(where + ".uri", "\"" + uri + "\": only local files are read");
        const auto file = std::filesystem::path(path_).parent_path() / percentDecode(uri);
        bytes = readFile(file.string());
      }
    }
    if (static_cast<std::int64_t>(bytes.size()) < length)
      fail(where, "byteLength " + std::to_string(length) + " but only " +
                      std::to_string(bytes.size()) + " bytes are there");
    buffers_[b] = std::move(bytes);
    return *buffers_[b];
  }

  // The bytes of the file and of all its buffers (each read once).
  std::int64_t bytesHeld() {
    auto n = static_cast<std::int64_t>(data_.size());
    for (std::size_t b = 0; b < buffers_.size(); ++b)
      n += static_cast<std::int64_t>(buffer(b).size());
    return n;
  }

  // The bytes of bufferViews[v] as (pointer, length, stride or 0).
  struct View {
    const char* data;
    std::int64_t length, stride;
  };
  View bufferView(const json& index, const std::string& where) {
    const std::size_t v = indexInto(index, "bufferViews", where);
    const std::string w = "bufferViews[" + std::to_string(v) + "]";
    const json& view = array("bufferViews")[v];
    const std::size_t b = indexInto(member(view, "buffer", w), "buffers", w + ".buffer");
    const std::string& bytes = buffer(b);
    const std::int64_t offset = optionalInteger(view, "byteOffset", w, 0);
    const std::int64_t length =
        integer(member(view, "byteLength", w), w + ".byteLength", 1, kMaxBytes);
    if (offset + length > static_cast<std::int64_t>(bytes.size()))
      fail(w, "bytes " + std::to_string(offset) + " to " + std::to_string(offset + length) +
                  " lie beyond buffer " + std::to_string(b) + " (" + std::to_string(bytes.size()) +
                  " bytes)");
    return View{bytes.data() + offset, length, optionalInteger(view, "byteStride", w, 0, 4, 252)};
  }

  // ------------------------------------------------------------ accessors
  static int componentSize(std::int64_t type) {
    switch (type) {
      case 5120:
      case 5121:
        return 1;
      case 5122:
      case 5123:
        return 2;
      case 5125:
      case 5126:
        return 4;
      default:
        return 0;
    }
  }
  template <class T>
  static double load(const char* p) {
    T v;
    std::memcpy(&v, p, sizeof v);
    return static_cast<double>(v);
  }
  // One value; a normalised integer maps to [0, 1] (unsigned) or [-1, 1] (signed, as the
  // specification rounds: max(c / (2^(n-1) - 1), -1)).
  static double component(const char* p, std::int64_t type, bool normalized) {
    switch (type) {
      case 5120:
        return normalized ? std::max(load<std::int8_t>(p) / 127.0, -1.0) : load<std::int8_t>(p);
      case 5121:
        return load<std::uint8_t>(p) / (normalized ? 255.0 : 1.0);
      case 5122:
        return normalized ? std::max(load<std::int16_t>(p) / 32767.0, -1.0) : load<std::int16_t>(p);
      case 5123:
        return load<std::uint16_t>(p) / (normalized ? 65535.0 : 1.0);
      case 5125:
        return load<std::uint32_t>(p);
      default:
        return load<float>(p);
    }
  }
  // InputError unless `count` elements of `components` values each, packed or with a stride,
  // from byte `offset` fit in the view.
  void requireFit(const View& view, std::int64_t offset, std::int64_t count, int components,
                  std::int64_t type, std::int64_t stride, const std::string& where) const {
    const std::int64_t size = components * componentSize(type);
    if (stride == 0) stride = size;
    if (count > 0 && offset + stride * (count - 1) + size > view.length)
      fail(where, std::to_string(count) + " elements of " + std::to_string(size) +
                      " bytes from byte " + std::to_string(offset) +
                      " do not fit in their bufferView (" + std::to_string(view.length) +
                      " bytes)");
  }
  // Reads `count` elements of `components` values each, packed or with a stride, from a view.
  void readElements(const View& view, std::int64_t offset, std::int64_t count, int components,
                    std::int64_t type, bool normalized, std::int64_t stride,
                    const std::string& where, double* out) const {
    requireFit(view, offset, count, components, type, stride, where);
    if (stride == 0) stride = components * componentSize(type);
    for (std::int64_t k = 0; k < count; ++k)
      for (int c = 0; c < components; ++c)
        out[k * components + c] =
            component(view.data + offset + k * stride + c * componentSize(type), type, normalized);
  }

  // accessors[a] as count x components values; `want` is the required type name.
  std::vector<double> accessor(const json& index, const std::string& where, const char* want,
                               bool integer_only) {
    const std::size_t a = indexInto(index, "accessors", where);
    const std::string w = "accessors[" + std::to_string(a) + "]";
    const json& acc = array("accessors")[a];
    const json& type_name = member(acc, "type", w);
    if (type_name != want)
      fail(w + ".type", jsonForMessage(type_name) + ", expected \"" + want + "\" for " + where);
    const std::string type_want = want;
    const int components = type_want == "VEC4" ? 4 : (type_want == "VEC3" ? 3 : 1);
    const std::int64_t type =
        integer(member(acc, "componentType", w), w + ".componentType", 5120, 5126);
    if (componentSize(type) == 0 ||
        (integer_only && (type == 5126 || type == 5120 || type == 5122)))
      fail(w + ".componentType", std::to_string(type) + " is not a valid type for " + where);
    const auto cached = cache_.find(a);
    if (cached != cache_.end()) return cached->second;
    const bool normalized = acc.contains("normalized") && acc.at("normalized") == true;
    const std::int64_t count = integer(member(acc, "count", w), w + ".count", 1, INT32_MAX);
    // The values are allocated once their bytes are known to be there: in the bufferView, or, for
    // the zeros of an accessor without one, as many in the file and its buffers.
    std::optional<View> view;
    std::int64_t offset = 0;
    if (acc.contains("bufferView")) {
      view = bufferView(acc.at("bufferView"), w + ".bufferView");
      offset = optionalInteger(acc, "byteOffset", w, 0);
      requireFit(*view, offset, count, components, type, view->stride, w);
    } else if (count * components * componentSize(type) > bytesHeld()) {
      fail(w + ".count", std::to_string(count) + " elements without a bufferView: more bytes (" +
                             std::to_string(count * components * componentSize(type)) +
                             ") than the file and its buffers hold (" +
                             std::to_string(bytesHeld()) + ")");
    }
    std::vector<double> values(static_cast<std::size_t>(count * components), 0.0);
    if (view)
      readElements(*view, offset, count, components, type, normalized, view->stride, w,
                   values.data());
    if (acc.contains("sparse")) {
      const std::string ws = w + ".sparse";
      const json& sparse = acc.at("sparse");
      const std::int64_t n = integer(member(sparse, "count", ws), ws + ".count", 1, count);
      const json& ind = member(sparse, "indices", ws);
      const json& val = member(sparse, "values", ws);
      const std::int64_t ind_type = integer(member(ind, "componentType", ws + ".indices"),
                                            ws + ".indices.componentType", 5121, 5125);
      if (ind_type != 5121 && ind_type != 5123 && ind_type != 5125)
        fail(ws + ".indices.componentType",
             std::to_string(ind_type) + " is not an unsigned integer type");
      std::vector<double> targets(static_cast<std::size_t>(n)),
          subst(static_cast<std::size_t>(n * components));
      readElements(
          bufferView(member(ind, "bufferView", ws + ".indices"), ws + ".indices.bufferView"),
          optionalInteger(ind, "byteOffset", ws + ".indices", 0), n, 1, ind_type, false, 0,
          ws + ".indices", targets.data());
      readElements(bufferView(member(val, "bufferView", ws + ".values"), ws + ".values.bufferView"),
                   optionalInteger(val, "byteOffset", ws + ".values", 0), n, components, type,
                   normalized, 0, ws + ".values", subst.data());
      for (std::int64_t k = 0; k < n; ++k) {
        const auto t = static_cast<std::int64_t>(targets[static_cast<std::size_t>(k)]);
        if (t >= count)
          fail(ws + ".indices",
               "index " + std::to_string(t) + " beyond count " + std::to_string(count));
        for (int c = 0; c < components; ++c)
          values[static_cast<std::size_t>(t * components + c)] =
              subst[static_cast<std::size_t>(k * components + c)];
      }
    }
    for (double v : values)
      if (!std::isfinite(v)) fail(w, "holds a non-finite value");
    cache_[a] = values;
    return values;
  }

  // ------------------------------------------------------------ scene graph
  // T R S from a translation, an (x, y, z, w) quaternion and a scale, each optional (null);
  // `where` names the rotation in the message for a zero quaternion.
  Eigen::Matrix4d trs(const double* t, const double* q, const double* s,
                      const std::string& where) const {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    if (t != nullptr) m.block<3, 1>(0, 3) = Eigen::Vector3d(t[0], t[1], t[2]);
    Eigen::Matrix3d rs = Eigen::Matrix3d::Identity();
    if (q != nullptr) {
      const Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
      if (!(quat.norm() > 1e-9)) fail(where, "is not a unit quaternion");
      rs = quat.normalized().toRotationMatrix();
    }
    if (s != nullptr) rs = rs * Eigen::Vector3d(s[0], s[1], s[2]).asDiagonal();
    m.block<3, 3>(0, 0) = rs;
    return m;
  }

  Eigen::Matrix4d localTransform(const json& node, const std::string& where) const {
    if (node.contains("matrix")) {
      const std::vector<double> a = numbers(node, "matrix", where, 16);
      return Eigen::Map<const Eigen::Matrix4d>(a.data());  // column-major, as Eigen's default
    }
    std::vector<double> t, q, s;
    if (node.contains("translation")) t = numbers(node, "translation", where, 3);
    if (node.contains("rotation")) q = numbers(node, "rotation", where, 4);
    if (node.contains("scale")) s = numbers(node, "scale", where, 3);
    return trs(t.empty() ? nullptr : t.data(), q.empty() ? nullptr : q.data(),
               s.empty() ? nullptr : s.data(), where + ".rotation");
  }

  // The default scene's root nodes (or every node no other node names as a child), with the
  // identity as their parent transform.
  std::vector<std::pair<std::size_t, Eigen::Matrix4d>> rootNodes() const {
    std::vector<std::pair<std::size_t, Eigen::Matrix4d>> roots;
    const json& scenes = array("scenes");
    if (!scenes.empty()) {
      const std::size_t s =
          doc_.contains("scene") ? indexInto(doc_.at("scene"), "scenes", "scene") : 0;
      const json& scene = scenes[s];
      if (scene.contains("nodes")) {
        if (!scene.at("nodes").is_array())
          fail("scenes[" + std::to_string(s) + "].nodes", "is not an array");
        for (const auto& n : scene.at("nodes"))
          roots.emplace_back(indexInto(n, "nodes", "scenes[" + std::to_string(s) + "].nodes"),
                             Eigen::Matrix4d::Identity());
      }
      return roots;
    }
    const json& nodes = array("nodes");
    std::vector<bool> child(nodes.size(), false);
    for (std::size_t k = 0; k < nodes.size(); ++k)
      if (nodes[k].contains("children"))
        for (const auto& c : nodes[k].at("children"))
          child[indexInto(c, "nodes", "nodes[" + std::to_string(k) + "].children")] = true;
    for (std::size_t k = 0; k < nodes.size(); ++k)
      if (!child[k]) roots.emplace_back(k, Eigen::Matrix4d::Identity());
    return roots;
  }

  // The node's instances (EXT_mesh_gpu_instancing: a translation, rotation and scale per
  // instance, applied before the node's own transform), or the identity once without it.
  std::vector<Eigen::Matrix4d> instanceTransforms(const json& node, const std::string& where) {
    const json* ext = nullptr;
    if (node.contains("extensions") && node.at("extensions").is_object() &&
        node.at("extensions").contains("EXT_mesh_gpu_instancing"))
      ext = &node.at("extensions").at("EXT_mesh_gpu_instancing");
    if (ext == nullptr) return {Eigen::Matrix4d::Identity()};
    const std::string w = where + ".extensions.EXT_mesh_gpu_instancing.attributes";
    const json& attributes =
        member(*ext, "attributes", where + ".extensions.EXT_mesh_gpu_instancing");
    std::vector<double> t, r, s;
    std::size_t count = 0;
    auto read = [&](const char* key, const char* type, int n, std::vector<double>& out) {
      if (!attributes.contains(key)) return;
      out = accessor(attributes.at(key), w + "." + key, type, false);
      const std::size_t c = out.size() / static_cast<std::size_t>(n);
      if (count != 0 && c != count)
        fail(w + "." + key,
             std::to_string(c) + " instances, but another attribute has " + std::to_string(count));
      count = c;
    };
    read("TRANSLATION", "VEC3", 3, t);
    read("ROTATION", "VEC4", 4, r);
    read("SCALE", "VEC3", 3, s);
    if (count == 0) fail(w, "has no TRANSLATION, ROTATION or SCALE");
    std::vector<Eigen::Matrix4d> out;
    for (std::size_t i = 0; i < count; ++i)
      out.push_back(trs(t.empty() ? nullptr : &t[3 * i], r.empty() ? nullptr : &r[4 * i],
                        s.empty() ? nullptr : &s[3 * i],
                        w + ".ROTATION[" + std::to_string(i) + "]"));
    return out;
  }

  void addNodeTree(std::size_t root, const Eigen::Matrix4d& parent, RawMesh& mesh) {
    std::vector<std::pair<std::size_t, Eigen::Matrix4d>> stack{{root, parent}};
    if (reached_.empty()) reached_.assign(array("nodes").size(), false);
    while (!stack.empty()) {
      const auto [k, up] = stack.back();
      stack.pop_back();
      const std::string where = "nodes[" + std::to_string(k) + "]";
      if (reached_[k])
        fail(where, "is reached twice in the scene (glTF nodes form disjoint trees)");
      reached_[k] = true;
      const json& node = array("nodes")[k];
      const Eigen::Matrix4d world = up * localTransform(node, where);
      if (node.contains("mesh")) {
        const std::size_t m = indexInto(node.at("mesh"), "meshes", where + ".mesh");
        for (const Eigen::Matrix4d& instance : instanceTransforms(node, where))
          addMesh(m, world * instance, mesh);
      }
      if (node.contains("children")) {
        if (!node.at("children").is_array()) fail(where + ".children", "is not an array");
        for (const auto& c : node.at("children"))
          stack.emplace_back(indexInto(c, "nodes", where + ".children"), world);
      }
    }
  }

  void addMesh(std::size_t m, const Eigen::Matrix4d& world, RawMesh& mesh) {
    const std::string wm = "meshes[" + std::to_string(m) + "]";
    const json& primitives = member(array("meshes")[m], "primitives", wm);
    if (!primitives.is_array()) fail(wm + ".primitives", "is not an array");
    for (std::size_t p = 0; p < primitives.size(); ++p) {
      const std::string w = wm + ".primitives[" + std::to_string(p) + "]";
      const json& prim = primitives[p];
      const std::int64_t mode = optionalInteger(prim, "mode", w, 4, 0, 6);
      if (mode < 4) {
        ++skipped_primitives_;
        continue;
      }
      const std::vector<double> pos =
          accessor(member(member(prim, "attributes", w), "POSITION", w + ".attributes"),
                   w + ".attributes.POSITION", "VEC3", false);
      const std::int64_t n_pos = static_cast<std::int64_t>(pos.size() / 3);
      std::vector<std::int64_t> idx;
      if (prim.contains("indices")) {
        for (double v : accessor(prim.at("indices"), w + ".indices", "SCALAR", true)) {
          const auto i = static_cast<std::int64_t>(v);
          if (i >= n_pos)
            fail(w + ".indices", "index " + std::to_string(i) + ", but POSITION has " +
                                     std::to_string(n_pos) + " vertices");
          idx.push_back(i);
        }
      } else {
        for (std::int64_t i = 0; i < n_pos; ++i) idx.push_back(i);
      }
      const auto n = static_cast<std::int64_t>(idx.size());
      if (mode == 4 && n % 3 != 0)
        fail(w, std::to_string(n) + " vertices, not a multiple of 3 for triangles (mode 4)");
      const auto base = static_cast<std::int64_t>(mesh.vertices.size());
      if (base + n_pos > INT32_MAX) fail(w, "the meshes exceed 2^31 vertices");
      for (std::int64_t i = 0; i < n_pos; ++i) {
        const Eigen::Vector4d v =
            world * Eigen::Vector4d(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2], 1.0);
        mesh.vertices.push_back(v.head<3>());
      }
      auto add = [&](std::int64_t a, std::int64_t b, std::int64_t c) {
        mesh.triangles.emplace_back(static_cast<int>(base + a), static_cast<int>(base + b),
                                    static_cast<int>(base + c));
      };
      if (mode == 4) {
        for (std::int64_t t = 0; t + 2 < n; t += 3) add(idx[t], idx[t + 1], idx[t + 2]);
      } else if (mode == 5) {  // strip: every other triangle reversed, to keep the winding
        for (std::int64_t t = 0; t + 2 < n; ++t)
          t % 2 == 0 ? add(idx[t], idx[t + 1], idx[t + 2]) : add(idx[t + 1], idx[t], idx[t + 2]);
      } else {  // fan
        for (std::int64_t t = 1; t + 1 < n; ++t) add(idx[0], idx[t], idx[t + 1]);
      }
    }
  }

  std::string path_;
  std::string data_;
  std::optional<std::pair<std::size_t, std::size_t>> glb_bin_;  // offset, length in data_
  json doc_;
  std::vector<std::optional<std::string>> buffers_;
  std::map<std::size_t, std::vector<double>> cache_;
  std::vector<bool> reached_;
  int skipped_primitives_ = 0;
};

}  // namespace

std::optional<RawMesh> readGltf(const std::string& path) { return GltfFile(path).read(); }

}  // namespace vantage::io::detail
