#include "io/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

#include "core/error.h"

namespace vantage::io {

void writeFileDurable(const std::string& path, const std::string& content, const std::string& shown_name) {
  const std::string& name = shown_name.empty() ? path : shown_name;
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError(name + ": cannot write: " + std::strerror(errno));
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string why = std::strerror(errno);
      ::close(fd);
      ::unlink(path.c_str());
      throw InputError(name + ": cannot write: " + why);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    ::unlink(path.c_str());
    throw InputError(name + ": cannot write: " + why);
  }
  if (::close(fd) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(path.c_str());
    throw InputError(name + ": cannot write: " + why);
  }
}

void renameFile(const std::string& from, const std::string& to) {
  if (::rename(from.c_str(), to.c_str()) != 0)
    throw InputError(to + ": cannot rename " + from + " to it: " + std::strerror(errno));
}

std::string folderOf(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

void syncFolderOf(const std::string& path) {
  const int dfd = ::open(folderOf(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) return;
  ::fsync(dfd);
  ::close(dfd);
}

void writeFileAtomic(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  writeFileDurable(tmp, content, path);
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw InputError(path + ": cannot write: " + why);
  }
  syncFolderOf(path);
}

void writeFilesAtomic(const std::vector<std::pair<std::string, std::string>>& files) {
  std::vector<std::string> temporaries;
  try {
    for (const auto& [path, content] : files) {
      temporaries.push_back(path + ".tmp." + std::to_string(::getpid()));
      writeFileDurable(temporaries.back(), content, path);
    }
  } catch (...) {
    for (const std::string& t : temporaries) ::unlink(t.c_str());
    throw;
  }
  for (std::size_t k = 0; k < files.size(); ++k) {
    if (::rename(temporaries[k].c_str(), files[k].first.c_str()) != 0) {
      const std::string why = std::strerror(errno);
      for (std::size_t j = k; j < files.size(); ++j) ::unlink(temporaries[j].c_str());
      throw InputError(files[k].first + ": cannot write: " + why);
    }
  }
  if (!files.empty()) syncFolderOf(files.front().first);
}

bool temporaryWriterAlive(const std::string& pid_text) {
  if (pid_text.empty() || pid_text.size() > 9 || pid_text.find_first_not_of("0123456789") != std::string::npos)
    return true;
  const pid_t pid = static_cast<pid_t>(std::stol(pid_text));
  return pid != ::getpid() && (::kill(pid, 0) == 0 || errno == EPERM);
}

std::string readFile(const std::string& path) {
  if (path == "-") {
    std::ostringstream out;
    out << std::cin.rdbuf();
    return out.str();
  }
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path + ": no such file");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory, not a file");
  // A device (/dev/zero, /dev/urandom) could be read forever: files and pipes only.
  if (std::filesystem::is_character_file(path, ec) || std::filesystem::is_block_file(path, ec) ||
      std::filesystem::is_socket(path, ec))
    throw InputError(path + ": is a device or a socket, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read: " + std::strerror(errno));
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(path + ": read error");
  return data;
}

void makeDirectories(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir + ": cannot create directory: " + ec.message());
}

bool hasSuffix(const std::string& path, const std::string& lower_suffix) {
  if (path.size() < lower_suffix.size()) return false;
  const std::size_t offset = path.size() - lower_suffix.size();
  for (std::size_t i = 0; i < lower_suffix.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(path[offset + i])) != lower_suffix[i]) return false;
  return true;
}

}  // namespace vantage::io
