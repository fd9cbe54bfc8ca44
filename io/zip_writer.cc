#include "io/zip_writer.h"

#include <zip.h>
#include <zlib.h>

#include <cstdio>

#include "core/error.h"

namespace vantage::io {
namespace {

constexpr zip_uint16_t kDosTime = 0;                         // 00:00:00
constexpr zip_uint16_t kDosDate = (0u << 9) | (1u << 5) | 1u;  // 1980-01-01

std::string libzipText(zip_error_t* error) { return zip_error_strerror(error); }

// A buffer source the archive writes into; the caller keeps it past zip_close.
class Buffer {
 public:
  Buffer() {
    zip_error_t error;
    zip_error_init(&error);
    source_ = zip_source_buffer_create(nullptr, 0, 0, &error);
    if (source_ == nullptr) {
      const std::string why = libzipText(&error);
      zip_error_fini(&error);
      throw InputError("zip archive: cannot make a memory buffer (" + why + ")");
    }
    zip_error_fini(&error);
    zip_source_keep(source_);  // zip_close releases it once; this reference keeps it
  }
  ~Buffer() { zip_source_free(source_); }
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;
  zip_source_t* get() const { return source_; }

  // The bytes written.
  std::string bytes() const {
    std::string out;
    if (zip_source_open(source_) != 0) fail("open");
    if (zip_source_seek(source_, 0, SEEK_END) != 0) fail("seek");
    const zip_int64_t size = zip_source_tell(source_);
    if (size < 0 || zip_source_seek(source_, 0, SEEK_SET) != 0) fail("seek");
    out.resize(static_cast<std::size_t>(size));
    const zip_int64_t n = size == 0 ? 0 : zip_source_read(source_, out.data(), out.size());
    zip_source_close(source_);
    if (n != size) fail("read");
    return out;
  }

 private:
  [[noreturn]] void fail(const char* what) const {
    throw InputError(std::string("zip archive: cannot ") + what + " the written buffer (" +
                     zip_error_strerror(zip_source_error(source_)) + ")");
  }
  zip_source_t* source_ = nullptr;
};

}  // namespace

std::uint32_t crc32(const std::string& data) {
  const uLong seed = ::crc32_z(0L, Z_NULL, 0);
  return static_cast<std::uint32_t>(
      ::crc32_z(seed, reinterpret_cast<const Bytef*>(data.data()), data.size()));
}

std::string zipStored(const std::vector<std::pair<std::string, std::string>>& entries) {
  // An archive without members is its end of central directory record alone (libzip writes
  // nothing for it).
  if (entries.empty()) return std::string("PK\x05\x06", 4) + std::string(18, '\0');
  Buffer buffer;
  zip_error_t error;
  zip_error_init(&error);
  zip_t* archive = zip_open_from_source(buffer.get(), ZIP_TRUNCATE, &error);
  if (archive == nullptr) {
    const std::string why = libzipText(&error);
    zip_error_fini(&error);
    throw InputError("zip archive: cannot start one (" + why + ")");
  }
  zip_error_fini(&error);
  auto fail = [&](const std::string& what) {
    const std::string why = zip_strerror(archive);
    zip_discard(archive);
    throw InputError(what + " (" + why + ")");
  };
  for (const auto& [name, content] : entries) {
    zip_source_t* member = zip_source_buffer(archive, content.data(), content.size(), 0);
    if (member == nullptr) fail("zip entry " + name + ": cannot add it");
    const zip_int64_t index = zip_file_add(archive, name.c_str(), member, ZIP_FL_ENC_UTF_8);
    if (index < 0) {
      zip_source_free(member);
      fail("zip entry " + name + ": cannot add it (a name given twice?)");
    }
    const auto i = static_cast<zip_uint64_t>(index);
    if (zip_set_file_compression(archive, i, ZIP_CM_STORE, 0) != 0 ||
        zip_file_set_dostime(archive, i, kDosTime, kDosDate, 0) != 0)
      fail("zip entry " + name + ": cannot set its method or time");
  }
  if (zip_close(archive) != 0) fail("zip archive: cannot write it");
  return buffer.bytes();
}

}  // namespace vantage::io
