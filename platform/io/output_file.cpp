#include "io/output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "io/file_io.hpp"
#include "io/unique_fd.hpp"

namespace talkface::platform {

core::Status write_output_file(const std::string& path, std::string_view bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || S_ISREG(st.st_mode)) return write_file_atomic(path, bytes);
  UniqueFd f(::open(path.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY));
  if (!f) return core::Error{path + ": cannot write: " + std::strerror(errno)};
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(f.get(), bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return core::Error{path + ": write failed: " + std::strerror(errno)};
    }
    done += std::size_t(n);
  }
  return {};
}

}  // namespace talkface::platform
