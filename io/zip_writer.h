#pragma once
// Writing a ZIP archive to memory (stored members, reproducible bytes) through libzip, enough for
// KMZ files.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace vantage::io {

// CRC-32 (IEEE 802.3, the ZIP/PNG polynomial 0xEDB88320, reflected), by zlib.
std::uint32_t crc32(const std::string& data);

// The bytes of a ZIP archive holding `entries` (name, content) in order, stored (method 0),
// timestamp 1980-01-01 00:00 so the archive is reproducible. InputError naming the entry for a
// name given twice or an archive libzip cannot write (ZIP64 sizes are written as libzip needs).
std::string zipStored(const std::vector<std::pair<std::string, std::string>>& entries);

}  // namespace vantage::io
