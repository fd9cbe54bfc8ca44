#include "io/zip_reader.h"

#include <zlib.h>

#include <cstdint>
#include <cstring>

#include "core/error.h"
#include "io/little_endian.h"
#include "io/zip_writer.h"

namespace vantage::io {
namespace {

using detail::readLe16;
using detail::readLe32;

struct Member {
  std::string name;
  std::uint32_t flags = 0, method = 0, crc = 0, compressed = 0, size = 0, local_offset = 0;
};

// The central directory, found through its end record (the last 22 bytes, or before a comment).
std::vector<Member> centralDirectory(const std::string& zip, const std::string& origin) {
  const InputError not_zip(origin + ": not a ZIP archive, or a truncated one (no end of central directory record)");
  if (zip.size() < 22) throw not_zip;
  std::size_t end = std::string::npos;
  const std::size_t lowest = zip.size() > 22 + 65535 ? zip.size() - 22 - 65535 : 0;
  for (std::size_t at = zip.size() - 22 + 1; at-- > lowest;)
    if (readLe32(zip, at) == 0x06054b50u) {
      end = at;
      break;
    }
  if (end == std::string::npos) throw not_zip;
  const std::uint32_t count = readLe16(zip, end + 10), dir_size = readLe32(zip, end + 12), dir_at = readLe32(zip, end + 16);
  if (static_cast<std::uint64_t>(dir_at) + dir_size > end)
    throw InputError(origin + ": truncated ZIP archive: the central directory lies beyond the file");
  std::vector<Member> out;
  std::size_t at = dir_at;
  for (std::uint32_t k = 0; k < count; ++k) {
    if (at + 46 > end || readLe32(zip, at) != 0x02014b50u)
      throw InputError(origin + ": damaged ZIP archive: central directory entry " + std::to_string(k));
    Member m;
    m.flags = readLe16(zip, at + 8);
    m.method = readLe16(zip, at + 10);
    m.crc = readLe32(zip, at + 16);
    m.compressed = readLe32(zip, at + 20);
    m.size = readLe32(zip, at + 24);
    const std::uint32_t name_len = readLe16(zip, at + 28), extra_len = readLe16(zip, at + 30), comment_len = readLe16(zip, at + 32);
    m.local_offset = readLe32(zip, at + 42);
    if (at + 46 + name_len > end)
      throw InputError(origin + ": damaged ZIP archive: central directory entry " + std::to_string(k));
    m.name = zip.substr(at + 46, name_len);
    out.push_back(m);
    at += 46 + name_len + extra_len + comment_len;
  }
  return out;
}

}  // namespace

std::vector<std::string> zipMemberNames(const std::string& zip, const std::string& origin) {
  std::vector<std::string> names;
  for (const Member& m : centralDirectory(zip, origin)) names.push_back(m.name);
  return names;
}

std::string zipMember(const std::string& zip, const std::string& name, const std::string& origin) {
  for (const Member& m : centralDirectory(zip, origin)) {
    if (m.name != name) continue;
    const std::string where = origin + ": member " + name;
    if (m.flags & 1u) throw InputError(where + " is encrypted");
    if (m.method != 0 && m.method != 8)
      throw InputError(where + " uses compression method " + std::to_string(m.method) +
                       " (only stored and deflated members can be read)");
    const std::size_t at = m.local_offset;
    if (at + 30 > zip.size() || readLe32(zip, at) != 0x04034b50u)
      throw InputError(where + ": damaged ZIP archive (no local header at offset " + std::to_string(at) + ")");
    const std::size_t data = at + 30 + readLe16(zip, at + 26) + readLe16(zip, at + 28);
    if (data + m.compressed > zip.size()) throw InputError(where + " is truncated");
    // Deflate expands at most 1032 times (RFC 1951: a 258-byte match in about 2 bits).
    if (m.method == 8 && m.size > 1032ull * m.compressed)
      throw InputError(where + " declares " + std::to_string(m.size) + " bytes uncompressed from " +
                       std::to_string(m.compressed) +
                       " compressed: more than deflate can expand (at most 1032 times)");
    std::string out(m.size, '\0');
    if (m.method == 0) {
      if (m.compressed != m.size) throw InputError(where + ": damaged ZIP archive (stored sizes differ)");
      std::memcpy(out.data(), zip.data() + data, m.size);
    } else {
      z_stream z{};
      if (inflateInit2(&z, -MAX_WBITS) != Z_OK) throw InputError(where + ": cannot start inflating");
      z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(zip.data() + data));
      z.avail_in = m.compressed;
      z.next_out = reinterpret_cast<Bytef*>(out.data());
      z.avail_out = m.size;
      const int rc = inflate(&z, Z_FINISH);
      const uLong produced = z.total_out;
      const std::string why = z.msg ? z.msg : "wrong size";
      inflateEnd(&z);
      if (rc != Z_STREAM_END || produced != m.size)
        throw InputError(where + ": damaged deflate data (" + why + ")");
    }
    if (crc32(out) != m.crc) throw InputError(where + ": CRC-32 mismatch (damaged archive)");
    return out;
  }
  throw InputError(origin + ": the archive has no member " + name);
}

}  // namespace vantage::io
