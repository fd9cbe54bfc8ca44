#include "io/output_folder.h"

#include <fcntl.h>
#include <stdio.h>  // renameat2 (glibc >= 2.28)
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <system_error>

#include "core/error.h"
#include "io/atomic_file.h"

namespace vantage::io {

namespace {

namespace fs = std::filesystem;

bool two_renames = false;  // testing::forceTwoRenames

// Removes `<name>.tmp.<pid>` and restores `<name>.old.<pid>` (an exchange by two renames cut
// between them) left by writers no longer alive.
void cleanStale(const fs::path& dir) {
  const fs::path parent = dir.parent_path().empty() ? fs::path(".") : dir.parent_path();
  const std::string name = dir.filename().string();
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    const std::string n = e.path().filename().string();
    for (const std::string tag : {".tmp.", ".old."}) {
      if (n.rfind(name + tag, 0) != 0 || temporaryWriterAlive(n.substr(name.size() + tag.size()))) continue;
      if (tag == ".old." && !fs::exists(dir, ec))
        fs::rename(e.path(), dir, ec);
      else
        fs::remove_all(e.path(), ec);
    }
  }
}

constexpr const char* kManifest = ".vantage_outputs";

// The files under `root`, as paths relative to it.
std::set<std::string> filesUnder(const fs::path& root) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (!e.is_directory()) out.insert(fs::relative(e.path(), root).string());
  return out;
}

std::set<std::string> readManifest(const fs::path& dir) {
  std::set<std::string> out;
  std::ifstream in(dir / kManifest);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.insert(line);
  return out;
}

// Hard links (copies where links fail) every file under `from` that is neither in `to` nor one
// of the old set's outputs (`outputs`): the files that are not Vantage's.
void carryOver(const fs::path& from, const fs::path& to, const std::set<std::string>& outputs,
               const fs::path& rel = {}) {
  for (const auto& e : fs::directory_iterator(from)) {
    const fs::path name = rel / e.path().filename();
    const fs::path target = to / name;
    std::error_code ec;
    if (e.is_directory() && !e.is_symlink()) {
      fs::create_directories(target);
      carryOver(e.path(), to, outputs, name);
      continue;
    }
    if (name == kManifest || outputs.count(name.string()) ||
        fs::symlink_status(target, ec).type() != fs::file_type::not_found)
      continue;
    if (e.is_symlink()) {
      fs::copy_symlink(e.path(), target);
    } else {
      fs::create_hard_link(e.path(), target, ec);
      if (ec) fs::copy_file(e.path(), target);
    }
  }
}

}  // namespace

OutputFolder::OutputFolder(std::string dir) : dir_(std::move(dir)) {
  while (dir_.size() > 1 && dir_.back() == '/') dir_.pop_back();
  std::error_code ec;
  if (fs::exists(dir_, ec) && !fs::is_directory(dir_, ec))
    throw InputError(dir_ + ": exists and is not a folder (an output folder is needed)");
  const fs::path parent = fs::path(dir_).parent_path();
  if (!parent.empty()) makeDirectories(parent.string());
  cleanStale(dir_);
  tmp_ = dir_ + ".tmp." + std::to_string(::getpid());
  fs::remove_all(tmp_, ec);
  makeDirectories(tmp_);
}

OutputFolder::~OutputFolder() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(tmp_, ec);
}

void OutputFolder::commit() {
  std::error_code ec;
  const bool exists = fs::exists(dir_, ec);
  try {
    const std::set<std::string> written = filesUnder(tmp_);
    if (exists) carryOver(dir_, tmp_, readManifest(dir_));
    std::string manifest;
    for (const std::string& f : written) manifest += f + "\n";
    writeFileAtomic(tmp_ + "/" + kManifest, manifest);
  } catch (const fs::filesystem_error& e) {
    throw InputError(dir_ + ": cannot carry the old folder's other files over: " + e.what());
  }
  if (!exists) {
    renameFile(tmp_, dir_);
  } else if (two_renames || ::renameat2(AT_FDCWD, tmp_.c_str(), AT_FDCWD, dir_.c_str(), RENAME_EXCHANGE) != 0) {
    if (!two_renames && errno != EINVAL && errno != ENOSYS && errno != ENOTSUP)
      throw InputError(dir_ + ": cannot replace the folder with the new outputs (" + tmp_ + "): " +
                       std::strerror(errno));
    // No exchange on this file system: two renames; a kill between them leaves <dir>.old.<pid>,
    // which the next writer puts back.
    const std::string old = dir_ + ".old." + std::to_string(::getpid());
    renameFile(dir_, old);
    renameFile(tmp_, dir_);
    fs::rename(old, tmp_, ec);
  }
  committed_ = true;
  syncFolderOf(dir_);
  fs::remove_all(tmp_, ec);  // the old set, after an exchange
}

namespace testing {
void forceTwoRenames(bool on) { two_renames = on; }
}  // namespace testing

}  // namespace vantage::io
