#include "track/gray_spool.hpp"

#include <cerrno>
#include <cstring>
#include <vector>

#include <fcntl.h>
#include <unistd.h>

namespace talkface::platform::track {
namespace {

std::string size_text(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

// Whole transfers at 64-bit offsets (a minute of 1080p passes 2 GB, also on a 32-bit board),
// retried where the system moved fewer bytes. Returns the bytes moved; fewer on an error
// (errno set) or at the end of the file (errno 0).
template <class Io, class Byte>
std::size_t transfer(Io io, int fd, Byte* data, std::size_t bytes, std::uint64_t offset) {
  std::size_t done = 0;
  errno = 0;
  while (done < bytes) {
    const ssize_t n = io(fd, data + done, bytes - done, off64_t(offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    done += std::size_t(n);
  }
  return done;
}

}  // namespace

GraySpool::Fd& GraySpool::Fd::operator=(Fd&& o) noexcept {
  if (this != &o) {
    if (fd >= 0) close(fd);
    fd = std::exchange(o.fd, -1);
  }
  return *this;
}
GraySpool::Fd::~Fd() {
  if (fd >= 0) close(fd);
}

core::Result<GraySpool> GraySpool::create(const std::string& dir) {
  const std::string pattern = dir + "/talkface-frames.XXXXXX";
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = mkostemp(name.data(), O_CLOEXEC);
  if (fd < 0) return core::Error{"cannot keep frames in " + dir + ": " + std::strerror(errno)};
  // Unnamed from here on: the file goes when it is closed, however the process ends.
  unlink(name.data());
  return GraySpool(fd, dir);
}

core::Status GraySpool::push(const GrayFrame& frame) {
  if (count_ == 0) {
    width_ = frame.width;
    height_ = frame.height;
  } else if (frame.width != width_ || frame.height != height_) {
    return core::Error{"frame " + std::to_string(count_) + " is " +
                       size_text(frame.width, frame.height) + ", the first " +
                       size_text(width_, height_)};
  }
  const std::size_t bytes = std::size_t(width_) * std::size_t(height_);
  if (frame.pixels.size() != bytes)
    return core::Error{"frame " + std::to_string(count_) + " has " +
                       std::to_string(frame.pixels.size()) + " bytes, not " +
                       size_text(width_, height_)};
  if (transfer(pwrite64, file_.fd, frame.pixels.data(), bytes, std::uint64_t(count_) * bytes) !=
      bytes)
    return core::Error{"cannot keep frame " + std::to_string(count_) + " in " + dir_ + ": " +
                       std::strerror(errno ? errno : ENOSPC)};
  ++count_;
  return {};
}

core::Status GraySpool::read(std::size_t index, GrayFrame& out) {
  if (index >= count_)
    return core::Error{"frame " + std::to_string(index) + " is past the " + std::to_string(count_) +
                       " kept"};
  const std::size_t bytes = std::size_t(width_) * std::size_t(height_);
  out.width = width_;
  out.height = height_;
  out.pixels.resize(bytes);
  if (transfer(pread64, file_.fd, out.pixels.data(), bytes, std::uint64_t(index) * bytes) != bytes)
    return core::Error{"cannot read back frame " + std::to_string(index) + " from " + dir_ + ": " +
                       (errno ? std::strerror(errno) : "the file is short")};
  return {};
}

}  // namespace talkface::platform::track
