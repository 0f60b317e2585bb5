#include "io/file_io.hpp"

#include <sys/mman.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cerrno>
#include <cstring>

#include "io/mapped_file.hpp"
#include "io/unique_fd.hpp"

namespace talkface::platform {
namespace {

core::Error os_error(const std::string& path, const char* what) {
  return core::Error{path + ": " + what + ": " + std::strerror(errno)};
}

// A file opened for reading, with its size as fstat gives it (0 for /proc files that grow).
struct OpenFile {
  UniqueFd fd;
  std::size_t size = 0;
};

// Opens `path` for reading whole: the one set of checks and messages that read_file and
// MappedFile::open share.
core::Result<OpenFile> open_for_reading(const std::string& path) {
  OpenFile f{UniqueFd(::open(path.c_str(), O_RDONLY | O_CLOEXEC))};
  if (!f.fd) return os_error(path, "cannot open");
  struct stat st {};
  if (::fstat(f.fd.get(), &st) != 0) return os_error(path, "cannot stat");
  if (S_ISDIR(st.st_mode)) return core::Error{path + ": is a directory, not a file"};
  f.size = st.st_size > 0 ? std::size_t(st.st_size) : 0;
  return f;
}

template <class Buffer>
core::Result<Buffer> read_all(const std::string& path) {
  auto opened = open_for_reading(path);
  if (!opened) return opened.error();
  const int fd = opened.value().fd.get();
  Buffer buf;
  buf.resize(opened.value().size);
  std::size_t got = 0;
  for (;;) {
    if (got == buf.size()) buf.resize(buf.size() + 65536);  // files that grow, or /proc files
    const ssize_t n = ::read(fd, buf.data() + got, buf.size() - got);
    if (n < 0) {
      if (errno == EINTR) continue;
      return os_error(path, "read failed");
    }
    if (n == 0) break;
    got += std::size_t(n);
  }
  buf.resize(got);
  return buf;
}

}  // namespace

core::Result<std::vector<std::uint8_t>> read_file(const std::string& path) {
  return read_all<std::vector<std::uint8_t>>(path);
}

core::Result<std::string> read_text_file(const std::string& path) {
  return read_all<std::string>(path);
}

core::Result<MappedFile> MappedFile::open(const std::string& path) {
  auto opened = open_for_reading(path);
  if (!opened) return opened.error();
  MappedFile m;
  if (opened.value().size == 0) return m;
  // The descriptor closes when `opened` goes: the mapping keeps the file alive.
  void* p =
      ::mmap(nullptr, opened.value().size, PROT_READ, MAP_PRIVATE, opened.value().fd.get(), 0);
  if (p == MAP_FAILED) return os_error(path, "cannot map");
  m.data_ = static_cast<const std::uint8_t*>(p);
  m.size_ = opened.value().size;
  return m;
}

core::Status write_file_atomic(const std::string& path, std::string_view bytes) {
  const std::string tmp = path + ".tmp";
  {
    UniqueFd f(::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
    if (!f) return os_error(tmp, "cannot create");
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::write(f.get(), bytes.data() + done, bytes.size() - done);
      if (n < 0) {
        if (errno == EINTR) continue;
        const auto err = os_error(tmp, "write failed");
        ::unlink(tmp.c_str());
        return err;
      }
      done += std::size_t(n);
    }
    if (::fsync(f.get()) != 0) {
      const auto err = os_error(tmp, "fsync failed");
      ::unlink(tmp.c_str());
      return err;
    }
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const auto err = os_error(path, "cannot rename into place");
    ::unlink(tmp.c_str());
    return err;
  }
  return {};
}

}  // namespace talkface::platform
