#pragma once
// Reading the members of a ZIP archive held in memory (KMZ files), through libzip.

#include <string>
#include <vector>

namespace vantage::io {

// The names of the archive's members, in central-directory order. InputError naming `origin`
// when the bytes are not a ZIP archive.
std::vector<std::string> zipMemberNames(const std::string& zip, const std::string& origin);

// The uncompressed bytes of member `name` (stored or deflated; CRC-32 checked). InputError naming
// `origin` and the member when it is missing, truncated, encrypted, of another compression
// method, or damaged.
std::string zipMember(const std::string& zip, const std::string& name, const std::string& origin);

}  // namespace vantage::io
