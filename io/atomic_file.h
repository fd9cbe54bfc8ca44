#pragma once
// Writing outputs without ever leaving a half-written file under the final name.

#include <string>

namespace vantage::io {

// Writes `content` to `path` through `path.tmp.<pid>`, fsync, rename. InputError on failure.
void writeFileAtomic(const std::string& path, const std::string& content);
// Reads a whole file (InputError naming it when missing or unreadable). "-" reads stdin.
std::string readFile(const std::string& path);
// Creates `dir` and its parents (InputError on failure).
void makeDirectories(const std::string& dir);

// True when `path` ends with `lower_suffix` (given in lower case), ignoring case: ".PLY" = ".ply".
bool hasSuffix(const std::string& path, const std::string& lower_suffix);

}  // namespace vantage::io
