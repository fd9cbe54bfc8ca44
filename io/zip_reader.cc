#include "io/zip_reader.h"

#include <zip.h>

#include <cstdint>

#include "core/error.h"

namespace vantage::io {
namespace {

// libzip's text for an error code.
std::string libzipText(int code) {
  zip_error_t error;
  zip_error_init_with_code(&error, code);
  const std::string text = zip_error_strerror(&error);
  zip_error_fini(&error);
  return text;
}

// An archive opened read-only over bytes the caller keeps alive.
class Archive {
 public:
  Archive(const std::string& zip, const std::string& origin) {
    const InputError not_zip(origin + ": not a ZIP archive, or a truncated one (no end of central directory record)");
    if (zip.size() < 22) throw not_zip;  // shorter than an end of central directory record
    zip_error_t error;
    zip_error_init(&error);
    zip_source_t* source = zip_source_buffer_create(zip.data(), zip.size(), 0, &error);
    if (source != nullptr) archive_ = zip_open_from_source(source, ZIP_RDONLY, &error);
    const int code = zip_error_code_zip(&error);
    zip_error_fini(&error);
    if (archive_ != nullptr) return;
    if (source != nullptr) zip_source_free(source);
    if (code == ZIP_ER_NOZIP) throw not_zip;
    if (code == ZIP_ER_INCONS) throw InputError(origin + ": damaged ZIP archive (" + libzipText(code) + ")");
    throw InputError(origin + ": cannot read the ZIP archive (" + libzipText(code) + ")");
  }
  ~Archive() { zip_discard(archive_); }  // frees the source too
  Archive(const Archive&) = delete;
  Archive& operator=(const Archive&) = delete;

  zip_t* get() const { return archive_; }

 private:
  zip_t* archive_ = nullptr;
};

class MemberFile {
 public:
  explicit MemberFile(zip_file_t* f) : file_(f) {}
  ~MemberFile() {
    if (file_ != nullptr) zip_fclose(file_);
  }
  MemberFile(const MemberFile&) = delete;
  MemberFile& operator=(const MemberFile&) = delete;
  zip_file_t* get() const { return file_; }

 private:
  zip_file_t* file_;
};

// The message for libzip's error `code` while reading member `where`.
InputError memberError(const std::string& where, int code) {
  switch (code) {
    case ZIP_ER_CRC: return InputError(where + ": CRC-32 mismatch (damaged archive)");
    case ZIP_ER_NOPASSWD:
    case ZIP_ER_WRONGPASSWD:
    case ZIP_ER_ENCRNOTSUPP: return InputError(where + " is encrypted");
    case ZIP_ER_EOF: return InputError(where + " is truncated");
    case ZIP_ER_ZLIB:
    case ZIP_ER_COMPRESSED_DATA: return InputError(where + ": damaged deflate data (" + libzipText(code) + ")");
    default: return InputError(where + ": damaged ZIP archive (" + libzipText(code) + ")");
  }
}

}  // namespace

std::vector<std::string> zipMemberNames(const std::string& zip, const std::string& origin) {
  const Archive archive(zip, origin);
  std::vector<std::string> names;
  const zip_int64_t n = zip_get_num_entries(archive.get(), 0);
  for (zip_int64_t k = 0; k < n; ++k) {
    const char* name = zip_get_name(archive.get(), static_cast<zip_uint64_t>(k), 0);
    if (name == nullptr)
      throw InputError(origin + ": damaged ZIP archive: central directory entry " + std::to_string(k));
    names.emplace_back(name);
  }
  return names;
}

std::string zipMember(const std::string& zip, const std::string& name, const std::string& origin) {
  const Archive archive(zip, origin);
  const zip_int64_t index = zip_name_locate(archive.get(), name.c_str(), 0);
  if (index < 0) throw InputError(origin + ": the archive has no member " + name);
  const std::string where = origin + ": member " + name;
  zip_stat_t st;
  zip_stat_init(&st);
  if (zip_stat_index(archive.get(), static_cast<zip_uint64_t>(index), 0, &st) != 0)
    throw memberError(where, zip_error_code_zip(zip_get_error(archive.get())));
  if ((st.valid & ZIP_STAT_ENCRYPTION_METHOD) && st.encryption_method != ZIP_EM_NONE)
    throw InputError(where + " is encrypted");
  if (st.comp_method != ZIP_CM_STORE && st.comp_method != ZIP_CM_DEFLATE)
    throw InputError(where + " uses compression method " + std::to_string(st.comp_method) +
                     " (only stored and deflated members can be read)");
  // Deflate expands at most 1032 times (RFC 1951: a 258-byte match in about 2 bits).
  if (st.comp_method == ZIP_CM_DEFLATE && st.size > 1032ull * st.comp_size)
    throw InputError(where + " declares " + std::to_string(st.size) + " bytes uncompressed from " +
                     std::to_string(st.comp_size) +
                     " compressed: more than deflate can expand (at most 1032 times)");
  if (st.comp_method == ZIP_CM_STORE && st.size != st.comp_size)
    throw InputError(where + ": damaged ZIP archive (stored sizes differ)");
  if (st.comp_size > zip.size()) throw InputError(where + " is truncated");
  const MemberFile file(zip_fopen_index(archive.get(), static_cast<zip_uint64_t>(index), 0));
  if (file.get() == nullptr) throw memberError(where, zip_error_code_zip(zip_get_error(archive.get())));
  // Read to the end, one byte past the declared size: libzip checks the CRC-32 there.
  std::string out(static_cast<std::size_t>(st.size) + 1, '\0');
  std::size_t got = 0;
  for (;;) {
    const zip_int64_t n = zip_fread(file.get(), out.data() + got, out.size() - got);
    if (n < 0) throw memberError(where, zip_error_code_zip(zip_file_get_error(file.get())));
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
    if (got == out.size()) break;
  }
  if (got != st.size)
    throw InputError(where + ": damaged ZIP archive (" + std::to_string(got) + " bytes instead of the " +
                     std::to_string(st.size) + " its directory declares)");
  out.resize(got);
  return out;
}

}  // namespace vantage::io
