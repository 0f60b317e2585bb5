#include "io/file_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cerrno>
#include <cstring>

namespace talkface::platform {
namespace {

core::Error os_error(const std::string& path, const char* what) {
  return core::Error{path + ": " + what + ": " + std::strerror(errno)};
}

// Closes an fd on every path out.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

template <class Buffer>
core::Result<Buffer> read_all(const std::string& path) {
  Fd f{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (f.fd < 0) return os_error(path, "cannot open");
  struct stat st {};
  if (::fstat(f.fd, &st) != 0) return os_error(path, "cannot stat");
  if (S_ISDIR(st.st_mode)) return core::Error{path + ": is a directory, not a file"};
  Buffer buf;
  buf.resize(st.st_size > 0 ? std::size_t(st.st_size) : 0);
  std::size_t got = 0;
  for (;;) {
    if (got == buf.size()) buf.resize(buf.size() + 65536);  // files that grow, or /proc files
    const ssize_t n = ::read(f.fd, buf.data() + got, buf.size() - got);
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

core::Status write_file_atomic(const std::string& path, std::string_view bytes) {
  const std::string tmp = path + ".tmp";
  {
    Fd f{::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644)};
    if (f.fd < 0) return os_error(tmp, "cannot create");
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::write(f.fd, bytes.data() + done, bytes.size() - done);
      if (n < 0) {
        if (errno == EINTR) continue;
        const auto err = os_error(tmp, "write failed");
        ::unlink(tmp.c_str());
        return err;
      }
      done += std::size_t(n);
    }
    if (::fsync(f.fd) != 0) {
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
