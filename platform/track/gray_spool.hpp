#pragma once
/// \file gray_spool.hpp
/// Grey frames kept on disk, not in memory: make-face tracks the frames before the labelled one
/// backwards, after it has read the labelled one, so it must keep them all. A minute of 1080p
/// is 3.7 GB of luma; in an unnamed temporary file (gone when the spool is, or the process)
/// it costs one frame of memory.

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>

#include "talkface/core/result.hpp"
#include "track/point_tracker.hpp"

namespace talkface::platform::track {

class GraySpool {
 public:
  /// An empty spool in an unnamed file under `dir` (for make-face: $TMPDIR, else /tmp). Error:
  /// the folder is missing or not writable (named, with the system's reason).
  static core::Result<GraySpool> create(const std::string& dir);

  /// Appends a frame. Every frame must have the first one's size. Errors: another size (both
  /// named), the disk full or failing (the folder named, with the system's reason).
  core::Status push(const GrayFrame& frame);
  /// Frame `index` (0: the first pushed) into `out`, its buffer reused. Error: past the end.
  core::Status read(std::size_t index, GrayFrame& out);

  std::size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }

 private:
  struct Fd {  // closes its file descriptor; moves leave -1 behind
    int fd = -1;
    explicit Fd(int f) : fd(f) {}
    Fd(Fd&& o) noexcept : fd(std::exchange(o.fd, -1)) {}
    Fd& operator=(Fd&& o) noexcept;
    ~Fd();
  };
  GraySpool(int fd, std::string dir) : file_(fd), dir_(std::move(dir)) {}
  Fd file_;
  std::string dir_;
  int width_ = 0, height_ = 0;
  std::size_t count_ = 0;
};

}  // namespace talkface::platform::track
