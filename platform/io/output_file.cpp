#include "io/output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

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

StagedOutput::StagedOutput(std::string path) : path_(std::move(path)) {
  if (path_.empty()) return;
  struct stat st {};
  temporary_ = ::stat(path_.c_str(), &st) != 0 || S_ISREG(st.st_mode);
  write_path_ = temporary_ ? path_ + ".tmp" : path_;
}

StagedOutput::StagedOutput(StagedOutput&& o) noexcept
    : path_(std::move(o.path_)), write_path_(std::move(o.write_path_)), temporary_(o.temporary_) {
  o.temporary_ = false;
}

StagedOutput& StagedOutput::operator=(StagedOutput&& o) noexcept {
  if (this != &o) {
    discard();
    path_ = std::move(o.path_);
    write_path_ = std::move(o.write_path_);
    temporary_ = std::exchange(o.temporary_, false);
  }
  return *this;
}

StagedOutput::~StagedOutput() { discard(); }

void StagedOutput::discard() {
  if (temporary_) ::unlink(write_path_.c_str());
  temporary_ = false;
}

core::Status StagedOutput::commit() {
  if (!temporary_) return {};
  // On disk before it takes the name, as write_file_atomic does: a power cut after the rename
  // must not leave an empty PATH.
  UniqueFd f(::open(write_path_.c_str(), O_RDONLY | O_CLOEXEC));
  if (!f || ::fsync(f.get()) != 0)
    return core::Error{write_path_ + ": fsync failed: " + std::strerror(errno)};
  if (::rename(write_path_.c_str(), path_.c_str()) != 0)
    return core::Error{path_ + ": cannot rename " + write_path_ +
                       " over it: " + std::strerror(errno)};
  temporary_ = false;
  return {};
}

}  // namespace talkface::platform
