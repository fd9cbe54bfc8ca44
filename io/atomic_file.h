#pragma once
// Writing outputs without ever leaving a half-written file under the final name.

#include <string>
#include <utility>
#include <vector>

namespace vantage::io {

// Writes `content` to `path` through `path.tmp.<pid>`: write, fsync, rename, fsync of the
// folder. The file under `path` is the old one or the new one whatever the moment of a kill or a
// write error; InputError on failure (the temporary removed).
void writeFileAtomic(const std::string& path, const std::string& content);
// Several files as one set (the parts of a Litchi mission): every file is written to its
// temporary and fsynced before the first rename, so a write error (a full disk) leaves the old
// files and no temporary; then the renames, back to back, and one fsync of the folder.
void writeFilesAtomic(const std::vector<std::pair<std::string, std::string>>& files);
// Writes `content` to `path` (created or truncated) and fsyncs it; InputError on failure, the
// file removed. The first step of an atomic write (then renameFile, syncFolderOf). Messages name
// `shown_name` when given (the final name of a temporary file).
void writeFileDurable(const std::string& path, const std::string& content,
                      const std::string& shown_name = "");
// rename(2) with an InputError naming both paths on failure.
void renameFile(const std::string& from, const std::string& to);
// fsyncs the folder holding `path` so that a rename in it survives a power cut (errors ignored:
// some file systems do not sync folders).
void syncFolderOf(const std::string& path);
// The folder part of `path` ("." when it has none).
std::string folderOf(const std::string& path);

// For the `.tmp.<pid>` suffix of a temporary: true when `pid_text` is not a pid (not ours to
// touch) or names a live process other than this one; false when its writer is dead (or is this
// process, which writes no temporary outside a write call), so the temporary is stale.
bool temporaryWriterAlive(const std::string& pid_text);
// Reads a whole file (InputError naming it when missing or unreadable). "-" reads stdin.
std::string readFile(const std::string& path);
// Creates `dir` and its parents (InputError on failure).
void makeDirectories(const std::string& dir);

// True when `path` ends with `lower_suffix` (given in lower case), ignoring case: ".PLY" = ".ply".
bool hasSuffix(const std::string& path, const std::string& lower_suffix);

}  // namespace vantage::io
