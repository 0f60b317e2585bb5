/// \file output_check.cpp
/// Output probes: stat, then an O_EXCL file (or a mkdtemp folder) made and removed at once.

#include "io/output_check.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

namespace talkface::platform {

namespace {

std::string os_error(int error) { return std::strerror(error); }

// The folder a relative or absolute path's last component lives in ("." for "x.y4m").
std::string folder_of(const std::string& path) {
  const std::string parent = std::filesystem::path(path).parent_path().string();
  return parent.empty() ? "." : parent;
}

// Makes and removes a file with a fresh name in `dir`: proves that a file can be made there
// (permissions, a read-only mount, a file system such as /proc that refuses new files).
int probe_new_file(const std::string& dir) {
  std::string name = dir + "/.talkface-probe-XXXXXX";
  const int fd = ::mkstemp(name.data());
  if (fd < 0) return errno;
  ::close(fd);
  ::unlink(name.c_str());
  return 0;
}

// The same for a folder, as create_directories will make one.
int probe_new_folder(const std::string& dir) {
  std::string name = dir + "/.talkface-probe-XXXXXX";
  if (::mkdtemp(name.data()) == nullptr) return errno;
  ::rmdir(name.c_str());
  return 0;
}

// "PATH: cannot create in DIR: REASON" for a folder that exists; for one that does not (or is
// no folder) what is wrong with it. Empty when `probe` succeeds there.
std::string check_parent(const std::string& path, const std::string& dir,
                         int (*probe)(const std::string&)) {
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0) {
    if (errno == ENOENT) return path + ": cannot create: folder " + dir + " does not exist";
    return path + ": cannot create: " + dir + ": " + os_error(errno);
  }
  if (!S_ISDIR(st.st_mode)) return path + ": cannot create: " + dir + " is not a folder";
  if (const int e = probe(dir); e != 0)
    return path + ": cannot create in " + dir + ": " + os_error(e);
  return "";
}

}  // namespace

core::Status check_output_file(const std::string& path) {
  if (path.empty()) return core::Error{"an output file's path is empty"};
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    if (errno != ENOENT) return core::Error{path + ": cannot create: " + os_error(errno)};
    if (auto why = check_parent(path, folder_of(path), probe_new_file); !why.empty())
      return core::Error{why};
    return {};
  }
  if (S_ISDIR(st.st_mode)) return core::Error{path + ": cannot write: it is a folder"};
  if (!S_ISREG(st.st_mode)) {
    // A FIFO, a terminal, /dev/null, /dev/stdout: opening a FIFO would wait for its reader.
    if (::access(path.c_str(), W_OK) != 0)
      return core::Error{path + ": cannot write: " + os_error(errno)};
    return {};
  }
  // Opened for writing but not truncated: the file stays as it is until the command writes it.
  const int fd = ::open(path.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return core::Error{path + ": cannot write: " + os_error(errno)};
  ::close(fd);
  return {};
}

core::Status check_output_folder(const std::string& path) {
  if (path.empty()) return core::Error{"an output folder's path is empty"};
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (!S_ISDIR(st.st_mode)) return core::Error{path + ": cannot write into: it is not a folder"};
    if (const int e = probe_new_file(path); e != 0)
      return core::Error{path + ": cannot write into: " + os_error(e)};
    return {};
  }
  if (errno != ENOENT) return core::Error{path + ": cannot create: " + os_error(errno)};
  // Up to the nearest folder that exists: create_directories makes the rest from there.
  std::filesystem::path up = std::filesystem::path(path).lexically_normal();
  if (!up.has_filename()) up = up.parent_path();  // "a/b/" names "a/b"
  for (;;) {
    up = up.parent_path();
    const std::string dir = up.empty() ? "." : up.string();
    if (::stat(dir.c_str(), &st) == 0 || errno != ENOENT || up.empty() || up == up.root_path()) {
      if (auto why = check_parent(path, dir, probe_new_folder); !why.empty())
        return core::Error{why};
      return {};
    }
  }
}

}  // namespace talkface::platform
