#pragma once
/// \file frame_dump.hpp
/// FrameDump: `talkface run --display kms --dump-frames DIR` writes every Nth frame that goes to
/// the screen as a PNG, read back from the back buffer just before the swap, plus one line a
/// frame in DIR/frames.tsv. This is how the virtual board (tests/vboard) checks what was really
/// drawn on KMS; a kiosk never turns it on (the read-back and PNG cost a frame or more).
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "display/frame_timing.hpp"
#include "kiosk_state.hpp"
#include "talkface/core/image.hpp"
#include "talkface/core/result.hpp"

namespace talkface::app {

class FrameDump {
 public:
  /// Creates DIR (and its parents) and DIR/frames.tsv. `every` >= 1: frames 0, N, 2N, ... are kept.
  static core::Result<FrameDump> open(const std::string& dir, int every);

  /// Called with the frame's GL context current and the frame drawn into framebuffer 0, before
  /// the swap. The line has the frame's clock (`t.clock_s`: CLOCK_MONOTONIC seconds, the
  /// predicted flip), the track time sampled for it, and the last completed flip (so the next
  /// frame's line says when this one really flipped): the board's lip-sync check compares them
  /// with the sound it recorded (tests/vboard/check_sync.py). Failures are counted, not logged.
  void frame(const platform::display::FrameTiming& t, const KioskFrame& f);

  /// Frames written and frames that failed to be written.
  std::uint64_t written() const { return written_; }
  std::uint64_t failed() const { return failed_; }

 private:
  struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::string dir_;
  int every_ = 1;
  std::unique_ptr<std::FILE, FileCloser> tsv_;  ///< owned; one line a kept frame, flushed each
  core::ImageRgba8 image_;                      ///< reused read-back buffer
  std::vector<std::uint8_t> rgb_;               ///< reused PPM row buffer
  std::uint64_t written_ = 0, failed_ = 0;
};

}  // namespace talkface::app
