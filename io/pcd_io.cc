#include "io/pcd_io.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/error.h"
#include "io/atomic_file.h"

// Binary and binary_compressed data are read (and written) by memcpy into host floats and
// integers, and PCD stores them little-endian: little-endian hosts only.
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "io/pcd_io.cc reads PCD binary data by memcpy: little-endian hosts only"
#endif

namespace vantage::io {
namespace {

// The header lines of PCD v0.7 in the order the spec requires; COUNT and VIEWPOINT may be left out.
constexpr const char* kKeys[] = {"VERSION", "FIELDS", "SIZE",      "TYPE",   "COUNT",
                                 "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
constexpr std::size_t kNumKeys = sizeof kKeys / sizeof kKeys[0];
constexpr const char* kKeyOrder =
    "VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS, DATA";
bool isOptional(const std::string& key) { return key == "COUNT" || key == "VIEWPOINT"; }

constexpr std::uint64_t kMaxDimension = 4294967295u;  // WIDTH, HEIGHT, POINTS: 32-bit in PCL
constexpr std::uint64_t kMaxCount = 1000000;          // COUNT per field (FPFH 33, VFH 308, ...)
constexpr double kQuaternionTolerance = 1e-3;

struct Field {
  std::string name;
  std::uint64_t size = 0;           // bytes per element (SIZE)
  char type = '?';                  // TYPE: I, U or F
  std::uint64_t count = 1;          // elements (COUNT)
  std::uint64_t bytes_before = 0;   // bytes of the fields before it in one point
  std::uint64_t values_before = 0;  // ascii values of the fields before it on one line
};

std::string num(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}
std::string shortNum(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

// One line from `pos` (without its '\n' or a trailing '\r'); false at the end of `text`.
bool nextLine(const std::string& text, std::size_t& pos, std::string& line) {
  if (pos >= text.size()) return false;
  const std::size_t end = text.find('\n', pos);
  if (end == std::string::npos) {
    line = text.substr(pos);
    pos = text.size();
  } else {
    line = text.substr(pos, end - pos);
    pos = end + 1;
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return true;
}

// A whole number in [0, max] written with digits only.
bool parseWhole(const std::string& token, std::uint64_t max, std::uint64_t& value) {
  if (token.empty()) return false;
  value = 0;
  for (const char c : token) {
    if (c < '0' || c > '9') return false;
    value = value * 10 + static_cast<std::uint64_t>(c - '0');
    if (value > max) return false;
  }
  return true;
}

// A number as strtod reads it ("nan" and "inf" included), with nothing after it.
bool parseNumber(const std::string& token, double& value) {
  char* stop = nullptr;
  value = std::strtod(token.c_str(), &stop);
  return !token.empty() && *stop == '\0';
}

// LZF decompression (liblzf's format, as PCL writes it). Each control byte c starts either a
// literal run (c < 32: the next c + 1 bytes are copied) or a back-reference (length (c >> 5) + 2,
// where (c >> 5) == 7 adds the next byte to the length; offset ((c & 0x1f) << 8) + next byte + 1
// bytes back from the end of the output). Returns "" or what is wrong with the stream.
std::string lzfDecompress(const unsigned char* in, std::size_t in_size, std::size_t out_size,
                          std::string& out) {
  out.clear();
  out.reserve(out_size);
  std::size_t ip = 0;
  while (ip < in_size) {
    const std::size_t at = ip;
    const unsigned ctrl = in[ip++];
    if (ctrl < 32) {
      const std::size_t run = ctrl + 1;
      if (run > in_size - ip)
        return "literal run at compressed byte " + std::to_string(at) +
               " runs past the end of the stream";
      if (run > out_size - out.size())
        return "literal run at compressed byte " + std::to_string(at) +
               " overruns the uncompressed size " + std::to_string(out_size);
      out.append(reinterpret_cast<const char*>(in + ip), run);
      ip += run;
    } else {
      std::size_t length = ctrl >> 5;
      if (length == 7) {
        if (ip >= in_size)
          return "back-reference at compressed byte " + std::to_string(at) +
                 " runs past the end of the stream";
        length += in[ip++];
      }
      length += 2;
      if (ip >= in_size)
        return "back-reference at compressed byte " + std::to_string(at) +
               " runs past the end of the stream";
      const std::size_t offset = ((ctrl & 0x1fu) << 8) + in[ip++] + 1;
      if (offset > out.size())
        return "back-reference at compressed byte " + std::to_string(at) +
               " points before the start of the output";
      if (length > out_size - out.size())
        return "back-reference at compressed byte " + std::to_string(at) +
               " overruns the uncompressed size " + std::to_string(out_size);
      const std::size_t from = out.size() - offset;
      for (std::size_t k = 0; k < length; ++k) out.push_back(out[from + k]);  // may overlap itself
    }
  }
  if (out.size() != out_size)
    return "decompresses to " + std::to_string(out.size()) + " bytes, expected " +
           std::to_string(out_size);
  return "";
}

// A float or double coordinate (the header check allows only these).
double readCoordinate(const char* p, std::uint64_t size) {
  if (size == 4) {
    float f;
    std::memcpy(&f, p, 4);
    return f;
  }
  double d;
  std::memcpy(&d, p, 8);
  return d;
}

struct Header {
  std::vector<Field> fields;
  std::size_t x = 0, y = 0, z = 0;  // indices into fields
  std::uint64_t width = 0, height = 0, points = 0;
  std::uint64_t point_bytes = 0;   // sum of SIZE * COUNT
  std::uint64_t point_values = 0;  // sum of COUNT
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  std::string data;            // ascii, binary or binary_compressed
  std::size_t data_start = 0;  // byte after the DATA line
};

class PcdReader {
 public:
  PcdReader(const std::string& path, const std::string& text) : path_(path), text_(text) {}

  PointCloudFrame read() {
    readHeader();
    r_ = h_.q.toRotationMatrix();
    cloud_.origin_m = h_.t;
    if (h_.data == "ascii")
      readAscii();
    else if (h_.data == "binary")
      readBinary();
    else
      readCompressed();
    return std::move(cloud_);
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw InputError(path_ + ": " + what); }
  [[noreturn]] void failLine(const std::string& what) const {
    fail("line " + std::to_string(line_no_) + ": " + what);
  }

  void readHeader() {
    std::size_t next = 0;  // index into kKeys of the next line expected
    std::string line;
    while (next < kNumKeys) {
      if (!nextLine(text_, pos_, line)) {
        while (isOptional(kKeys[next])) ++next;
        fail(std::string("header ends without a ") + kKeys[next] + " line");
      }
      ++line_no_;
      std::vector<std::string> w = words(line);
      if (w.empty()) continue;
      if (w[0][0] == '#') {
        readComment(line);
        continue;
      }
      const std::string key = w[0];
      w.erase(w.begin());
      std::size_t at = 0;
      while (at < kNumKeys && key != kKeys[at]) ++at;
      if (at == kNumKeys)
        failLine("unknown header line \"" + key + "\" (PCD v0.7 has " + kKeyOrder + ")");
      if (at < next)
        failLine(key + " is repeated or out of order (the order is " + kKeyOrder + ")");
      for (std::size_t k = next; k < at; ++k)
        if (!isOptional(kKeys[k]))
          failLine(std::string("expected a ") + kKeys[k] + " line before " + key);
      next = at + 1;
      readHeaderLine(key, w);
    }
    h_.data_start = pos_;
  }

  // "# max_range_m R" sets the range; any other comment is ignored.
  void readComment(const std::string& line) {
    const std::vector<std::string> w = words(line.substr(line.find('#') + 1));
    if (w.empty() || w[0] != "max_range_m") return;
    double r = 0;
    if (w.size() != 2 || !parseNumber(w[1], r) || !std::isfinite(r) || !(r > 0))
      failLine("comment \"# max_range_m\" needs one finite number > 0");
    cloud_.max_range_m = r;
  }

  void requireOneValue(const std::string& key, const std::vector<std::string>& w) const {
    if (w.size() != 1) failLine(key + " needs one value (got " + std::to_string(w.size()) + ")");
  }
  void requireOnePerField(const std::string& key, const std::vector<std::string>& w) const {
    if (w.size() != h_.fields.size())
      failLine(key + " has " + std::to_string(w.size()) + " values but FIELDS has " +
               std::to_string(h_.fields.size()));
  }
  std::uint64_t dimension(const std::string& key, const std::vector<std::string>& w) const {
    requireOneValue(key, w);
    std::uint64_t v = 0;
    if (!parseWhole(w[0], kMaxDimension, v))
      failLine(key + " \"" + w[0] + "\" is not a whole number in [0, " +
               std::to_string(kMaxDimension) + "]");
    return v;
  }

  void readHeaderLine(const std::string& key, const std::vector<std::string>& w) {
    if (key == "VERSION") {
      requireOneValue(key, w);
      if (w[0] != "0.7" && w[0] != ".7")
        failLine("VERSION " + w[0] + " is not supported (only PCD 0.7, written 0.7 or .7)");
    } else if (key == "FIELDS") {
      readFields(w);
    } else if (key == "SIZE") {
      requireOnePerField(key, w);
      for (std::size_t i = 0; i < w.size(); ++i)
        if (!parseWhole(w[i], 8, h_.fields[i].size) || h_.fields[i].size == 0)
          failLine("SIZE \"" + w[i] + "\" of field " + h_.fields[i].name +
                   " is not a whole number in [1, 8]");
    } else if (key == "TYPE") {
      requireOnePerField(key, w);
      for (std::size_t i = 0; i < w.size(); ++i) {
        if (w[i] != "I" && w[i] != "U" && w[i] != "F")
          failLine("TYPE \"" + w[i] + "\" of field " + h_.fields[i].name + " is not I, U or F");
        h_.fields[i].type = w[i][0];
      }
    } else if (key == "COUNT") {
      requireOnePerField(key, w);
      for (std::size_t i = 0; i < w.size(); ++i)
        if (!parseWhole(w[i], kMaxCount, h_.fields[i].count) || h_.fields[i].count == 0)
          failLine("COUNT \"" + w[i] + "\" of field " + h_.fields[i].name +
                   " is not a whole number in [1, " + std::to_string(kMaxCount) + "]");
    } else if (key == "WIDTH") {
      checkCoordinateFields();  // SIZE, TYPE and COUNT are all known once WIDTH comes
      h_.width = dimension(key, w);
    } else if (key == "HEIGHT") {
      h_.height = dimension(key, w);
    } else if (key == "VIEWPOINT") {
      readViewpoint(w);
    } else if (key == "POINTS") {
      h_.points = dimension(key, w);
      if (h_.width * h_.height != h_.points)  // both < 2^32: no overflow
        failLine("POINTS " + std::to_string(h_.points) + " disagrees with WIDTH " +
                 std::to_string(h_.width) + " x HEIGHT " + std::to_string(h_.height) + " = " +
                 std::to_string(h_.width * h_.height));
    } else {  // DATA
      requireOneValue(key, w);
      if (w[0] != "ascii" && w[0] != "binary" && w[0] != "binary_compressed")
        failLine("unknown DATA kind \"" + w[0] +
                 "\" (expected ascii, binary or binary_compressed)");
      h_.data = w[0];
    }
  }

  void readFields(const std::vector<std::string>& names) {
    bool seen[3] = {false, false, false};
    std::size_t* index[3] = {&h_.x, &h_.y, &h_.z};
    const char* axis[3] = {"x", "y", "z"};
    for (std::size_t i = 0; i < names.size(); ++i) {
      for (int a = 0; a < 3; ++a) {
        if (names[i] != axis[a]) continue;
        if (seen[a]) failLine(std::string("FIELDS names ") + axis[a] + " twice");
        seen[a] = true;
        *index[a] = i;
      }
      Field f;
      f.name = names[i];
      h_.fields.push_back(f);
    }
    for (int a = 0; a < 3; ++a)
      if (!seen[a]) failLine(std::string("FIELDS has no ") + axis[a] + ": x, y and z are required");
  }

  void checkCoordinateFields() {
    for (const std::size_t i : {h_.x, h_.y, h_.z}) {
      const Field& f = h_.fields[i];
      if (f.type != 'F' || (f.size != 4 && f.size != 8) || f.count != 1)
        fail("field " + f.name + " is TYPE " + f.type + ", SIZE " + std::to_string(f.size) +
             ", COUNT " + std::to_string(f.count) +
             ": x, y and z must be float (TYPE F, SIZE 4 or 8, COUNT 1)");
    }
    for (Field& f : h_.fields) {
      f.bytes_before = h_.point_bytes;
      f.values_before = h_.point_values;
      h_.point_bytes += f.size * f.count;
      h_.point_values += f.count;
    }
  }

  void readViewpoint(const std::vector<std::string>& w) {
    double v[7];
    bool ok = w.size() == 7;
    for (std::size_t i = 0; ok && i < 7; ++i) ok = parseNumber(w[i], v[i]);
    if (!ok) failLine("VIEWPOINT needs 7 numbers tx ty tz qw qx qy qz");
    h_.t = Eigen::Vector3d(v[0], v[1], v[2]);
    if (!h_.t.allFinite()) failLine("VIEWPOINT translation tx ty tz is not finite");
    Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
    if (!q.coeffs().allFinite()) failLine("VIEWPOINT quaternion qw qx qy qz is not finite");
    if (std::abs(q.norm() - 1) > kQuaternionTolerance)
      failLine("VIEWPOINT quaternion qw qx qy qz has norm " + shortNum(q.norm()) +
               ": must be a unit quaternion (within 1e-3)");
    q.normalize();
    h_.q = q;
  }

  // Keeps the point if all its coordinates are finite, in the world frame.
  void addPoint(double x, double y, double z) {
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) return;
    const Eigen::Vector3f world = (r_ * Eigen::Vector3d(x, y, z) + h_.t).cast<float>();
    if (world.allFinite()) cloud_.points_m.push_back(world);
  }

  void readAscii() {
    std::uint64_t done = 0;
    std::string line;
    while (nextLine(text_, pos_, line)) {
      ++line_no_;
      const std::vector<std::string> w = words(line);
      if (w.empty()) continue;
      if (done == h_.points)
        failLine("DATA ascii: more points than POINTS " + std::to_string(h_.points));
      if (w.size() != h_.point_values)
        failLine("DATA ascii: " + std::to_string(w.size()) + " values, expected " +
                 std::to_string(h_.point_values));
      double c[3];
      const std::size_t index[3] = {h_.x, h_.y, h_.z};
      for (int a = 0; a < 3; ++a) {
        const Field& f = h_.fields[index[a]];
        const std::string& token = w[f.values_before];
        if (!parseNumber(token, c[a]))
          failLine("DATA ascii: " + f.name + " \"" + token + "\" is not a number");
      }
      addPoint(c[0], c[1], c[2]);
      ++done;
    }
    if (done < h_.points)
      fail("DATA ascii: file ends after " + std::to_string(done) + " of " +
           std::to_string(h_.points) + " points");
  }

  void readBinary() {
    const std::uint64_t available = text_.size() - h_.data_start;
    if (h_.points > available / h_.point_bytes)
      fail("DATA binary: file ends after " + std::to_string(available / h_.point_bytes) + " of " +
           std::to_string(h_.points) + " points");
    cloud_.points_m.reserve(h_.points);
    const char* data = text_.data() + h_.data_start;
    const Field &fx = h_.fields[h_.x], &fy = h_.fields[h_.y], &fz = h_.fields[h_.z];
    for (std::uint64_t i = 0; i < h_.points; ++i) {
      const char* p = data + i * h_.point_bytes;
      addPoint(readCoordinate(p + fx.bytes_before, fx.size),
               readCoordinate(p + fy.bytes_before, fy.size),
               readCoordinate(p + fz.bytes_before, fz.size));
    }
  }

  // Two uint32 (compressed size, uncompressed size), then LZF data that decompresses to the
  // fields one after another: all x, then all y, ... each field's block POINTS * SIZE * COUNT
  // bytes.
  void readCompressed() {
    const std::uint64_t available = text_.size() - h_.data_start;
    if (available < 8)
      fail(
          "DATA binary_compressed: file ends before the compressed and uncompressed sizes (8 "
          "bytes)");
    std::uint32_t compressed = 0, uncompressed = 0;
    std::memcpy(&compressed, text_.data() + h_.data_start, 4);
    std::memcpy(&uncompressed, text_.data() + h_.data_start + 4, 4);
    if (uncompressed % h_.point_bytes != 0 || uncompressed / h_.point_bytes != h_.points)
      fail("DATA binary_compressed: uncompressed size " + std::to_string(uncompressed) +
           " bytes, expected POINTS " + std::to_string(h_.points) + " x " +
           std::to_string(h_.point_bytes) + " bytes per point");
    if (compressed > available - 8)
      fail("DATA binary_compressed: file ends after " + std::to_string(available - 8) + " of " +
           std::to_string(compressed) + " compressed bytes");
    // LZF's longest back-reference, 3 bytes, gives 264 bytes: at most 88 times the input.
    if (uncompressed > 88ull * compressed)
      fail("DATA binary_compressed: uncompressed size " + std::to_string(uncompressed) +
           " bytes is more than LZF can make of " + std::to_string(compressed) +
           " compressed bytes (at most 88 times as many)");
    std::string raw;
    const std::string error =
        lzfDecompress(reinterpret_cast<const unsigned char*>(text_.data() + h_.data_start + 8),
                      compressed, uncompressed, raw);
    if (!error.empty()) fail("DATA binary_compressed: corrupt LZF data: " + error);
    cloud_.points_m.reserve(h_.points);
    const Field &fx = h_.fields[h_.x], &fy = h_.fields[h_.y], &fz = h_.fields[h_.z];
    const char* bx = raw.data() + h_.points * fx.bytes_before;  // COUNT 1: element i at i * SIZE
    const char* by = raw.data() + h_.points * fy.bytes_before;
    const char* bz = raw.data() + h_.points * fz.bytes_before;
    for (std::uint64_t i = 0; i < h_.points; ++i)
      addPoint(readCoordinate(bx + i * fx.size, fx.size), readCoordinate(by + i * fy.size, fy.size),
               readCoordinate(bz + i * fz.size, fz.size));
  }

  const std::string& path_;
  const std::string& text_;
  std::size_t pos_ = 0;      // next byte of text_
  std::size_t line_no_ = 0;  // of the last line read
  Header h_;
  Eigen::Matrix3d r_ = Eigen::Matrix3d::Identity();
  PointCloudFrame cloud_;
};

}  // namespace

PointCloudFrame readPointCloudPcd(const std::string& path) {
  const std::string text = readFile(path);
  return PcdReader(path, text).read();
}

void writePointCloudPcd(const std::string& path, const PointCloudFrame& cloud) {
  if (!cloud.origin_m.allFinite()) throw InputError(path + ": the cloud's origin is not finite");
  if (!std::isfinite(cloud.max_range_m) || !(cloud.max_range_m > 0))
    throw InputError(path + ": the cloud's max_range_m is " + num(cloud.max_range_m) +
                     ": must be a finite number > 0");
  const std::size_t n = cloud.points_m.size();
  std::ostringstream header;
  header
      << "# .PCD v0.7 - Point Cloud Data file format\n"
      << "# vantage point cloud: points relative to VIEWPOINT, world frame local ENU metres, z up\n"
      << "# max_range_m " << num(cloud.max_range_m) << "\n"
      << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
      << "WIDTH " << n << "\nHEIGHT 1\n"
      << "VIEWPOINT " << num(cloud.origin_m.x()) << " " << num(cloud.origin_m.y()) << " "
      << num(cloud.origin_m.z()) << " 1 0 0 0\n"
      << "POINTS " << n << "\nDATA binary\n";
  std::string out = header.str();
  const std::size_t head = out.size();
  out.resize(head + 12 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f p = (cloud.points_m[i].cast<double>() - cloud.origin_m).cast<float>();
    std::memcpy(out.data() + head + 12 * i, p.data(), 12);  // little-endian hosts
  }
  writeFileAtomic(path, out);
}

}  // namespace vantage::io
