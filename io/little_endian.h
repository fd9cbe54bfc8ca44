#pragma once
// Internal to io/: little-endian integers at a byte offset of a buffer (ZIP and GLB headers),
// read byte by byte, so on any host. The caller checks that the bytes are there.

#include <cstddef>
#include <cstdint>
#include <string>

namespace vantage::io::detail {

inline std::uint32_t readLe16(const std::string& b, std::size_t at) {
  return static_cast<std::uint32_t>(static_cast<unsigned char>(b[at])) |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 1])) << 8;
}
inline std::uint32_t readLe32(const std::string& b, std::size_t at) {
  return readLe16(b, at) | readLe16(b, at + 2) << 16;
}

}  // namespace vantage::io::detail
